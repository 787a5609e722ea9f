// The campaign report's §3 Results: deck, dynamic factor, Monte Carlo bands, numerical guards, governing cases.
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
#include "input/units.hpp"
#include "reports/document_parts.hpp"
#include "reports/format.hpp"

namespace viaduct::reports::detail {

using json = nlohmann::json;

// One panel per deck section of group g for the metrics starting with `prefix` (issue 19: the plots took
// the maximum over sections). With many trains (the ten HSLM-A) each has its own curve in a shade from
// light to dark, labelled at both ends, so the legend stays short: first and last train, envelope,
// governing case, limit. `acceleration`: the governing case's point and the limit line (NaN: none).
json deck_panels(const json& s, const json& g, const std::string& prefix, double scale, const std::string& ylabel,
                 bool acceleration, double acc_limit) {
  const json& cells = get(s, "cells");
  const json& gov = get(get(s, "governing"), "overall");
  const std::string gname = str(get(g, "name"));
  const auto trains = string_list(get(g, "trains"));
  const auto bands = string_list(get(g, "band_sets"));
  const bool many = trains.size() > 2;
  json out = json::array();
  for (const std::string& metric : metrics_with_prefix(cells, gname, prefix)) {
    json series = json::array();
    std::map<double, double> envelope;
    std::size_t k = 0, n = trains.size() * bands.size();
    for (const auto& t : trains)
      for (const auto& band : bands) {
        const bool ends = k == 0 || k + 1 == n;
        const std::string label =
            t + (bands.size() > 1 ? " / " + band : "") + (many ? (k == 0 ? " (lightest)" : " (darkest)") : "");
        const SpeedSeries sr = speed_series(cells, gname, t, band, {metric}, scale);
        if (!sr.speed.empty()) {
          json e = {{"style", many ? "thin" : "marker"}, {"x", sr.speed}, {"y", sr.value}};
          if (!many || ends) e["label"] = label;
          if (many) e["color"] = shade(k, n);
          series.push_back(e);
        }
        for (std::size_t q = 0; q < sr.speed.size(); ++q) envelope[sr.speed[q]] = std::max(envelope[sr.speed[q]], sr.value[q]);
        ++k;
      }
    if (many && !envelope.empty()) {
      json x = json::array(), y = json::array();
      for (const auto& [v, a] : envelope) {
        x.push_back(v);
        y.push_back(a);
      }
      series.push_back({{"style", "thick"}, {"x", x}, {"y", y}, {"label", "envelope of " + gname}});
    }
    json hl = json::array();
    if (acceleration) {
      if (str(get(gov, "group")) == gname && str(get(gov, "metric")) == metric && get(gov, "speed_kmh").is_number())
        series.push_back(
            {{"style", "point"},
             {"x", {get(gov, "speed_kmh")}},
             {"y", {get(gov, "statistic")}},
             {"label", "governing case"},
             {"texts", {str(get(gov, "train")) + " @ " + fmt_sig(get(gov, "speed_kmh").get<double>(), 5) + " km/h"}}});
      if (std::isfinite(acc_limit)) hl.push_back(limit_line(acc_limit, "limit " + fmt(acc_limit) + " m/s² (EN 1990 A2.4.4.2.1)"));
    }
    if (series.empty()) continue;
    out.push_back(
        {{"title", gname + " (" + str(get(g, "solver")) + "), " + section_words(campaigns::parse_metric_name(metric).location)},
         {"xlabel", "speed (km/h)"},
         {"ylabel", ylabel},
         {"series", series},
         {"hlines", hl},
         {"ymin_zero", true},
         {"legend_loc", "upper left"}});
  }
  return out;
}

// 3.1 and 3.2: peak deck acceleration and displacement against speed, per group and section.
void deck_figures(Builder& b, const json& s) {
  double acc_limit = NAN;
  if (const json* v = find_verdict(get(s, "verdicts"), "deck_acceleration")) acc_limit = number_or(get(*v, "limit"), NAN);
  json acc_panels = json::array(), disp_panels = json::array();
  for (const auto& g : get(s, "groups")) {
    for (auto& p : deck_panels(s, g, "a_filtered_ms2", 1.0, "peak deck acceleration (m/s²)", true, acc_limit))
      acc_panels.push_back(p);
    for (auto& p : deck_panels(s, g, "w_m", 1e3, "peak deck displacement (mm)", false, NAN)) disp_panels.push_back(p);
  }
  b.heading("3.1 Deck acceleration", 3);
  if (!acc_panels.empty())
    b.figure("fig-acceleration",
             "Peak vertical deck acceleration (filtered at the EN cut-off) against speed, per group and deck section: "
             "each train and the envelope, with the limit" +
                 std::string(std::isfinite(acc_limit) ? "" : " (no deck_acceleration verdict in summary.json: no limit line)") +
                 ".",
             {{"panels", acc_panels}, {"columns", acc_panels.size() > 2 ? 2 : 1}});
  else b.missing("deck accelerations (a_filtered_ms2) in summary.json cells");
  if (!std::isfinite(acc_limit)) b.missing("the deck-acceleration limit (verdict deck_acceleration in summary.json)");
  b.heading("3.2 Displacement and dynamic factor", 3);
  if (!disp_panels.empty())
    b.figure("fig-displacement", "Peak vertical deck displacement against speed, per group and deck section.",
             {{"panels", disp_panels}, {"columns", disp_panels.size() > 2 ? 2 : 1}});
  else b.missing("deck displacements (w_m) in summary.json cells");
}

// φ'dyn = max|w_dyn|/w_stat − 1 against speed (EN 1991-2 6.4.6.5(3)), per group and section, from
// summary.json dynamic_factors (modal: the envelope's peaks over the beam's static peak; FE groups: the
// cells' statistic over the train crept statically over the FE model).
void dynamic_factor_figure(Builder& b, const json& s) {
  json phi_panels = json::array();
  for (const auto& d : get(s, "dynamic_factors")) {
    const json& speeds = get(d, "speeds_kmh");
    const json& trains = get(d, "trains");
    if (!trains.is_array() || trains.empty()) continue;
    const std::size_t n_sections = get(trains[0], "sections").size();
    for (std::size_t k = 0; k < n_sections; ++k) {
      json series = json::array();
      const std::size_t n = trains.size();
      for (std::size_t t = 0; t < n; ++t) {
        const json& sec = get(trains[t], "sections")[k];
        json e = {{"style", n > 2 ? "thin" : "marker"}, {"x", speeds}, {"y", get(sec, "phi_dyn_w")}};
        if (n <= 2 || t == 0 || t + 1 == n)
          e["label"] = str(get(trains[t], "train")) + (n > 2 ? (t == 0 ? " (lightest)" : " (darkest)") : "");
        if (n > 2) e["color"] = shade(t, n);
        series.push_back(e);
      }
      const json& sec0 = get(trains[0], "sections")[k];
      phi_panels.push_back({{"title", str(get(d, "group")) + ", x = " + fmt(get(sec0, "x_m")) + " m (from displacement)"},
                            {"xlabel", "speed (km/h)"},
                            {"ylabel", "φ'dyn = w_dyn / w_stat − 1"},
                            {"series", series},
                            {"legend_loc", "upper left"}});
    }
  }
  if (!phi_panels.empty())
    b.figure("fig-dynamic-factor",
             "Dynamic factor φ'dyn against speed (EN 1991-2 6.4.6.5(3)): each train's peak dynamic displacement "
             "over its static peak (summary.json dynamic_factors: modal groups against the beam's static peak, FE "
             "groups against the train crept over the FE model, on the smooth rail where the group has it; the "
             "Eq. (6.15) verdicts in section 4 take the modal groups' largest).",
             {{"panels", phi_panels}, {"columns", phi_panels.size() > 2 ? 2 : 1}});
  else b.missing("the dynamic factor against speed (summary.json dynamic_factors): no group with deck sections");
}

// What one Monte Carlo panel of a group shows: the metrics starting with `prefix`, one curve per band
// set — over all of them (the largest at each speed), one per metric (one per wheel), or for the car
// bodies one per vehicle role, the largest over that role's vehicles (issue 19: a legend of 28 vehicles).
enum class BandCurves { max_over_metrics, per_metric, per_vehicle_role };

// The metric sets of one train's curves, each with its label.
std::vector<std::pair<std::string, std::vector<std::string>>> curve_sets(const std::vector<std::string>& ms, BandCurves how,
                                                                         const json& roles) {
  std::vector<std::pair<std::string, std::vector<std::string>>> sets;  // label, metrics
  if (how == BandCurves::per_vehicle_role) {
    std::map<std::string, std::vector<std::string>> by;
    for (const auto& m : ms) {
      const std::string loc = campaigns::parse_metric_name(m).location;  // "vehicle=3"
      const std::size_t eq = loc.find('=');
      const std::size_t k = eq == std::string::npos ? 0 : static_cast<std::size_t>(std::atoi(loc.c_str() + eq + 1));
      by[roles.is_array() && k < roles.size() && roles[k].is_string() ? roles[k].get<std::string>() : "vehicle"].push_back(m);
    }
    for (auto& [role, set] : by)
      sets.push_back({role + (set.size() > 1 ? " (max of " + std::to_string(set.size()) + ")"
                                             : " (" + campaigns::parse_metric_name(set[0]).location + ")"),
                      set});
  } else if (how == BandCurves::per_metric) {
    for (const auto& m : ms) sets.push_back({campaigns::parse_metric_name(m).location, {m}});
  } else {
    sets.push_back({"", ms});
  }
  return sets;
}

// Mean ± 1σ against speed per band set for one group and metric prefix; null if the group has none.
json band_panel(const json& cells, const json& g, const std::string& prefix, const std::string& ylabel, double scale, json hlines,
                BandCurves how) {
  const std::string gname = str(get(g, "name"));
  const auto bands = string_list(get(g, "band_sets"));
  const json& roles_of_trains = get(g, "vehicle_roles");
  json series = json::array();
  const auto trains = string_list(get(g, "trains"));
  for (std::size_t ti = 0; ti < trains.size(); ++ti) {
    const json& roles = roles_of_trains.is_array() && ti < roles_of_trains.size() ? roles_of_trains[ti] : json();
    for (const auto& [what, set] : curve_sets(metrics_with_prefix(cells, gname, prefix), how, roles))
      for (std::size_t bi = 0; bi < bands.size(); ++bi) {
        const std::string& band = bands[bi];
        const SpeedSeries sr = speed_series(cells, gname, trains[ti], band, set, scale);
        if (sr.speed.empty()) continue;
        // (appended, not "a" + b: GCC 12 warns -Wrestrict falsely on that, PR 105329)
        std::string label = band;
        if (!what.empty()) label.append(" ").append(what);
        json entry = band == "smooth" ? json{{"style", "dashed"}, {"x", sr.speed}, {"y", sr.mean}, {"label", label}}
                                      : json{{"style", "band"}, {"x", sr.speed}, {"y", sr.mean},
                                             {"lo", sr.lo},     {"hi", sr.hi},   {"label", label}};
        if (how == BandCurves::per_vehicle_role) entry["color"] = role_colour(what, bi);
        series.push_back(entry);
      }
  }
  if (series.empty()) return nullptr;
  return {{"title", gname + ": " + ylabel},
          {"xlabel", "speed (km/h)"},
          {"ylabel", ylabel},
          {"series", series},
          {"hlines", hlines},
          {"legend_loc", "best"}};
}

// The EN 1990 Table A2.9 comfort levels as limit lines: the campaign's limits (summary.json limits: a
// National Annex may change them), else EN's; the checked level (comfort_limit) in red.
json comfort_lines(const json& summary, double comfort_limit) {
  json comfort = json::array();
  const json& lims = get(summary, "limits");
  for (auto [lvl, name, key] : {std::tuple{eurocode::ComfortLevel::very_good, "very good", "comfort_very_good_ms2"},
                                {eurocode::ComfortLevel::good, "good", "comfort_good_ms2"},
                                {eurocode::ComfortLevel::acceptable, "acceptable", "comfort_acceptable_ms2"}}) {
    const double lim = number_or(get(get(lims, key), "value"), eurocode::comfort_limit_ms2(lvl));
    json h = limit_line(lim, std::string("comfort ") + name + " " + fmt(lim) + " m/s²");
    h["color"] = std::isfinite(comfort_limit) && std::abs(lim - comfort_limit) < 1e-12 ? "#d62728" : "#999999";
    comfort.push_back(h);
  }
  return comfort;
}

// 3.3: mean ± 1σ against speed per band (the seed's Figures 13 and 14), one figure per group with
// random irregularities.
void monte_carlo_section(Builder& b, const RunFolder& f) {
  const json& s = f.summary;
  const json& cells = get(s, "cells");
  const json& verdicts = get(s, "verdicts");
  b.heading("3.3 Track irregularities: mean ± one standard deviation per band", 3);
  bool any_mc = false;
  double comfort_limit = NAN;
  if (const json* v = find_verdict(verdicts, "passenger_comfort")) comfort_limit = number_or(get(*v, "limit"), NAN);
  for (const auto& g : get(s, "groups")) {
    const std::string gname = str(get(g, "name"));
    const auto bands = string_list(get(g, "band_sets"));
    if (bands.size() < 2 && !(bands.size() == 1 && bands[0] != "smooth")) continue;
    any_mc = true;
    json panels = json::array();
    for (json p :
         {band_panel(cells, g, "a_filtered_ms2", "deck acceleration (m/s²)", 1.0, json::array(), BandCurves::max_over_metrics),
          band_panel(cells, g, "w_m", "deck displacement (mm)", 1e3, json::array(), BandCurves::max_over_metrics),
          band_panel(cells, g, "body_a_ms2", "car-body acceleration (m/s²)", 1.0, comfort_lines(s, comfort_limit),
                     BandCurves::per_vehicle_role),
          band_panel(cells, g, "contact_min_N", "minimum wheel–rail contact force (kN)", 1e-3, json::array(),
                     BandCurves::per_metric),
          band_panel(cells, g, "contact_max_N", "maximum wheel–rail contact force (kN)", 1e-3, json::array(),
                     BandCurves::per_metric)})
      if (!p.is_null()) panels.push_back(std::move(p));
    if (!panels.empty())
      b.figure("fig-mc-" + gname,
               "Group " + gname +
                   ": mean ± 1σ over the realisations of each band against speed "
                   "(shaded; the smooth rail dashed). Car-body accelerations against the EN 1990 Table A2.9 comfort "
                   "levels (the campaign's level in red). From summary.json cells (mean, std).",
               {{"panels", panels}, {"columns", 2}});
  }
  if (!any_mc) b.para("No group of this campaign runs random irregularities: no Monte Carlo bands.");
  if (find_verdict(verdicts, "passenger_comfort"))
    // EN 1990 A2.4.4.3.2 allows Fig. A2.3's L/δ limits as a simplified route; A2.4.4.3.3's interaction
    // analysis is the route this program takes. The figure's curves are known here only at a few
    // digitised points (fact sheet, S1), too few to draw or check a curve.
    b.para(
        "Passenger comfort is checked on the car-body acceleration b_v computed by the vehicle–bridge interaction "
        "analysis (EN 1990 A2.4.4.3.3), not through the deflection limits of Fig. A2.3 (A2.4.4.3.2), which the "
        "interaction analysis replaces; Fig. A2.3 is not drawn.");
}

// The convergence check (summary.json convergence): one row per verdict taken from a case (issue 19:
// on by default), or the older single-check form, or the campaign's opt-out.
void speed_refinement(Builder& b, const RunFolder& f);
void damping_check(Builder& b, const RunFolder& f);

// Issue 38: a case described with its own solver's settings — a modal case with its modes, cut-off, ζ and
// steps per period, not the FE time step and "raw FE accelerations". The group is the case key's first
// part ("hslm@upper_mass/HSLM-A9/…"); its settings are summary.json groups and the normalised campaign's.
namespace {
struct CaseSolver {
  std::string solver;  // "modal", "moving_forces", "interaction" or "" (unknown)
  std::string settings;
};

CaseSolver case_solver(const RunFolder& f, const std::string& case_key) {
  const std::string group = case_key.substr(0, case_key.find('/'));
  CaseSolver cs;
  const json* g = nullptr;
  for (const auto& gr : get(f.summary, "groups"))
    if (str(get(gr, "name"), "") == group) g = &gr;
  if (!g) return cs;
  cs.solver = str(get(*g, "solver"), "");
  if (cs.solver != "modal") return cs;
  const std::string base = group.substr(0, group.find('@'));
  json modal;
  for (const auto& t : get(f.campaign, "trains"))
    if (str(get(t, "name"), "") == base) modal = get(t, "modal");
  const json& freqs = get(*g, "modal_frequencies_hz");
  const double cutoff = get(modal, "cutoff_hz").is_number()
                            ? number_or(get(modal, "cutoff_hz"), NAN)
                            : number_or(get(get(f.summary, "bridge"), "acceleration_cutoff_hz"), NAN);
  cs.settings =
      "modal solver: " + (freqs.is_array() ? std::to_string(freqs.size()) + " modes" : std::string("its modes")) +
      (std::isfinite(cutoff) ? " up to " + fmt(cutoff) + " Hz" : std::string()) +
      (get(modal, "damping_ratio").is_number() ? ", ζ = " + fmt(get(modal, "damping_ratio")) + " on each" : std::string()) +
      (get(modal, "steps_per_period").is_number() ? ", " + fmt(get(modal, "steps_per_period")) + " steps per period"
                                                  : std::string());
  return cs;
}

// What the convergence rerun of a case changed, in its solver's terms.
std::string refinement_text(const RunFolder& f, const json& conv, const std::string& case_key) {
  const CaseSolver cs = case_solver(f, case_key);
  const std::string elements =
      "bridge elements " + fmt(get(conv, "element_m")) + " → " + fmt(get(conv, "refined_element_m")) + " m";
  if (cs.solver == "modal") return cs.settings + ", doubled; " + elements;
  if (cs.solver == "interaction" && get(conv, "interaction_dt_s").is_number())
    return "dt " + fmt(get(conv, "interaction_dt_s")) + " → " + fmt(get(conv, "refined_interaction_dt_s")) + " s, " + elements +
           ", rail " + fmt(get(conv, "rail_element_m")) + " → " + fmt(get(conv, "refined_rail_element_m")) + " m";
  return "dt " + fmt(get(conv, "dt_s")) + " → " + fmt(get(conv, "refined_dt_s")) + " s, " + elements;
}
}  // namespace

void convergence_check(Builder& b, const RunFolder& f) {
  const json& conv = get(f.summary, "convergence");
  if (conv.is_object() && get(conv, "checks").is_array()) {
    auto& ct = b.table("convergence",
                       "Convergence: each verdict's governing case rerun refined in its own solver's terms (time step or "
                       "modal steps per period halved, elements halved); tolerance " +
                           fmt_sig(100.0 * number_or(get(conv, "tolerance"), NAN), 3) + " %",
                       {"check", "case", "refinement", "metric", "value", "refined", "change", "result"});
    for (const auto& c : get(conv, "checks")) {
      const bool ok = str(get(c, "status")) == "ok";
      const bool converged = get(c, "converged").is_boolean() && get(c, "converged").get<bool>();
      ct.rows.push_back({str(get(c, "check")), str(get(c, "case")), refinement_text(f, conv, str(get(c, "case"), "")),
                         str(get(c, "metric")), ok ? fmt_sig(number_or(get(c, "value"), NAN), 6) : "—",
                         ok ? fmt_sig(number_or(get(c, "refined_value"), NAN), 6) : "—",
                         ok ? fmt_sig(100.0 * number_or(get(c, "relative_change"), NAN), 3) + " %"
                            : str(get(c, "status")) + ": " + str(get(c, "message")),
                         converged ? "converged" : "NOT converged"});
      ct.status.push_back(converged ? "pass" : "warn");
    }
  } else if (conv.is_object()) {
    if (get(conv, "status").is_string() && str(get(conv, "status")) == "ok")
      b.para("Convergence check: the governing case " + str(get(conv, "case")) +
             " rerun with dt/2 and "
             "elements halved changes " +
             str(get(conv, "metric")) + " from " + fmt_sig(number_or(get(conv, "value"), NAN), 6) + " to " +
             fmt_sig(number_or(get(conv, "refined_value"), NAN), 6) + " (" +
             fmt_sig(100.0 * number_or(get(conv, "relative_change"), NAN), 3) + " %; " +
             (get(conv, "converged").is_boolean() && get(conv, "converged").get<bool>() ? "within" : "NOT within") + " " +
             fmt_sig(100.0 * number_or(get(conv, "tolerance"), NAN), 3) + " %).");
    else
      b.para("Convergence check: the refined rerun of " + str(get(conv, "case")) + " gave no result (" +
             str(get(conv, "status")) + ": " + str(get(conv, "message")) + ").");
  } else if (get(f.campaign, "convergence").is_boolean() && !get(f.campaign, "convergence").get<bool>()) {
    b.note("No convergence check: the campaign turns it off (\"convergence\": false).");
  }
  speed_refinement(b, f);
  damping_check(b, f);
}

// The damping fit check (summary.json damping_check): the FE groups' largest deck acceleration with the
// Rayleigh damping bracketing every mode up to the cut-off.
void damping_check(Builder& b, const RunFolder& f) {
  const json& d = get(f.summary, "damping_check");
  if (!d.is_object()) return;
  const bool ok = get(d, "resolved").is_boolean() && get(d, "resolved").get<bool>();
  const std::string modes = get(d, "rayleigh_modes").dump(), bracket = get(d, "bracketing_rayleigh_modes").dump();
  if (get(d, "refined_value").is_number())
    b.para("Damping fit check: the FE case " + str(get(d, "case")) + " reads " + fmt_sig(number_or(get(d, "value"), NAN), 4) +
           " m/s² with the Rayleigh damping fitted at modes " + modes + " and " +
           fmt_sig(number_or(get(d, "refined_value"), NAN), 4) + " m/s² fitted at modes " + bracket +
           ", which damps no mode up to the acceleration cut-off above the bridge's ζ (" +
           fmt_sig(100.0 * number_or(get(d, "relative_change"), NAN), 3) + " %): " +
           (ok ? "the fit does not change the check." : "NOT resolved — the deck acceleration is unresolved (warnings)."));
  else
    b.para("Damping fit check: the rerun of " + str(get(d, "case")) + " with the damping fitted at modes " + bracket +
           " gave no result (" + str(get(d, "status")) + ": " + str(get(d, "message")) + ").");
}

// The speed refinement (summary.json speed_refinement): each searched peak, the unresolved ones first.
void speed_refinement(Builder& b, const RunFolder& f) {
  const json& sr = get(f.summary, "speed_refinement");
  if (!sr.is_object() || !get(sr, "points").is_array()) return;
  auto& t = b.table(
      "speed-refinement",
      "Speed refinement (EN 1991-2 6.4.6.2: smaller increments near resonant speeds): each local maximum of "
      "the deck (and passenger car-body) acceleration against speed of at least " +
          fmt_sig(100.0 * number_or(get(sr, "fraction_of_limit"), NAN), 3) +
          " % of the limit searched between its neighbouring speeds down to " + fmt_sig(number_or(get(sr, "step_kmh"), NAN), 3) +
          " km/h (" + std::to_string(static_cast<int>(number_or(get(sr, "reruns"), 0))) + " reruns); resolved within " +
          fmt_sig(100.0 * number_or(get(sr, "tolerance"), NAN), 3) + " % and below the limit",
      {"check", "group / train / rail", "speed (km/h)", "value (m/s²)", "peak at (km/h)", "peak (m/s²)", "change", "result"});
  for (const bool unresolved_pass : {true, false})
    for (const auto& pt : get(sr, "points")) {
      const bool ok = get(pt, "resolved").is_boolean() && get(pt, "resolved").get<bool>();
      if (ok == unresolved_pass) continue;
      const bool has = get(pt, "refined_value").is_number();
      t.rows.push_back({str(get(pt, "check")),
                        str(get(pt, "group")) + " / " + str(get(pt, "train")) + " / " + str(get(pt, "band")),
                        fmt_sig(number_or(get(pt, "speed_kmh"), NAN), 5), fmt_sig(number_or(get(pt, "value"), NAN), 4),
                        fmt_sig(number_or(get(pt, "refined_speed_kmh"), NAN), 5),
                        has ? fmt_sig(number_or(get(pt, "refined_value"), NAN), 4) : "—",
                        has ? fmt_sig(100.0 * number_or(get(pt, "relative_change"), NAN), 3) + " %"
                            : str(get(pt, "status")) + ": " + str(get(pt, "message")),
                        ok ? "resolved" : "NOT resolved"});
      t.status.push_back(ok ? "pass" : "warn");
    }
}

// 3.4: warnings, failed or diverged cases, the convergence check (summary.json).
void numerical_guards(Builder& b, const RunFolder& f) {
  const json& s = f.summary;
  b.heading("3.4 Numerical guards", 3, false, "numerical-guards");
  const json& warns = get(s, "warnings");
  if (warns.is_array() && !warns.empty()) {
    auto& wt = b.table("numerical-warnings",
                       "Numerical warnings (summary.json warnings): the results may not mean what the "
                       "checks assume until these are addressed",
                       {"scope", "warning"});
    for (const auto& w : warns) wt.rows.push_back({str(get(w, "scope")), units_in_text(str(get(w, "message")))});
  } else if (warns.is_array()) {
    b.para(
        "No numerical warning: the time step and the bridge mesh resolve the frequencies the checks need, the approach "
        "lets the vehicles' entry transient decay, and no contact force went tensile.");
  }
  const json& failed = get(s, "failed_cases");
  if (failed.is_array() && !failed.empty()) {
    auto& ft = b.table("failed-cases",
                       "Cases without a result (summary.json failed_cases): a diverged solve gives a status, "
                       "never a number; the statistics and verdicts above leave these cases out",
                       {"case", "status", "message"});
    for (const auto& c : failed) ft.rows.push_back({str(get(c, "key")), str(get(c, "status")), str(get(c, "message"))});
  }
  convergence_check(b, f);
}

// Time-history panels of a history table (history.csv or a stored case's): deck displacement,
// acceleration and moment, car-body acceleration and contact force, at most four curves each.
json history_panels(const CsvTable& h) {
  json panels = json::array();
  const std::vector<double> t = h.numbers("t_s");
  for (const auto& [prefix, ylabel, scale] : {std::tuple{std::string("w_m@"), std::string("deck displacement (mm)"), 1e3},
                                              {std::string("a_ms2@"), std::string("deck acceleration (m/s²)"), 1.0},
                                              {std::string("M_Nm@"), std::string("bending moment (kN·m)"), 1e-3},
                                              {std::string("body_a_ms2@"), std::string("car-body acceleration (m/s²)"), 1.0},
                                              {std::string("contact_N@"), std::string("contact force (kN)"), 1e-3}}) {
    json series = json::array();
    for (const auto& col : h.header) {
      if (col.rfind(prefix, 0) != 0) continue;
      json ys = json::array();
      for (double v : h.numbers(col)) ys.push_back(std::isfinite(v * scale) ? json(v * scale) : json(nullptr));
      series.push_back({{"style", "line"}, {"x", t}, {"y", ys}, {"label", campaigns::parse_metric_name(col).location}});
      if (series.size() >= 4) break;
    }
    if (!series.empty()) panels.push_back({{"xlabel", "time (s)"}, {"ylabel", ylabel}, {"series", series}});
  }
  return panels;
}

// 3.5: the largest deck acceleration per train, contact loss, the governing case's histories.
void governing_cases(Builder& b, const RunFolder& f) {
  const json& s = f.summary;
  b.heading("3.5 Governing cases", 3);
  auto& gt = b.table("governing", "Largest checked deck acceleration per train (summary.json governing)",
                     {"group", "train", "band", "speed (km/h)", "metric", "value (m/s²)", "case"});
  for (const auto& g : get(get(s, "governing"), "per_train"))
    gt.rows.push_back({str(get(g, "group")), str(get(g, "train")), str(get(g, "band")),
                       fmt_sig(number_or(get(g, "speed_kmh"), NAN), 5), str(get(g, "metric")), fmt(get(g, "statistic")),
                       str(get(g, "case"))});
  const json& cl = get(s, "contact_loss_cases");
  if (cl.is_array())
    b.para(cl.empty() ? "No case lost wheel–rail contact."
                      : "Cases with a loss of wheel–rail contact: " + short_text(cl, 2000) + ".");
  if (f.history && !f.history->header.empty()) {
    const json panels = history_panels(*f.history);
    if (!panels.empty())
      b.figure("fig-governing-history",
               "Time histories of the governing case " + f.history_case + " (results.sqlite histories; " +
                   (case_solver(f, f.history_case).solver == "modal"
                        ? case_solver(f, f.history_case).settings + ": the check holds its peak"
                        : std::string("raw FE accelerations, the check holds the band-limited peak")) +
                   ").",
               {{"panels", panels}, {"columns", 2}});
  } else {
    b.missing(
        "the governing case's time histories: the run did not keep histories (set outputs.keep_histories, or replay "
        "the case with viaduct simulate)");
  }
}

// A viaduct's decks in the chain against alone (summary.json track_continuity, issue 39): each deck's peak
// deck acceleration over the FE and interaction groups' smooth-rail cases beside the same case over the deck
// alone; printed as stored. One deck: nothing.
void track_continuity_table(Builder& b, const json& s) {
  const json& tc = get(s, "track_continuity");
  if (!tc.is_object() && !get(get(s, "screening"), "decks").is_array()) return;
  b.heading("3.7 Track continuity: each deck in the chain and alone", 3);
  if (!tc.is_object() || !get(tc, "decks").is_array()) {
    b.missing("summary.json track_continuity (a viaduct whose groups are all modal runs each deck alone only)");
    return;
  }
  b.para(str(get(tc, "note"), "") + ".");
  auto& t = b.table("track-continuity", "Peak deck acceleration (m/s²) at each deck's sections, in the chain and alone",
                    {"deck", "case", "in the chain", "at x (m)", "alone", "at x (m)", "chain / alone", "status"});
  for (const auto& d : get(tc, "decks"))
    t.rows.push_back({fmt(get(d, "deck")), str(get(d, "case"), "–"), fmt(get(get(d, "in_chain"), "deck_acceleration_ms2")),
                      fmt(get(get(d, "in_chain"), "x_m")), fmt(get(get(d, "alone"), "deck_acceleration_ms2")),
                      fmt(get(get(d, "alone"), "x_m")), fmt(get(d, "ratio_in_chain_to_alone")),
                      str(get(d, "status"), "") + (get(d, "note").is_string() ? ": " + str(get(d, "note")) : "")});
}

// Issue 39 item 3: a deck's design shear per section and design reactions per support (Eq. 6.15: the
// trains' (1 + φ'dyn + φ''/2)·S against Φ × the static models), printed as stored.
void design_shear_and_reactions_tables(Builder& b, const json& d, const std::string& deck) {
  auto kilo = [](const json& v) { return v.is_number() ? fmt(v.get<double>() / 1e3) : std::string("–"); };
  auto& t = b.table("design-shear-" + fmt(get(d, "deck")), deck + ": design shear |V| (the greater side at a support)",
                    {"x (m)", "static models |V|", "trains (1+φ'+φ''/2)·V", "design |V|", "governed by"});
  for (const auto& sec : get(d, "sections")) {
    const json& tr = get(sec, "trains_shear");
    const json& de = get(sec, "design");
    t.rows.push_back({fmt(get(sec, "x_m")), kilo(get(de, "shear_static_models_N")),
                      kilo(tr.is_object() ? get(tr, "shear_N") : json()), kilo(get(de, "shear_N")),
                      str(get(de, "shear_governed_by"), "–")});
  }
  auto& r = b.table("design-reactions-eq615-" + fmt(get(d, "deck")),
                    deck + ": design support reactions (live load alone; negative: uplift)",
                    {"x (m)", "trains' largest", "design largest R", "governed by", "trains' smallest", "design smallest R",
                     "governed by", "uplift"});
  for (const auto& sup : get(d, "supports")) {
    const json& de = get(sup, "design");
    const json& tmax = get(sup, "trains_max");
    const json& tmin = get(sup, "trains_min");
    r.rows.push_back({fmt(get(sup, "x_m")), kilo(tmax.is_object() ? get(tmax, "reaction_N") : json()),
                      kilo(get(de, "reaction_max_N")), str(get(de, "reaction_max_governed_by"), "–"),
                      kilo(tmin.is_object() ? get(tmin, "reaction_N") : json()), kilo(get(de, "reaction_min_N")),
                      str(get(de, "reaction_min_governed_by"), "–"),
                      get(de, "uplift").is_boolean() ? (get(de, "uplift").get<bool>() ? "yes" : "no") : "–"});
  }
  // Issue 39: the bearing's uplift against its permanent reaction (summaries of before: none, no table).
  const json& first = get(d, "supports").is_array() && !get(d, "supports").empty() ? get(d, "supports")[0] : json();
  if (!get(first, "bearing_uplift").is_object()) return;
  auto& u = b.table("bearing-uplift-" + fmt(get(d, "deck")),
                    deck + ": bearing uplift, min(R permanent + R traffic) (characteristic, no partial factors)",
                    {"x (m)", "permanent R", "traffic's smallest R", "from", "net smallest R", "uplift"});
  for (const auto& sup : get(d, "supports")) {
    const json& up = get(sup, "bearing_uplift");
    u.rows.push_back({fmt(get(sup, "x_m")), kilo(get(up, "permanent_reaction_N")), kilo(get(up, "traffic_min_N")),
                      str(get(up, "traffic_min_from"), "–"), kilo(get(up, "net_min_N")),
                      get(up, "uplift").is_boolean() ? (get(up, "uplift").get<bool>() ? "yes" : "no") : "–"});
  }
}

// EN 1991-2 Eq. (6.15)'s design load effects per deck section and the static models' reactions per support
// (summary.json design_load_effects, issue 39): printed as stored, never recomputed.
void design_load_effects_table(Builder& b, const json& s) {
  const json& dle = get(s, "design_load_effects");
  b.heading("3.6 Design load effects (EN 1991-2 Eq. 6.15)", 3);
  if (!dle.is_object() || !get(dle, "decks").is_array()) {
    b.missing("the design load effects (summary.json design_load_effects)");
    return;
  }
  b.para(str(get(dle, "note"), "") + ". Moments in kN·m, forces in kN; static models × α × Φ; a dash: not computed.");
  auto kilo = [](const json& v) { return v.is_number() ? fmt(v.get<double>() / 1e3) : std::string("–"); };
  for (const auto& d : get(dle, "decks")) {
    const std::string deck = "deck " + fmt(get(d, "deck"));
    auto& t = b.table("design-load-effects-" + fmt(get(d, "deck")),
                      deck + ": Φ = " + fmt(get(d, "Phi")) + " (L_Φ = " + fmt(get(d, "determinant_length_m")) +
                          " m), α = " + fmt(get(d, "alpha")) + ", models " + get(d, "load_models").dump(),
                      {"x (m)", "static M sagging", "static M hogging", "static |V|", "trains (1+φ'+φ''/2)·M", "design |M|",
                       "governed by", "status"});
    for (const auto& sec : get(d, "sections")) {
      double sag = 0, hog = 0, V = 0;
      for (const auto& m : get(sec, "static")) {
        sag = std::max(sag, get(m, "sagging_moment_Nm").get<double>());
        hog = std::max(hog, get(m, "hogging_moment_Nm").get<double>());
        V = std::max(V, get(m, "shear_N").get<double>());
      }
      const json& tr = get(sec, "trains");
      const json& de = get(sec, "design");
      t.rows.push_back({fmt(get(sec, "x_m")), kilo(sag), kilo(hog), kilo(V), kilo(tr.is_object() ? get(tr, "moment_Nm") : json()),
                        kilo(get(de, "moment_Nm")), str(get(de, "moment_governed_by"), "–"), str(get(sec, "status"), "")});
    }
    auto& r = b.table("design-reactions-" + fmt(get(d, "deck")),
                      deck + ": support reactions of the static models × α × Φ (live load alone; negative: uplift)",
                      {"x (m)", "largest R", "smallest R", "uplift"});
    for (const auto& sup : get(d, "supports"))
      r.rows.push_back({fmt(get(sup, "x_m")), kilo(get(sup, "reaction_max_N")), kilo(get(sup, "reaction_min_N")),
                        get(sup, "uplift").is_boolean() && get(sup, "uplift").get<bool>() ? "yes" : "no"});
    design_shear_and_reactions_tables(b, d, deck);
  }
}

void campaign_results(Builder& b, const RunFolder& f) {
  b.heading("3 Results", 2, true);
  const json& s = f.summary;
  if (!get(s, "cells").is_array() || !get(s, "groups").is_array()) {
    b.missing("summary.json cells/groups: no result plots");
    return;
  }
  const std::string stat = str(get(s, "statistic"), "statistic");
  b.para("Every curve is a value of summary.json: per (train, band, speed) the checked statistic (" + stat +
         ") over the realisations, the largest over the deck sections. " + str(get(s, "statistic_note"), ""));
  deck_figures(b, s);
  dynamic_factor_figure(b, s);
  monte_carlo_section(b, f);
  numerical_guards(b, f);
  governing_cases(b, f);
  design_load_effects_table(b, s);
  track_continuity_table(b, s);
}

}  // namespace viaduct::reports::detail
