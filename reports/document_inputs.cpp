// The campaign report's title block, §1 Inputs and §2 Screening (reports/document_parts.hpp).
#include <Eigen/Core>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "campaigns/cases/case_metrics.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/trains.hpp"
#include "reports/document_parts.hpp"
#include "reports/format.hpp"

namespace viaduct::reports::detail {

using json = nlohmann::json;

// ================================================================ campaign report
// Long on purpose: the title page in the order it prints (outcome, verdicts, what was not checked, the
// inputs' identity), so that the page and its code read alike.
void campaign_title(Builder& b, const RunFolder& f, const DocumentOptions& o) {
  const json& s = f.summary;
  const json& c = f.campaign;
  b.heading("Eurocode dynamic compliance report", 1);
  const std::string name = str(get(s, "campaign"), str(get(c, "name"), f.dir.filename().string()));
  b.para(name);
  auto& t = b.table("title-block", "", {"item", "value"});
  t.rows.push_back({"campaign", name});
  if (get(c, "description").is_string()) t.rows.push_back({"description", get(c, "description").get<std::string>()});
  const json& br = get(c, "bridge");
  if (br.is_object()) {
    std::string spans = short_text(get(br, "spans_m"));
    t.rows.push_back({"bridge", "spans " + spans + " m, EI " + short_text(get(br, "EI_Nm2")) + " N·m², mass " +
                                    short_text(get(br, "mass_kg_per_m")) + " kg/m, ζ " + fmt(get(br, "damping_ratio"))});
  }
  const json& prov = get(s, "provenance");
  const std::string date = str(get(prov, "date_utc"), "");
  t.rows.push_back(
      {"date of the run", date.empty() ? "not recorded in summary.json (a run before provenance was recorded)" : date});
  t.rows.push_back({"report written", o.generated_utc});
  t.rows.push_back({"Viaduct version", "run: " + run_identity(s) + "; report: " + o.report_version});
  if (prov.is_object()) {
    t.rows.push_back({"build", str(get(prov, "build"))});
    const double threads = number_or(get(prov, "threads"), NAN), ranks = number_or(get(prov, "ranks"), NAN);
    std::string where = str(get(prov, "host")) + ", " + fmt_sig(threads, 6) + " thread" + (threads == 1 ? "" : "s");
    if (ranks > 1) where += " × " + fmt_sig(ranks, 6) + " MPI ranks";
    if (get(prov, "shards").is_number()) where += ", merged from " + fmt_sig(number_or(get(prov, "shards"), NAN), 6) + " shards";
    t.rows.push_back({"host", where});
  }
  std::string hash = str(get(s, "campaign_hash"), "not recorded in summary.json");
  if (f.store_meta.count("campaign_hash") && f.store_meta.at("campaign_hash") != hash)
    hash += " (results.sqlite says " + f.store_meta.at("campaign_hash") + ": the folder holds mixed outputs)";
  t.rows.push_back({"campaign hash", hash});
  std::string cmd = str(get(s, "command"), "");
  if (cmd.empty()) cmd = o.command;
  t.rows.push_back({"command", cmd.empty() ? "not recorded; equivalent: viaduct run " +
                                                 (f.campaign_source == "campaign.json" ? (f.dir / "campaign.json").string()
                                                                                       : std::string("CAMPAIGN.json")) +
                                                 " -o " + f.dir.string()
                                           : cmd});
  const bool complete = get(s, "complete").is_boolean() && get(s, "complete").get<bool>();
  std::string cases = fmt_sig(number_or(get(s, "n_finished"), NAN), 6) + " of " + fmt_sig(number_or(get(s, "n_cases"), NAN), 6) +
                      " finished, " + fmt_sig(number_or(get(s, "n_failed"), NAN), 6) + " failed";
  t.rows.push_back({"cases", cases});
  std::string overall;
  std::string st;
  if (!complete) {
    overall = "INCOMPLETE: not every case finished, no verdicts (continue with viaduct run --resume)";
    st = "warn";
  } else if (get(s, "passed").is_boolean()) {
    const bool passed = get(s, "passed").get<bool>();
    // PASS means every required check was made and passed (issue 38): a check not made (not_checked,
    // incomplete) makes the run incomplete, named with how to make it; the checks a planar model cannot
    // make are named, so the title says "pass of the checks made", never a bare PASS.
    bool fails = false, missing = str(get(s, "outcome"), "") == "incomplete";
    for (const auto& v : get(s, "verdicts")) {
      const std::string vs = str(get(v, "status"));
      fails = fails || vs == "fail";
      missing = missing || vs == "incomplete" || vs == "not_checked";
    }
    const std::string outcome = passed ? "pass" : fails ? "fail" : missing ? "incomplete" : "unresolved";
    std::string planar;
    for (const auto& v : get(s, "verdicts"))
      if (str(get(v, "status")) == "not_checkable_in_planar_model") planar += (planar.empty() ? "" : ", ") + str(get(v, "id"));
    std::string missing_list;
    for (const auto& m : get(s, "missing_checks"))
      missing_list += (missing_list.empty() ? "" : "; ") + str(get(m, "check")) + " (" + str(get(m, "status")) +
                      ") — to make it: " + str(get(m, "how"));
    overall =
        passed ? "PASS of the checks made: every required check was made and passes" +
                     (planar.empty() ? std::string() : " (not checkable in a planar model: " + planar + ")")
        : outcome == "fail" ? "FAIL: at least one check fails"
        : outcome == "incomplete"
            ? "INCOMPLETE: required checks were not made, no pass" + (missing_list.empty() ? std::string() : ": " + missing_list)
            : "NOT PASSED: a check is unresolved (not converged under dt/2 and a finer mesh, or a resonance peak "
              "between the speeds analysed: §3.4)";
    if (outcome == "fail" && !missing_list.empty()) overall += "; also not made or not resolved: " + missing_list;
    st = passed ? "pass" : "fail";
    // A pass with warnings says so on the title page (issue 19); the list is in the numerical guards.
    const std::size_t n_warnings = get(s, "warnings").is_array() ? get(s, "warnings").size() : 0;
    if (n_warnings > 0)
      overall += " — with " + std::to_string(n_warnings) + " warning" + (n_warnings == 1 ? "" : "s") +
                 " (listed under numerical guards)";
  } else {
    overall = "not recorded in summary.json";
  }
  t.rows.push_back({"overall result", overall});
  t.status.assign(t.rows.size(), "");
  t.status.back() = st;
  // The verdicts at a glance (the full table, with limits, governing cases and clauses, is section 4).
  const json& verdicts = get(s, "verdicts");
  if (verdicts.is_array() && !verdicts.empty()) {
    auto& g = b.table("glance", "The checks at a glance (summary.json verdicts; details in section 4)",
                      {"check", "value", "limit", "utilisation", "result"});
    for (const auto& v : verdicts) {
      const std::string vs = str(get(v, "status"), "");
      g.rows.push_back({str(get(v, "id")), fmt(get(v, "value")) + " " + pretty_unit(str(get(v, "unit"), "")), limit_cell(v),
                        utilisation_cell(v), status_word(vs)});
      g.status.push_back(status_class(vs));
    }
    // The check column holds the longest id on one line ("hslm@upper_mass/dynamic_factor_eq_6_15_displacement").
    double longest = 30;
    for (const auto& row : g.rows) longest = std::max(longest, static_cast<double>(row[0].size()));
    g.widths = {longest, 16, 12, 12, 14};
  }
}

// The damping used and why (issue 19): the campaign's ζ is applied as given; beside it the lower bounds
// of EN 1991-2 Table 6.6 for each bridge type at the longest span, and Eq. (6.13)'s Δζ (moving forces,
// L < 30 m), so that a checker sees whether ζ is within the code's values.
// A viaduct's decks (issue 39), each with its own ratio, Table 6.6 row and longest span.
std::string viaduct_damping_text(const json& br) {
  std::string out = "; each deck has its own Rayleigh fit, fitted on the deck alone";
  const json& decks = get(br, "decks");
  for (std::size_t d = 0; d < decks.size(); ++d) {
    const json& k = decks[d];
    double longest = 0;
    if (get(k, "spans_m").is_array())
      for (const auto& x : get(k, "spans_m")) longest = std::max(longest, number_or(x, 0));
    const json& own = get(k, "damping_ratio");
    const double zeta = number_or(own.is_number() ? own : get(br, "damping_ratio"), NAN);
    const std::string type = str(get(k, "bridge_type"), str(get(br, "bridge_type"), ""));
    out += "; deck " + std::to_string(d + 1) + " (longest span " + fmt(longest) + " m): ζ = " + fmt_percent(zeta);
    if (!(longest > 0)) continue;
    for (auto row : {eurocode::BridgeType::steel_or_composite, eurocode::BridgeType::prestressed_concrete,
                     eurocode::BridgeType::filler_beam_or_reinforced_concrete})
      if (type == eurocode::to_string(row))
        out += ", Table 6.6 for " + type + " " + fmt_percent(eurocode::table_6_6_damping_ratio(row, longest)) +
               (longest < 30 ? " + Δζ " + fmt_percent(eurocode::additional_damping_ratio(longest)) + " (moving forces)" : "");
    if (!get(k, "damping_source").is_null() || !get(br, "damping_source").is_null())
      out += ", source: " + str(get(k, "damping_source"), str(get(br, "damping_source"), ""));
  }
  return out;
}

std::string damping_text(const json& br, const json& groups) {
  std::string dz = "the campaign applies damping_ratio as given (" + fmt_percent(number_or(get(br, "damping_ratio"), NAN)) + ")";
  // A modal group's own ζ (modal.damping_ratio) decides its deck accelerations: named where it differs.
  if (groups.is_array())
    for (const auto& g : groups) {
      const json& z = get(get(g, "modal"), "damping_ratio");
      if (z.is_number() && z.get<double>() != number_or(get(br, "damping_ratio"), NAN))
        dz += "; modal group " + str(get(g, "name")) + ": " + fmt_percent(z.get<double>()) + " (modal.damping_ratio)";
    }
  if (get(br, "decks").is_array() && get(br, "decks").size() > 1) return dz + viaduct_damping_text(br);
  if (!br.is_object() || !get(br, "spans_m").is_array() || get(br, "spans_m").empty()) return dz;
  double longest = 0;
  for (const auto& x : get(br, "spans_m")) longest = std::max(longest, number_or(x, 0));
  if (!(longest > 0)) return dz;
  using eurocode::BridgeType;
  dz += "; EN 1991-2 Table 6.6 lower bounds at L = " + fmt(longest) + " m: steel or composite " +
        fmt_percent(eurocode::table_6_6_damping_ratio(BridgeType::steel_or_composite, longest)) + ", prestressed concrete " +
        fmt_percent(eurocode::table_6_6_damping_ratio(BridgeType::prestressed_concrete, longest)) +
        ", filler beam or reinforced concrete " +
        fmt_percent(eurocode::table_6_6_damping_ratio(BridgeType::filler_beam_or_reinforced_concrete, longest)) +
        "; Eq. (6.13) Δζ = " + fmt_percent(eurocode::additional_damping_ratio(longest)) +
        (longest >= 30 ? " (L ≥ 30 m)"
                       : " for moving-force groups (L < 30 m; not with interaction, where the vehicles' suspension "
                         "provides it) — add it to damping_ratio where it applies");
  return dz;
}

// A deck with torsion or a lateral stiffness (issue 40): its first torsional frequency n_T (summary.json
// screening, or screening.decks on a viaduct) and its first lateral frequency (summary.json lateral.decks),
// beside n0 and n3; a planar deck has neither and gets no row.
void beyond_bending_rows(Block& bt, const json& summary) {
  const json& sc = get(summary, "screening");
  if (get(sc, "torsional_frequency_hz").is_number())
    bt.rows.push_back({"n_T (first torsional frequency)", fmt(get(sc, "torsional_frequency_hz")) + " Hz"});
  const json& sd = get(sc, "decks");
  if (sd.is_array())
    for (const auto& d : sd)
      if (get(d, "torsional_frequency_hz").is_number())
        bt.rows.push_back({"deck " + fmt(get(d, "deck")) + ": n_T (first torsional frequency, deck alone)",
                           fmt(get(d, "torsional_frequency_hz")) + " Hz"});
  const json& ld = get(get(summary, "lateral"), "decks");
  if (!ld.is_array()) return;
  const bool viaduct = ld.size() > 1;
  for (const auto& d : ld)
    if (get(d, "first_lateral_frequency_hz").is_number())
      bt.rows.push_back({(viaduct ? "deck " + fmt(get(d, "deck")) + ": " : std::string()) + "first lateral frequency" +
                             (viaduct ? " (deck alone)" : ""),
                         fmt(get(d, "first_lateral_frequency_hz")) + " Hz"});
}

// 1.1: the normalised bridge, its frequencies and cut-off, the damping, the mass and stiffness bounds.
void bridge_inputs(Builder& b, const RunFolder& f) {
  b.heading("1.1 Bridge", 3);
  const json& br = get(f.campaign, "bridge");
  auto& bt = b.table("bridge", "", {"key", "value"});
  if (br.is_object())
    for (auto it = br.begin(); it != br.end(); ++it) bt.rows.push_back({it.key(), short_text(it.value())});
  const json& sb = get(f.summary, "bridge");
  if (sb.is_object()) {
    bt.rows.push_back({"n0 (first bending frequency, deck + track mass)", fmt(get(sb, "n0_hz")) + " Hz"});
    if (get(sb, "bare_deck_n0_hz").is_number())
      bt.rows.push_back({"n0 of the bare deck (for the record)", fmt(get(sb, "bare_deck_n0_hz")) + " Hz"});
    if (get(sb, "track_mass_on_deck_kg_per_m").is_number())
      bt.rows.push_back(
          {"track mass on the deck (rails, sleepers, ballast)", fmt(get(sb, "track_mass_on_deck_kg_per_m")) + " kg/m"});
    bt.rows.push_back({"n3", fmt(get(sb, "n3_hz")) + " Hz"});
    if (get(sb, "n3_torsion_hz").is_number())
      bt.rows.push_back({"n3 of torsion (third torsional frequency, in the cut-off)", fmt(get(sb, "n3_torsion_hz")) + " Hz"});
    beyond_bending_rows(bt, f.summary);
    bt.rows.push_back({"deck-acceleration cut-off", fmt(get(sb, "acceleration_cutoff_hz")) + " Hz"});
    if (get(sb, "free_vibration_min_s").is_number())
      bt.rows.push_back(
          {"free vibration after the last axle (at least 1/n0 of each variant)", fmt(get(sb, "free_vibration_min_s")) + " s"});
  }
  bt.rows.push_back({"damping used (ζ, Table 6.6, Δζ)", damping_text(br, get(f.campaign, "trains"))});
  // Mass and stiffness bounds (EN 1991-2 6.4.6.3): every group also ran on each variant.
  const json& bounds = get(f.summary, "bounds");
  if (bounds.is_array() && !bounds.empty()) {
    auto& vt = b.table("bounds", "Bridge variants (summary.json bounds): every train group ran on each, as <group>@<variant>",
                       {"variant", "deck mass ×", "ballast mass ×", "EI ×", "n0", "cut-off", "source"});
    vt.widths = {14, 9, 10, 7, 9, 9, 42};
    for (const auto& v : bounds)
      vt.rows.push_back({str(get(v, "name")), fmt(get(v, "mass_factor")), fmt(get(v, "ballast_mass_factor")),
                         fmt(get(v, "EI_factor")), fmt(get(v, "n0_hz")) + " Hz", fmt(get(v, "acceleration_cutoff_hz")) + " Hz",
                         str(get(v, "source"), "")});
  }
}

// 1.2: the normalised track, or the bare bridge.
void track_inputs(Builder& b, const json& c) {
  b.heading("1.2 Track", 3);
  const json& tr = get(c, "track");
  if (tr.is_object()) {
    auto& tt = b.table("track", "", {"key", "value"});
    for (auto it = tr.begin(); it != tr.end(); ++it) tt.rows.push_back({it.key(), short_text(it.value())});
  } else {
    b.para("No track: the loads act on the deck (bare bridge).");
  }
}

// The axle-load table of every group's trains, and the axle diagrams of the first and last train of
// each group (at most four).
void axle_loads(Builder& b, const json& groups) {
  auto& at = b.table("axles", "Axle loads of the trains (from the train library, eurocode/trains.hpp)",
                     {"train", "axles", "length (m)", "total load (kN)", "max axle load (kN)"});
  json axle_panels = json::array();
  std::set<std::string> drawn;
  if (groups.is_array()) {
    for (const auto& g : groups) {
      const json& ts = get(g, "trains");
      if (!ts.is_array()) continue;
      for (std::size_t k = 0; k < ts.size(); ++k) {
        const std::vector<Axle> ax = train_axles(ts[k]);
        const std::string label = train_label(ts[k]);
        if (ax.empty()) {
          at.rows.push_back({label, "multibody / not in the library", "—", "—", "—"});
          continue;
        }
        double total = 0, pmax = 0;
        for (const auto& a : ax) {
          total += a.load_N;
          pmax = std::max(pmax, a.load_N);
        }
        at.rows.push_back(
            {label, std::to_string(ax.size()), fmt(eurocode::train_length_m(ax)), fmt(total / 1e3), fmt(pmax / 1e3)});
        // Axle diagrams: the first and the last train of each group (HSLM-A1 and A10, say).
        if ((k == 0 || k + 1 == ts.size()) && drawn.insert(label).second && axle_panels.size() < 4) {
          json x = json::array(), y = json::array();
          for (const auto& a : ax) {
            x.push_back(a.offset_m);
            y.push_back(a.load_N / 1e3);
          }
          axle_panels.push_back({{"title", label},
                                 {"xlabel", "distance behind the leading axle (m)"},
                                 {"ylabel", "axle load (kN)"},
                                 {"legend", false},
                                 {"ymin_zero", true},
                                 {"series", json::array({{{"style", "stem"}, {"x", x}, {"y", y}}})}});
        }
      }
    }
  }
  if (!axle_panels.empty())
    b.figure("fig-axles", "Axle diagrams (first and last train of each group).",
             {{"panels", axle_panels}, {"columns", axle_panels.size() > 1 ? 2 : 1}});
}

// 1.3: the train groups with their resolved speeds, the axle loads.
void train_inputs(Builder& b, const RunFolder& f) {
  b.heading("1.3 Trains and speeds", 3);
  const json& sgroups = get(f.summary, "groups");
  auto& gt = b.table("groups", "Train groups (speeds as resolved in summary.json)",
                     {"group", "solver", "trains", "speeds", "irregularity sets"});
  gt.widths = {10, 12, 38, 22, 14};
  if (sgroups.is_array()) {
    for (const auto& g : sgroups) {
      const json& sp = get(g, "speeds_kmh");
      std::string speeds = "—";
      if (sp.is_array() && !sp.empty())
        speeds = std::to_string(sp.size()) + " speeds, " + fmt_sig(number_or(sp.front(), NAN), 5) + " … " +
                 fmt_sig(number_or(sp.back(), NAN), 5) + " km/h";
      gt.rows.push_back({str(get(g, "name")), str(get(g, "solver")), short_text(get(g, "trains"), 200), speeds,
                         short_text(get(g, "band_sets"))});
    }
  } else {
    b.missing("summary.json groups (resolved speeds)");
  }
  axle_loads(b, get(f.campaign, "trains"));
}

// 1.4 and 1.5: the irregularity section; the solvers, outputs, checks, modal bases and meshes.
void irregularity_and_solver_inputs(Builder& b, const RunFolder& f) {
  const json& c = f.campaign;
  const json& br = get(c, "bridge");
  const json& tr = get(c, "track");
  const json& sgroups = get(f.summary, "groups");
  b.heading("1.4 Track irregularities", 3);
  const json& irr = get(c, "irregularities");
  if (irr.is_object()) {
    auto& it =
        b.table("irregularities", "Random vertical rail profile (psd/, docs/psd.md); interaction groups only", {"key", "value"});
    for (auto e = irr.begin(); e != irr.end(); ++e)
      it.rows.push_back({e.key(), e.value().is_array() && e.value().empty() ? "none" : short_text(e.value())});
  } else {
    b.missing("the irregularity section of the campaign");
  }
  // Solver
  b.heading("1.5 Solver and outputs", 3);
  auto& st = b.table("solver", "", {"section", "value"});
  for (const char* k : {"solver", "interaction_solver", "outputs", "checks", "max_cases"}) {
    if (!c.contains(k)) continue;
    if (c[k].is_object())
      for (auto e = c[k].begin(); e != c[k].end(); ++e)
        st.rows.push_back({std::string(k) + "." + e.key(), short_text(e.value(), 400)});
    else st.rows.push_back({k, short_text(c[k], 400)});
  }
  if (sgroups.is_array())
    for (const auto& g : sgroups)
      if (get(g, "modal_frequencies_hz").is_array()) {
        std::string fs;
        for (const auto& x : get(g, "modal_frequencies_hz")) fs += (fs.empty() ? "" : ", ") + fmt(x);
        st.rows.push_back({"modal basis of " + str(get(g, "name")), fs + " Hz"});
      }
  // The step each group ran with, and why ("auto" above: chosen, issue 38; summary.json groups[].time_step).
  if (sgroups.is_array())
    for (const auto& g : sgroups)
      if (get(get(g, "time_step"), "dt_s").is_number())
        st.rows.push_back({"time step of " + str(get(g, "name")),
                           fmt(get(get(g, "time_step"), "dt_s")) + " s (" + str(get(get(g, "time_step"), "dt_rule")) + ")"});
  if (br.is_object()) st.rows.push_back({"bridge mesh", "element_m " + fmt(get(br, "element_m"))});
  if (tr.is_object()) st.rows.push_back({"rail mesh", "rail_element_m " + fmt(get(tr, "rail_element_m"))});
}

void campaign_inputs(Builder& b, const RunFolder& f) {
  const json& c = f.campaign;
  b.heading("1 Inputs", 2, true);
  if (c.is_null()) {
    b.missing("the normalised campaign (campaign.json): the inputs cannot be listed");
    return;
  }
  b.para("As normalised by the campaign parser (every default filled in; source: " + f.campaign_source +
         "). Units are in the key names (docs/campaign.md).");
  bridge_inputs(b, f);
  track_inputs(b, c);
  train_inputs(b, f);
  irregularity_and_solver_inputs(b, f);
}

void campaign_screening(Builder& b, const RunFolder& f) {
  b.heading("2 Screening: is a dynamic analysis required?", 2, true);
  // summarise placed n0 on Figure 6.10 and answered Figure 6.9 (summary.json screening); the report reads it.
  // A viaduct (issue 39): each deck alone, its own span and n0 (screening.decks), one point and rows each.
  const json& sc = get(f.summary, "screening");
  struct Entry {
    std::string deck;  // "" on one deck, else "deck d"
    const json* screening;
    double n0, span;
  };
  std::vector<Entry> entries;
  auto add = [&](const json& e, const std::string& deck) {
    const json& fig = get(e, "figure_6_10");
    const double n0 = number_or(get(fig, "n0_hz"), NAN), span = number_or(get(fig, "span_m"), NAN);
    if (!std::isfinite(n0) || !(span > 0)) {
      b.missing("summary.json screening" + (deck.empty() ? std::string() : " of " + deck) +
                ".figure_6_10 (n0 and span; a summary of an older viaduct has none): no screening" +
                (deck.empty() ? "" : " of that deck"));
      return;
    }
    entries.push_back({deck, &e, n0, span});
  };
  if (get(sc, "decks").is_array())
    for (const json& d : get(sc, "decks")) add(d, "deck " + fmt(get(d, "deck")));
  else add(sc, "");
  if (entries.empty()) return;
  json lo_x = json::array(), lo_y = json::array(), up_y = json::array();
  for (double L = 4; L <= 100.0001; L *= 1.05) {
    const auto lim = eurocode::figure_6_10_limits(L);
    lo_x.push_back(L);
    lo_y.push_back(lim.lower_hz);
    up_y.push_back(lim.upper_hz);
  }
  json px = json::array(), py = json::array(), texts = json::array();
  std::vector<std::string> names;  // decks alike (span and n0) share one point, named together
  for (const Entry& e : entries) {
    std::size_t k = 0;
    while (k < px.size() && !(px[k] == e.span && py[k] == e.n0)) ++k;
    if (k == px.size()) {
      px.push_back(e.span);
      py.push_back(e.n0);
      names.push_back(e.deck);
    } else {
      names[k] += ", " + e.deck;
    }
  }
  for (std::size_t k = 0; k < px.size(); ++k)
    texts.push_back((names[k].empty() ? "" : names[k] + ": ") + "n0 = " + fmt(py[k]) + " Hz, L = " + fmt(px[k]) + " m");
  const bool viaduct = !entries.front().deck.empty();
  json panel = {
      {"title", "EN 1991-2 Figure 6.10: limits of the first bending frequency"},
      {"xlabel", "span L (m)"},
      {"ylabel", "n0 (Hz)"},
      {"xscale", "log"},
      {"yscale", "log"},
      // Labelled ticks on the log axes (issue 19: only 10¹ and 10² were labelled).
      {"xticks", {4, 5, 7, 10, 15, 20, 30, 40, 60, 100}},
      {"yticks", {1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50, 100, 150}},
      {"series",
       json::array(
           {{{"style", "line"}, {"x", lo_x}, {"y", up_y}, {"label", "upper limit 94.76 L^-0.748"}, {"color", "#1f77b4"}},
            {{"style", "dashed"}, {"x", lo_x}, {"y", lo_y}, {"label", "lower limit 80/L, 23.58 L^-0.592"}, {"color", "#2ca02c"}},
            {{"style", "point"},
             {"x", px},
             {"y", py},
             {"label", viaduct ? "each deck alone" : "this bridge"},
             {"texts", texts}}})}};
  b.figure("fig-screening",
           std::string(viaduct ? "Each deck's n0 (alone, its own longest span; summary.json screening.decks)"
                               : "The bridge's n0 (summary.json)") +
               " on the frequency limits of EN 1991-2 Figure 6.10 (confirmed against published sources: fact sheet [Vs]).",
           {{"panels", json::array({panel})}, {"height_in", 3.6}});
  auto& t = b.table("screening", "", {"item", "value"});
  bool line_speed = false;
  for (const Entry& e : entries) {
    const std::string pre = e.deck.empty() ? "" : e.deck + ": ";
    const json& fig = get(*e.screening, "figure_6_10");
    t.rows.push_back({pre + "span L, n0", fmt(e.span) + " m, " + fmt(e.n0) + " Hz"});
    t.rows.push_back({pre + "Figure 6.10 limits at L", fmt(get(fig, "lower_limit_hz")) + " … " + fmt(get(fig, "upper_limit_hz")) +
                                                           " Hz (" + str(get(fig, "position")) + ")"});
    const json& r = get(*e.screening, "figure_6_9");
    if (!r.is_object()) continue;
    line_speed = true;
    t.rows.push_back({pre + "maximum line speed V", fmt(get(*e.screening, "line_speed_kmh")) + " km/h"});
    if (r.contains("error")) {
      t.rows.push_back({pre + "dynamic analysis", "screening failed: " + str(get(r, "error"))});
    } else {
      std::string path;
      for (const auto& p : get(r, "path")) path += (path.empty() ? "" : " → ") + str(p);
      t.rows.push_back({pre + "dynamic analysis", str(get(r, "decision")) + ": " + str(get(r, "reason"))});
      t.rows.push_back({pre + "Figure 6.9 path", path});
      t.rows.push_back({pre + "clause", str(get(r, "clause"))});
    }
  }
  if (!line_speed) b.missing("checks.line_speed_kmh: the Figure 6.9 screening needs the maximum line speed");
  // Resonant speeds v = n0·D/i for the HSLM-A coach lengths, up to the largest speed of the campaign.
  double vmax = 0, vmin = std::numeric_limits<double>::infinity();
  for (const auto& g : get(f.summary, "groups"))
    for (const auto& v : get(g, "speeds_kmh")) {
      vmax = std::max(vmax, number_or(v, 0));
      vmin = std::min(vmin, number_or(v, vmin));
    }
  if (!std::isfinite(vmin)) vmin = 0;
  auto& rt = b.table("resonances",
                     "Predicted resonant speeds v = n0·D/i (EN 1991-2 6.4.6.3 [M]) of the HSLM-A coach lengths D, up to the "
                     "campaign's speeds (" +
                         fmt(vmin) + " … " + fmt(vmax) + " km/h, from 90 % of the lowest)" +
                         (viaduct ? ", each deck with its own n0" : ""),
                     {"train", "D (m)", "i", "v (km/h)"});
  for (const Entry& e : entries)
    for (const auto& p : eurocode::hslm_a_table())
      for (int i = 1; i <= 4; ++i) {
        const double v = e.n0 * p.coach_length_m / i * 3.6;
        if (v <= vmax * 1.0001 && v >= vmin * 0.9)
          rt.rows.push_back({(e.deck.empty() ? "" : e.deck + ": ") + p.name, fmt(p.coach_length_m), std::to_string(i), fmt(v)});
      }
  if (rt.rows.empty()) rt.rows.push_back({"none in range", "", "", ""});
}

}  // namespace viaduct::reports::detail
