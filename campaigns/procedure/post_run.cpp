#include "campaigns/procedure/post_run.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/procedure/guards.hpp"
#include "campaigns/procedure/track_continuity.hpp"
#include "campaigns/procedure/verdicts.hpp"
#include "eurocode/damping.hpp"
#include "input/json_input.hpp"

namespace viaduct::campaigns {

// The verdict takes the largest value a rerun found (issue 38): a rerun that reads more — within its
// tolerance or not — raises the verdict's value to what it implies, `value` × refined/case_value (a verdict
// on a statistic scales with its governing case). Its status is the callers' to decide.
static void take_larger(eurocode::Verdict& v, double refined, double case_value, const std::string& what) {
  if (!(refined > case_value) || !(case_value > 0)) return;
  const double implied = v.value * refined / case_value;
  if (!(implied > v.value)) return;
  v.note =
      (v.note.empty() ? "" : v.note + "; ") + "the value is that of the " + what + " (" + format_number(v.value, 4) + " before)";
  v.value = implied;
  if (v.limit > 0) v.utilisation = v.value / v.limit;
}

// summary.json convergence, and a warning for each check its refinement changed by more than the
// tolerance (or left without a result): the run is then not resolved for that check, the title page says
// so, and a pass of that check becomes "unresolved" (a fail stays a fail): never a pass the time step or
// the mesh cannot stand behind.
static void add_convergence(Summary& s, const nlohmann::json& check) {
  nlohmann::json& summary = s.json;
  summary["convergence"] = check;
  if (!check.is_object() || !check.contains("checks")) return;
  bool changed = false;
  for (const auto& c : check["checks"]) {
    // Within the tolerance but above the limit is no pass either: the refined run is the better estimate.
    const auto verdict = std::find_if(s.verdicts.begin(), s.verdicts.end(),
                                      [&](const eurocode::Verdict& v) { return v.id == c.value("check", ""); });
    const bool above_limit = verdict != s.verdicts.end() && verdict->status == eurocode::CheckStatus::pass &&
                             c.contains("refined_value") && c["refined_value"].get<double>() > verdict->limit;
    if (verdict != s.verdicts.end() && c.contains("refined_value") && c.contains("value") &&
        verdict->status != eurocode::CheckStatus::fail) {
      take_larger(*verdict, c["refined_value"].get<double>(), c["value"].get<double>(), "rerun with dt/2 and halved elements");
      changed = true;
    }
    if (c.value("converged", false) && !above_limit) continue;
    if (verdict != s.verdicts.end() && verdict->status == eurocode::CheckStatus::pass) {
      verdict->status = eurocode::CheckStatus::unresolved;
      verdict->note = (verdict->note.empty() ? "" : verdict->note + "; ") + std::string("its governing case ") +
                      c.value("case", "") +
                      (above_limit && c.value("converged", false) ? " exceeds the limit under dt/2 and halved elements"
                                                                  : " is not converged under dt/2 and halved elements") +
                      " (summary.json convergence)";
      changed = true;
    }
    const std::string what =
        c.value("status", "") != "ok" ? "gave no result (" + c.value("status", "") + ": " + c.value("message", "") + ")"
        : c.value("converged", false) ? "gives " + format_number(c["refined_value"].get<double>(), 4) + ", above the limit " +
                                            format_number(verdict->limit, 4)
                                      : "changes by " + format_number(100.0 * c.value("relative_change", 0.0), 3) +
                                            " % (more than " + format_number(100.0 * convergence_tolerance, 3) + " %)";
    summary["warnings"].push_back(
        {{"scope", "convergence/" + c.value("check", "")},
         {"message", "the governing case " + c.value("case", "") + " of " + c.value("check", "") +
                         " rerun with dt/2 and halved "
                         "elements " +
                         what + ": the time step or the mesh does not resolve it; refine solver.dt_s or the elements"}});
  }
  if (changed) {
    s.record_outcome();
  }
}

// summary.json speed_refinement (campaigns/procedure/guards.hpp), for the deck acceleration and the passenger comfort
// where they pass (a fail stays a fail): a peak its search raises by more than the tolerance, or above the
// limit, makes the pass "unresolved" — the speeds analysed do not resolve a resonance (EN 1991-2 6.4.6.2:
// smaller increments near resonant speeds).
// A searched peak above the limit is a result, not a doubt, where its curve is the checked value itself —
// the smooth rail's one realisation, or the statistic "max" (a rail realisation cannot exceed the maximum):
// the check fails there, with that value (a resonance at 259 km/h read 5.11 m/s² beside a verdict of 3.09).
// Elsewhere the curve follows one realisation, whose value the statistic over all may not reach: the
// verdict stays unresolved, its value the analysed one.
static void refined_above_limit(eurocode::Verdict& v, const nlohmann::json& w, const Campaign& c) {
  if (!w.contains("refined_value") || !(w["refined_value"].get<double>() > v.limit)) return;
  const std::string band = w.value("band", "");
  const bool smooth = band == "smooth" || std::any_of(c.irregularities.band_sets.begin(), c.irregularities.band_sets.end(),
                                                      [&](const auto& b) { return b.name == band && b.smooth; });
  if (!smooth && c.checks.statistic.kind != Statistic::Kind::max) return;
  v.status = eurocode::CheckStatus::fail;
  v.value = w["refined_value"].get<double>();
  v.utilisation = v.value / v.limit;
  eurocode::GoverningCase gc;
  gc.train = w.value("group", "") + "/" + w.value("train", "") + "/" + band;
  gc.speed_m_per_s = w["refined_speed_kmh"].get<double>() / 3.6;
  for (const TrainGroup& g : c.groups)
    if (g.name == w.value("group", "") && has_bounds(c)) gc.variant = c.variants[static_cast<std::size_t>(g.variant)].name;
  if (w.contains("refined_x_m")) gc.x_m = w["refined_x_m"].get<double>();  // a viaduct's deck named by it (issue 39)
  v.governing = gc;
  v.note += "; the value is the speed refinement's peak (its section is the largest of the sections recorded)";
}

// A passing deck acceleration whose FE case the damping fit under-reads (guards.hpp damping_bracket_check)
// is unresolved, with a warning.
static void add_damping_check(Summary& s, const Prepared& p, const std::vector<Case>& cases,
                              const std::vector<CaseResult>& results, const PostRunReruns& reruns) {
  const auto v = std::find_if(s.verdicts.begin(), s.verdicts.end(), [](const eurocode::Verdict& x) {
    return x.id == "deck_acceleration" && x.status == eurocode::CheckStatus::pass;
  });
  if (v == s.verdicts.end()) return;
  if (reruns.damping_error) std::rethrow_exception(reruns.damping_error);
  const nlohmann::json check = damping_bracket_check(p, cases, results, v->value, v->limit, &reruns.damping);
  if (!check.is_object()) return;
  s.json["damping_check"] = check;
  if (check.contains("refined_value") && check.contains("value")) {
    // Its case is the FE groups' largest, not always the verdict's governing one: its own value counts.
    take_larger(*v, check["refined_value"].get<double>(), v->value, "damping-bracketing rerun");
    s.json["verdicts"] = eurocode::to_json(s.verdicts);
  }
  for (const auto& e : check.value("decks", nlohmann::json::array()))  // a viaduct's decks' own (issue 39)
    if (e.contains("refined_value") && !(e["refined_value"].get<double>() > v->limit))
      take_larger(*v, e["refined_value"].get<double>(), v->value, "damping-bracketing rerun of deck " + e["deck"].dump());
  s.json["verdicts"] = eurocode::to_json(s.verdicts);
  if (check.value("resolved", false)) return;
  const std::string modes = "[1, " + std::to_string(check["bracketing_rayleigh_modes"][1].get<int>()) + "]";
  // The case not resolved: the campaign's largest, or a viaduct's deck's own largest (issue 39).
  const nlohmann::json& e = check.contains("unresolved_deck") ? check["unresolved_deck"] : check;
  const std::string on_deck = e.contains("deck") ? " on deck " + std::to_string(e["deck"].get<int>()) : "";
  const std::string what = e.contains("refined_value")
                               ? "reads " + format_number(e["refined_value"].get<double>(), 4) + " m/s^2" + on_deck +
                                     " against " + format_number(e["value"].get<double>(), 4) + " with the fit at modes " +
                                     check["rayleigh_modes"].dump()
                               : "gave no result (" + e.value("status", "") + ": " + e.value("message", "") + ")";
  v->status = eurocode::CheckStatus::unresolved;
  v->note += "; its largest FE case" + on_deck + " " + e.value("case", "") + " with the Rayleigh damping fitted at modes " +
             modes + " (no kept mode damped above ζ) " + what + " (summary.json damping_check)";
  s.json["warnings"].push_back(
      {{"scope", "damping/deck_acceleration"},
       {"message", "the FE case " + e.value("case", "") + " with bridge.rayleigh_modes " + modes + " " + what +
                       ": the damping fit over-damps modes below the acceleration cut-off; set rayleigh_modes to " + modes +
                       " (EN 1991-2 6.4.6.3.1: the bridge's ζ for the modes kept) or check with the modal solver"}});
  s.record_outcome();
}

// A passing deck acceleration that the sections under-read (guards.hpp section_coverage_check): a fail where
// the rerun over the whole deck exceeds the limit in a case that decides the statistic, else unresolved,
// with a warning naming where the deck reads more.
static void add_section_check(Summary& s, const Prepared& p, const std::vector<Case>& cases,
                              const std::vector<CaseResult>& results, const PostRunReruns& reruns) {
  const auto v = std::find_if(s.verdicts.begin(), s.verdicts.end(), [](const eurocode::Verdict& x) {
    return x.id == "deck_acceleration" && x.status == eurocode::CheckStatus::pass;
  });
  if (v == s.verdicts.end()) return;
  if (reruns.sections_error) std::rethrow_exception(reruns.sections_error);
  const nlohmann::json check = section_coverage_check(p, cases, results, v->value, v->limit, &reruns.sections);
  if (!check.is_object()) return;
  s.json["section_check"] = check;
  // A case that decides the statistic and reads more over the whole deck raises the verdict's value.
  for (const auto& e : check["cases"])
    if (e.value("decisive", false) && e.contains("refined_value") && e.contains("value") &&
        e["refined_value"].get<double>() > v->value && !(e["refined_value"].get<double>() > v->limit))
      take_larger(*v, e["refined_value"].get<double>(), v->value, "rerun over every deck node");
  s.json["verdicts"] = eurocode::to_json(s.verdicts);
  if (check.value("resolved", false)) return;
  const nlohmann::json* worst = nullptr;  // the unresolved case read highest (one without a result first)
  for (const auto& e : check["cases"])
    if (!e.value("resolved", false) &&
        (!worst || !e.contains("refined_value") ||
         (worst->contains("refined_value") && e["refined_value"].get<double>() > (*worst)["refined_value"].get<double>())))
      worst = &e;
  std::string what = "the rerun over the deck gave no result (" + check.value("message", "") + ")";
  if (worst && worst->contains("refined_value")) {
    const double refined = (*worst)["refined_value"].get<double>();
    const std::string at = worst->contains("x_m") ? " at x = " + format_number((*worst)["x_m"].get<double>(), 4) + " m" : "";
    what = "its case " + worst->value("case", "") + " reads " + format_number(refined, 4) + " m/s^2" + at + " against " +
           format_number((*worst)["value"].get<double>(), 4) + " at the sections";
    if (refined > v->limit && worst->value("decisive", false)) {
      v->status = eurocode::CheckStatus::fail;
      v->value = refined;
      v->utilisation = refined / v->limit;
      if (v->governing && worst->contains("x_m")) v->governing->x_m = (*worst)["x_m"].get<double>();
      v->note += "; the value is the rerun's over every deck node (summary.json section_check): " + what;
    }
  } else if (worst) {
    what = "its case " + worst->value("case", "") + " gave no result over the deck (" + worst->value("status", "") + ": " +
           worst->value("message", "") + ")";
  }
  if (v->status == eurocode::CheckStatus::pass) {
    v->status = eurocode::CheckStatus::unresolved;
    v->note += "; rerun with sections at every deck node, " + what + " (summary.json section_check)";
  }
  s.json["warnings"].push_back({{"scope", "sections/deck_acceleration"},
                                {"message", "outputs.sections_m does not cover the deck's largest acceleration: " + what +
                                                "; add sections there (EN 1990 A2.4.4.2.1: the peak over the deck)"}});
  s.record_outcome();
}

// HSLM-A is the set of ten (EN 1991-2 Table 6.4, 6.4.6.1.1): a campaign that runs some of them has not
// made the HSLM check (Annex E's choice of one critical train is not implemented): its passing deck
// acceleration is incomplete — after the reruns, which still say what the trains run give. HSLM-A1 alone
// passed a 20 m / 4.3 Hz span at 2.46 m/s² that HSLM-A3 fails at 7.56 (sixth review).
// A passing deck acceleration that is not the EN 1991-2 HSLM check becomes incomplete, with the reason.
static void not_the_hslm_check(Summary& s, const std::string& note, const std::string& warning) {
  for (eurocode::Verdict& v : s.verdicts)
    if (v.id == "deck_acceleration" && v.status == eurocode::CheckStatus::pass) {
      v.status = eurocode::CheckStatus::incomplete;
      v.note += "; " + note;
      s.json["warnings"].push_back({{"scope", "trains"}, {"message", warning}});
      s.record_outcome();
    }
}

static void add_hslm_set_check(Summary& s, const Campaign& c) {
  const std::string missing = missing_hslm_a(c);
  if (!missing.empty())
    not_the_hslm_check(
        s,
        "HSLM-A without " + missing +
            ": EN 1991-2 Table 6.4 asks for every one of HSLM-A1 to A10 (Annex E's critical train is not implemented)",
        "HSLM-A without " + missing +
            ": the deck acceleration is not the EN 1991-2 HSLM check (Table 6.4: HSLM-A1 to A10) and cannot pass");
  // EN 1991-2 6.4.6.1.1 Table 6.4: a simply supported span shorter than 7 m is checked with HSLM-B
  // (Fig. 6.13), which the library does not hold (a 5 m span passed HSLM-A at 2.36 m/s² where an HSLM-B
  // of 20 forces at 2.5 m reads 6.63: seventh review).
  if (short_span_under_hslm_a(c))
    not_the_hslm_check(s,
                       "a simple span of " + format_number(short_simple_span_m(c)) +
                           " m < 7 m: EN 1991-2 Table 6.4 asks for HSLM-B (Fig. 6.13), not HSLM-A, and HSLM-B is not in the "
                           "train library",
                       "a simple span under 7 m: EN 1991-2 Table 6.4 checks it with HSLM-B (Fig. 6.13), not HSLM-A; the "
                       "deck acceleration cannot pass on HSLM-A");
}

// Damping above EN 1991-2 Table 6.6 (+ Δζ of Eq. 6.13 for moving forces and modal groups) for the deck's
// type and longest span needs its source (bridge.damping_source: a measurement, the authority's value), as a
// limits override does: without one a passing deck acceleration is incomplete (ζ 3 % on a 40 m prestressed
// span passed at 1.99 m/s² where Table 6.6's 1 % fails at 4.21: issue 38). Nominal groups and bounds only:
// an uncertain run's ζ is a sample of the distribution the campaign states.
static std::string type_text(const std::optional<eurocode::BridgeType>& t) {
  return t ? std::string(eurocode::to_string(*t)) : "bridge_type not given: the row that allows the most, filler beam / RC";
}

// A viaduct (issue 39): each deck's own Table 6.6 row and damping source, as the summary records them.
static nlohmann::json deck_damping_rules(const Campaign& c) {
  nlohmann::json decks = nlohmann::json::array();
  for (int d = 0; c.bridge.n_decks() > 1 && d < c.bridge.n_decks(); ++d)
    decks.push_back({{"deck", d + 1},
                     {"bridge_type", type_text(bridge_type_of_deck(c, d))},
                     {"damping_ratio", c.bridge.damping_ratio_of_deck(d)},
                     {"source", damping_source_of_deck(c, d)}});
  return decks;
}

static void add_damping_source_check(Summary& s, const Campaign& c) {
  nlohmann::json groups = nlohmann::json::array();
  const std::string above = damping_above_table_6_6(c, &groups);
  const std::string unsourced = damping_above_table_6_6(c, nullptr, true);
  const bool viaduct = c.bridge.n_decks() > 1;
  const std::string type = type_text(c.bridge_type);
  s.json["damping_rule"] = {{"bridge_type", type},
                            {"groups", groups},
                            {"source", c.damping_source},
                            {"clause", "EN 1991-2 6.4.6.3.1, Table 6.6 + Eq. (6.13) (Δζ for moving forces only)"}};
  if (viaduct) s.json["damping_rule"]["decks"] = deck_damping_rules(c);
  if (above.empty()) return;
  if (unsourced.empty()) {  // every deck above the table has its source
    std::string sources = c.damping_source;
    if (viaduct) {
      sources.clear();
      for (int d = 0; d < c.bridge.n_decks(); ++d)
        if (!damping_source_of_deck(c, d).empty())
          sources += (sources.empty() ? "deck " : "; deck ") + std::to_string(d + 1) + ": " + damping_source_of_deck(c, d);
    }
    for (eurocode::Verdict& v : s.verdicts)
      if (v.id == "deck_acceleration")
        v.note += (v.note.empty() ? "" : "; ") + std::string("damping above EN 1991-2 Table 6.6 + Δζ (") + above +
                  ") from bridge." + (viaduct ? "decks[d]." : "") + "damping_source: " + sources;
    s.record_outcome();
    return;
  }
  const std::string why =
      "damping above EN 1991-2 Table 6.6 + Δζ for the deck (" +
      (viaduct ? std::string("each deck's own row and span")
               : type + ", longest span " + format_number(*std::max_element(c.bridge.spans_m.begin(), c.bridge.spans_m.end())) +
                     " m") +
      "): " + unsourced + ", without bridge.damping_source";
  for (eurocode::Verdict& v : s.verdicts)
    if (v.id == "deck_acceleration" && v.status == eurocode::CheckStatus::pass) {
      v.status = eurocode::CheckStatus::incomplete;
      v.note += (v.note.empty() ? "" : "; ") + why;
    }
  s.json["warnings"].push_back({{"scope", "damping"},
                                {"message", "/bridge/damping_ratio: " + why +
                                                ": give the damping's source (a measurement, the authority's value) in "
                                                "bridge.damping_source, or use at most the Table 6.6 value (6.4.6.3.1)"}});
  s.record_outcome();
}

// A viaduct (issue 39): each deck damped above its own Table 6.6 row without a source is incomplete on its
// own account (after reconcile_deck_accelerations, which gives the other decks the campaign's status).
static void mark_unsourced_deck_damping(Summary& s, const Campaign& c) {
  for (int d = 0; d < c.bridge.n_decks(); ++d) {
    const std::string above = damping_above_table_6_6(c, nullptr, true, d);
    for (eurocode::Verdict& v : s.verdicts)
      if (!above.empty() && v.id == "bridge/deck" + std::to_string(d + 1) + "/deck_acceleration" &&
          v.status != eurocode::CheckStatus::fail) {
        if (v.status == eurocode::CheckStatus::pass) v.status = eurocode::CheckStatus::incomplete;
        v.note += (v.note.empty() ? "" : "; ") + std::string("damping above EN 1991-2 Table 6.6 + Δζ for this deck (") + above +
                  "), without its source (bridge.damping_source or bridge.decks[d].damping_source)";
      }
  }
}

// The verdicts the speed refinement searches for: the passing deck acceleration and comfort.
static std::vector<RefinedCheck> refined_checks(const Summary& s) {
  std::vector<RefinedCheck> checks;
  for (const eurocode::Verdict& v : s.verdicts)
    if ((v.id == "deck_acceleration" || v.id == "passenger_comfort") && v.status == eurocode::CheckStatus::pass)
      checks.push_back({v.id, v.limit, v.value});
  return checks;
}

static void add_speed_refinement(Summary& s, const Prepared& p, const PostRunReruns& reruns) {
  const std::vector<RefinedCheck> checks = refined_checks(s);
  if (checks.empty()) return;
  for (const auto& e : reruns.speeds_errors)
    if (e) std::rethrow_exception(e);
  const nlohmann::json check = reruns.speeds->result(checks);
  s.json["speed_refinement"] = check;
  if (!check.is_object()) return;
  // A peak the search found above the verdict's value raises it, where that peak is the statistic's own (a
  // smooth rail, or the "max" statistic): refined_above_limit's rule.
  for (eurocode::Verdict& v : s.verdicts) {
    if (v.status != eurocode::CheckStatus::pass) continue;
    for (const auto& pt : check["points"]) {
      if (pt.value("check", "") != v.id || !pt.contains("refined_value") || pt["refined_value"].get<double>() > v.limit) continue;
      const std::string band = pt.value("band", "");
      const bool smooth = band == "smooth" ||
                          std::any_of(p.campaign->irregularities.band_sets.begin(), p.campaign->irregularities.band_sets.end(),
                                      [&](const auto& b) { return b.name == band && b.smooth; });
      if (smooth || p.campaign->checks.statistic.kind == Statistic::Kind::max)
        take_larger(v, pt["refined_value"].get<double>(), v.value,
                    "speed refinement's peak at " + label(pt["refined_speed_kmh"].get<double>()) + " km/h");
    }
  }
  s.json["verdicts"] = eurocode::to_json(s.verdicts);
  if (check.value("resolved", true)) return;
  for (eurocode::Verdict& v : s.verdicts) {
    // The unresolved peak found highest (one without a result first) names the place to refine.
    const nlohmann::json* worst = nullptr;
    for (const auto& pt : check["points"])
      if (pt.value("check", "") == v.id && !pt.value("resolved", false) &&
          (!worst || pt.value("refined_value", INFINITY) > worst->value("refined_value", INFINITY)))
        worst = &pt;
    if (!worst || v.status != eurocode::CheckStatus::pass) continue;
    const nlohmann::json& w = *worst;
    const std::string where = w.value("group", "") + "/" + w.value("train", "") + "/" + w.value("band", "");
    const std::string where_found = w.contains("resonance")
                                        ? " (near the resonance n0·λ/" + std::to_string(w["resonance"].value("order", 0)) +
                                              " = " + format_number(w["resonance"].value("frequency_hz", 0.0), 4) + " Hz × " +
                                              format_number(w["resonance"].value("wavelength_m", 0.0), 4) + " m/" +
                                              std::to_string(w["resonance"].value("order", 0)) + " = " +
                                              label(w["speed_kmh"].get<double>()) + " km/h, not among the speeds analysed)"
                                        : " (between the speeds analysed next to " + label(w["speed_kmh"].get<double>()) +
                                              " km/h, which read " + format_number(w["value"].get<double>(), 4) + " m/s^2)";
    const std::string what =
        w.contains("refined_value")
            ? format_number(w["refined_value"].get<double>(), 4) + " m/s^2 at " + label(w["refined_speed_kmh"].get<double>()) +
                  " km/h" + where_found + ", against the verdict's " + format_number(v.value, 4) + " m/s^2 and the limit " +
                  format_number(v.limit, 4)
            : "no result at " + label(w["refined_speed_kmh"].get<double>()) + " km/h (" + w.value("status", "") + ")";
    v.status = eurocode::CheckStatus::unresolved;
    v.note = (v.note.empty() ? "" : v.note + "; ") + "the speeds analysed do not resolve a resonance peak: " + where + " gives " +
             what + " (summary.json speed_refinement)";
    refined_above_limit(v, w, *p.campaign);
    s.json["warnings"].push_back(
        {{"scope", "speed_refinement/" + v.id},
         {"message", where + ": the " + (v.id == "deck_acceleration" ? "deck" : "passenger car-body") +
                         " acceleration between the speeds analysed reaches " + what +
                         ": the speeds are too coarse near this resonance; analyse smaller increments there (EN 1991-2 "
                         "6.4.6.2, e.g. {\"eurocode\": {...}} speeds refined around every resonance)"}});
  }
  s.record_outcome();
}

static bool deck_acceleration_passes(const Summary& s) {
  return std::any_of(s.verdicts.begin(), s.verdicts.end(), [](const eurocode::Verdict& x) {
    return x.id == "deck_acceleration" && x.status == eurocode::CheckStatus::pass;
  });
}

PostRunReruns post_run_reruns(const Summary& summary, const Prepared& prepared, const std::vector<Case>& cases,
                              const std::vector<CaseResult>& results, int n_threads) {
  const Campaign& campaign = *prepared.campaign;
  PostRunReruns out;
  std::exception_ptr governing_error;
  // The jobs, the costliest first (a refined rerun is about four cases, a search several) so that no
  // thread is left with a long one at the end; which thread runs which changes no result.
  std::vector<std::function<void()>> jobs;
  auto job = [&jobs](std::exception_ptr& error, std::function<void()> f) {
    jobs.push_back([&error, f = std::move(f)] {
      try {
        f();
      } catch (...) {
        error = std::current_exception();
      }
    });
  };
  if (campaign.convergence)
    job(out.convergence_error, [&] { out.convergence = convergence_reruns(prepared, cases, summary.json); });
  const std::vector<RefinedCheck> checks = refined_checks(summary);
  if (campaign.speed_refinement && !checks.empty()) {
    out.speeds = std::make_unique<SpeedRefinement>(prepared, cases, results, checks);
    out.speeds_errors.resize(static_cast<std::size_t>(out.speeds->n_searches()));
    for (int t = 0; t < out.speeds->n_searches(); ++t)
      job(out.speeds_errors[static_cast<std::size_t>(t)], [&out, t] { out.speeds->search(t); });
  }
  const bool deck_passes = deck_acceleration_passes(summary);
  if (deck_passes) job(out.sections_error, [&] { out.sections = section_coverage_rerun(prepared, cases, results); });
  job(governing_error, [&] { out.governing = rerun_governing_cases(prepared, cases, summary.json); });
  if (deck_passes) job(out.damping_error, [&] { out.damping = damping_bracket_rerun(prepared, cases, results); });
  if (campaign.bridge.n_decks() > 1)
    job(out.continuity_error, [&] { out.continuity = track_continuity_rerun(prepared, cases, results); });
  const int n_jobs = static_cast<int>(jobs.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, n_threads))
  for (int i = 0; i < n_jobs; ++i) jobs[static_cast<std::size_t>(i)]();
  if (governing_error) std::rethrow_exception(governing_error);
  return out;
}

void post_run_checks(Summary& summary, const Prepared& prepared, const std::vector<Case>& cases,
                     const std::vector<CaseResult>& results, const PostRunReruns& reruns) {
  const Campaign& campaign = *prepared.campaign;
  if (campaign.convergence) {
    if (reruns.convergence_error) std::rethrow_exception(reruns.convergence_error);
    add_convergence(summary, convergence_check(prepared, cases, summary.json, reruns.governing, &reruns.convergence));
  }
  add_damping_check(summary, prepared, cases, results, reruns);
  add_section_check(summary, prepared, cases, results, reruns);
  if (campaign.speed_refinement) {
    add_speed_refinement(summary, prepared, reruns);
  } else {
    summary.json["warnings"].push_back({{"scope", "speed_refinement"},
                                        {"message",
                                         "\"speed_refinement\": false: the peaks between the speeds analysed "
                                         "were not searched (EN 1991-2 6.4.6.2: smaller increments near "
                                         "resonant speeds)"}});
  }
  add_hslm_set_check(summary, campaign);
  add_damping_source_check(summary, campaign);
  if (campaign.bridge.n_decks() > 1) {  // issue 39: each deck's deck acceleration after the campaign's checks
    reconcile_deck_accelerations(campaign, summary.verdicts);
    mark_unsourced_deck_damping(summary, campaign);
    summary.record_outcome();
  }
  if (campaign.bridge.n_decks() > 1) {  // issue 39: each deck in the chain vs alone (informative)
    if (reruns.continuity_error) std::rethrow_exception(reruns.continuity_error);
    if (!reruns.continuity.is_null()) summary.json["track_continuity"] = reruns.continuity;
  }
}

}  // namespace viaduct::campaigns
