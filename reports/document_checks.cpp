// The campaign report's §4 verdicts and §5 uncertain parameters (reports/document_parts.hpp).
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

void verdict_table(Builder& b, const RunFolder& f) {
  b.heading("4 Verdicts", 2, true);
  const json& verdicts = get(f.summary, "verdicts");
  if (!verdicts.is_array() || verdicts.empty()) {
    b.missing(get(f.summary, "complete").is_boolean() && !get(f.summary, "complete").get<bool>()
                  ? "verdicts: the campaign is incomplete (summary.json complete = false); continue it with viaduct run --resume"
                  : "verdicts in summary.json");
    return;
  }
  b.para(
      "The values, limits and utilisations of summary.json verdicts, printed to 4 significant digits, never recomputed. "
      "* marks a limit that is unverified (from memory in the fact sheet); † a limit replaced by the campaign's \"limits\" "
      "(National Annex or project value). Rows marked info (EN 1991-2 Eq. 6.15) name the governing design effect and "
      "are no pass/fail check.");
  auto& t = b.table("verdicts", "",
                    {"check", "value", "limit", "unit", "utilisation", "governing train and speed", "clause", "result"});
  t.widths = {16, 10, 10, 6, 12, 17, 19, 10};
  for (const auto& v : verdicts) {
    const std::string st = str(get(v, "status"), "");
    const bool unverified = get(v, "limit_unverified").is_boolean() && get(v, "limit_unverified").get<bool>();
    const bool overridden = get(v, "limit_overridden").is_boolean() && get(v, "limit_overridden").get<bool>();
    t.rows.push_back({str(get(v, "id")), fmt(get(v, "value")),
                      limit_cell(v, std::string(unverified ? " *" : "") + (overridden ? " †" : "")),
                      pretty_unit(str(get(v, "unit"), "")), utilisation_cell(v), governing_text(get(v, "governing")),
                      str(get(v, "clause")), status_word(st)});
    t.status.push_back(status_class(st));
  }
  auto& n = b.table("verdict-notes", "What each check compares (summary.json quantity and note)", {"check", "quantity", "note"});
  for (const auto& v : verdicts)
    n.rows.push_back({str(get(v, "id")), str(get(v, "quantity")), units_in_text(str(get(v, "note"), ""))});
  // Every limit the run used, with its source (summary.json limits): EN recommended values (the end
  // rotations a railway authority's) unless the campaign's "limits" replaced them.
  const json& lim = get(f.summary, "limits");
  if (lim.is_object() && !lim.empty()) {
    auto& l = b.table("limits", "Limits used and their sources (summary.json limits)", {"limit", "value", "source", "status"});
    l.widths = {26, 10, 50, 14};
    for (auto it = lim.begin(); it != lim.end(); ++it) {
      const json& e = it.value();
      const bool ov = get(e, "overridden").is_boolean() && get(e, "overridden").get<bool>();
      const bool un = get(e, "unverified").is_boolean() && get(e, "unverified").get<bool>();
      // Whose default (summary.json limits origin): the end rotations are a railway authority's rule, not
      // EN's (EN 1990 A2.4.4.2.3 leaves them to the authority); older summaries: by the key.
      const std::string origin = get(e, "origin").is_string()             ? get(e, "origin").get<std::string>()
                                 : it.key().rfind("end_rotation", 0) == 0 ? "railway authority"
                                                                          : "EN recommended";
      l.rows.push_back({it.key(), fmt(get(e, "value")), str(get(e, "source")),
                        ov   ? "project / annex"
                        : un ? "unverified"
                             : origin});
    }
  }
}

// Issue 23: the uncertain parameters' chapter, from summary.json uncertainty (never recomputed): the
// laws, per check the probability of exceedance with its intervals and the characteristic value with its
// bootstrap interval, the histogram and empirical CDF of the runs' responses with the limit, the
// convergence of both estimates with the sample count and, with the sensitivity design, Sobol' indices.
// "[lo, hi]" of a two-number interval, "—" otherwise.
std::string interval_text(const json& i) {
  if (!i.is_array() || i.size() != 2) return "—";
  std::string s = "[";  // (appended, not "[" + …: GCC 12 warns -Wrestrict falsely on that, PR 105329)
  s.append(fmt(i[0])).append(", ").append(fmt(i[1])).append("]");
  return s;
}

// The uncertain parameters with their laws (summary.json uncertainty.parameters).
void uncertain_parameters_table(Builder& b, const json& u) {
  auto& pt = b.table("uncertain-parameters", "Uncertain parameters (summary.json uncertainty.parameters)",
                     {"parameter", "JSON pointer", "law", "parameters", "source"});
  pt.widths = {12, 30, 10, 28, 20};
  for (const auto& p : get(u, "parameters")) {
    std::string law_params;
    for (const char* k : {"mean", "std", "mu_ln", "sigma_ln", "min", "max", "lower", "upper"})
      if (get(p, k).is_number()) law_params += (law_params.empty() ? "" : ", ") + std::string(k) + " " + fmt(get(p, k));
    pt.rows.push_back(
        {str(get(p, "name")), str(get(p, "pointer")), str(get(p, "distribution")), law_params, str(get(p, "source"), "—")});
  }
}

// Each check's probability of exceedance and characteristic response, its notes, and the adaptive
// sampling's stages.
void uncertainty_estimates(Builder& b, const json& u, const std::string& level) {
  auto& et = b.table("uncertainty-estimates",
                     "Probability of exceeding each limit and the characteristic response (" + level + " intervals)",
                     {"check", "limit", "runs", "exceeding", "P(exceed)", "Wilson", "Clopper-Pearson",
                      str(get(u, "statistic"), "statistic") + " (bootstrap)", "status"});
  et.widths = {14, 8, 6, 8, 9, 14, 14, 17, 10};
  for (const auto& c : get(u, "checks")) {
    const std::string st = str(get(c, "status"), "");
    et.rows.push_back({str(get(c, "id")), fmt(get(c, "limit")) + " " + pretty_unit(str(get(c, "unit"), "")), fmt(get(c, "n")),
                       fmt(get(c, "n_exceeding")), fmt(get(c, "probability_of_exceedance")), interval_text(get(c, "wilson")),
                       interval_text(get(c, "clopper_pearson")),
                       fmt(get(c, "characteristic")) + " " + interval_text(get(c, "characteristic_bootstrap")),
                       st == "ok"            ? "complete"
                       : st == "not_checked" ? "not checked"
                                             : "INCOMPLETE"});
    et.status.push_back(st == "ok" ? "" : "warn");
  }
  for (const auto& c : get(u, "checks"))
    for (const char* k : {"note", "variation_note", "contact_loss_note", "characteristic_note"})
      if (get(c, k).is_string()) b.note(str(get(c, "id")) + ": " + str(get(c, k)));
  for (const auto& n : get(u, "notes")) b.note(str(n));
  if (const json& a = get(u, "adaptive"); a.is_object()) {
    std::string stages;
    for (const auto& st : get(a, "stages"))
      stages += (stages.empty() ? "" : ", ") + fmt(get(st, "samples")) + " runs: ±" + fmt(get(st, "half_width"));
    b.para("Adaptive sampling: the sample count was doubled from " + fmt(get(a, "initial_samples")) + " until the " +
           str(get(a, "estimate")) + " of " + str(get(a, "check")) + " had a half width of at most " + fmt(get(a, "half_width")) +
           " (at most " + fmt(get(a, "max_samples")) + " samples): " + stages + " — " +
           (get(a, "reached") == true ? "reached." : "NOT reached: the estimate holds with its wider interval."));
  }
}

// Histogram and empirical CDF of one check's base-sample responses (A, and B with sensitivity: the
// pick-freeze runs, named with an 'x', left out), with the limit; false if there is no response.
bool response_distribution(Builder& b, const json& u, const json& c) {
  const std::string id = str(get(c, "id"));
  std::vector<double> y;
  const json& resp = get(c, "responses");
  const json& runs = get(u, "run_values");
  for (std::size_t k = 0; k < resp.size(); ++k) {
    const std::string name = k < runs.size() ? str(get(runs[k], "name"), "") : "";
    if (resp[k].is_number() && name.find('x') == std::string::npos) y.push_back(resp[k].get<double>());
  }
  std::sort(y.begin(), y.end());
  if (y.empty()) return false;
  const double limit = number_or(get(c, "limit"), NAN);
  const double lo = std::min(y.front(), limit), hi = std::max(y.back(), limit);
  const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(y.size()))), 5, 30);
  const double w = (hi - lo) / bins > 0 ? (hi - lo) / bins : 1.0;
  std::vector<double> centres, counts(static_cast<std::size_t>(bins), 0.0);
  for (int k = 0; k < bins; ++k) centres.push_back(lo + (k + 0.5) * w);
  for (double v : y) counts[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((v - lo) / w)))] += 1.0;
  std::vector<double> cdf_x, cdf_y;
  for (std::size_t k = 0; k < y.size(); ++k) {
    cdf_x.push_back(y[k]);
    cdf_y.push_back(static_cast<double>(k + 1) / static_cast<double>(y.size()));
  }
  const std::string unit = pretty_unit(str(get(c, "unit"), ""));
  json lim = json::array({{{"x", limit}, {"label", "limit " + fmt(limit) + " " + unit}, {"color", "#d62728"}, {"ls", "--"}}});
  json panels = json::array();
  panels.push_back({{"xlabel", id + " response (" + unit + ")"},
                    {"ylabel", "runs"},
                    {"series", json::array({{{"x", centres}, {"y", counts}, {"style", "bars"}, {"width", 0.9 * w}}})},
                    {"vlines", lim},
                    {"legend", true}});
  panels.push_back({{"xlabel", id + " response (" + unit + ")"},
                    {"ylabel", "empirical CDF"},
                    {"series", json::array({{{"x", cdf_x}, {"y", cdf_y}, {"style", "step"}, {"label", "runs"}}})},
                    {"vlines", lim},
                    {"ylim", {0.0, 1.0}}});
  b.figure("fig-uncertainty-" + id, "Distribution of the runs' " + id + " response with the limit (summary.json uncertainty).",
           {{"panels", panels}, {"columns", 2}});
  return true;
}

// Convergence of one check's two estimates with the sample count, with their intervals.
void estimate_convergence(Builder& b, const json& u, const json& c, const std::string& level) {
  const std::string id = str(get(c, "id"));
  const double limit = number_or(get(c, "limit"), NAN);
  const std::string unit = pretty_unit(str(get(c, "unit"), ""));
  std::vector<double> n, p, plo, phi, ch, clo, chi;
  for (const auto& e : get(c, "convergence")) {
    n.push_back(number_or(get(e, "n"), NAN));
    p.push_back(number_or(get(e, "probability_of_exceedance"), NAN));
    plo.push_back(number_or(get(get(e, "wilson"), 0), NAN));
    phi.push_back(number_or(get(get(e, "wilson"), 1), NAN));
    ch.push_back(number_or(get(e, "characteristic"), NAN));
    clo.push_back(number_or(get(get(e, "characteristic_bootstrap"), 0), NAN));
    chi.push_back(number_or(get(get(e, "characteristic_bootstrap"), 1), NAN));
  }
  json conv = json::array();
  conv.push_back(
      {{"xlabel", "runs"},
       {"ylabel", "P(exceed)"},
       {"xscale", "log"},
       {"xticks", n},
       {"series",
        json::array({{{"x", n}, {"y", p}, {"lo", plo}, {"hi", phi}, {"style", "interval"}, {"label", "Wilson " + level}}})}});
  conv.push_back(
      {{"xlabel", "runs"},
       {"ylabel", str(get(u, "statistic"), "statistic") + " (" + unit + ")"},
       {"xscale", "log"},
       {"xticks", n},
       {"series",
        json::array({{{"x", n}, {"y", ch}, {"lo", clo}, {"hi", chi}, {"style", "interval"}, {"label", "bootstrap " + level}}})},
       {"hlines", json::array({limit_line(limit, "limit")})}});
  b.figure("fig-uncertainty-convergence-" + id,
           "Convergence of the probability of exceedance and of the characteristic value of " + id +
               " with the number of runs (the first n runs of the design).",
           {{"panels", conv}, {"columns", 2}});
}

// One check's Sobol' indices, table and figure, or why there are none.
void sobol_indices(Builder& b, const json& u, const json& c, const std::string& level) {
  const std::string id = str(get(c, "id"));
  const json& sens = get(c, "sensitivity");
  if (sens.is_object() && !get(sens, "first_order").is_array())
    b.note(id + ": Sobol' indices " + str(get(sens, "status"), "not available"));
  if (!sens.is_object() || !get(sens, "first_order").is_array()) return;
  std::vector<std::string> labels;
  for (const auto& pn : get(u, "parameters")) labels.push_back(str(get(pn, "name")));
  auto& st = b.table(
      "sobol-" + id,
      "Sobol' indices of the " + id + " response (" + level + " bootstrap intervals; " + str(get(sens, "estimators"), "") + ")",
      {"parameter", "first order", "interval", "total", "interval"});
  json first = json::array(), total = json::array(), flo = json::array(), fhi = json::array(), tlo = json::array(),
       thi = json::array();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    st.rows.push_back({labels[i], fmt(get(get(sens, "first_order"), i)), interval_text(get(get(sens, "first_order_ci"), i)),
                       fmt(get(get(sens, "total"), i)), interval_text(get(get(sens, "total_ci"), i))});
    first.push_back(get(get(sens, "first_order"), i));
    total.push_back(get(get(sens, "total"), i));
    flo.push_back(get(get(get(sens, "first_order_ci"), i), 0));
    fhi.push_back(get(get(get(sens, "first_order_ci"), i), 1));
    tlo.push_back(get(get(get(sens, "total_ci"), i), 0));
    thi.push_back(get(get(get(sens, "total_ci"), i), 1));
  }
  b.figure("fig-sobol-" + id, "Sensitivity of the " + id + " response: first-order and total Sobol' indices.",
           {{"panels",
             json::array(
                 {{{"ylabel", "Sobol' index"},
                   {"xticklabels", labels},
                   {"series",
                    json::array(
                        {{{"y", first}, {"lo", flo}, {"hi", fhi}, {"style", "grouped"}, {"slot", 0}, {"label", "first order"}},
                         {{"y", total}, {"lo", tlo}, {"hi", thi}, {"style", "grouped"}, {"slot", 1}, {"label", "total"}}})}}})},
            {"columns", 1}});
}

void uncertainty_chapter(Builder& b, const RunFolder& f) {
  const json& u = get(f.summary, "uncertainty");
  if (!u.is_object()) return;
  b.heading("5 Uncertain parameters", 2, true, "uncertainty");
  b.para("Each run is the campaign with the parameters below set to one draw of a " + str(get(u, "design")) + " design of " +
         fmt(get(u, "samples")) + " samples (seed " + fmt(get(u, "seed")) + ", " + fmt(get(u, "runs")) + " runs" +
         (get(u, "sensitivity") == true ? ", pick-freeze design for Sobol' indices" : "") + "); the rail irregularities are " +
         (str(get(u, "irregularities")) == "join"
              ? "joined (run n sees realisation n only)"
              : "crossed (each run's response is the checked statistic over its realisations)") +
         ". A run's response is what the verdict takes over the nominal groups, taken over the run's own cases. The verdicts of "
         "§4 remain those of the nominal campaign; these results say how likely the limits are exceeded when the "
         "parameters vary as stated, and which parameter drives the response.");
  uncertain_parameters_table(b, u);
  const std::string level = fmt_percent(number_or(get(u, "confidence"), 0.95));
  uncertainty_estimates(b, u, level);
  for (const auto& c : get(u, "checks")) {
    const std::string id = str(get(c, "id"));
    if (str(get(c, "status")) == "not_checked") continue;  // said in the notes above
    if (str(get(c, "status")) != "ok") {
      b.missing(id + ": the runs' estimates (a run has a failed or unfinished case; see §3.4)");
      continue;
    }
    if (!response_distribution(b, u, c)) continue;  // no response: no figures
    estimate_convergence(b, u, c, level);
    sobol_indices(b, u, c, level);
  }
}

}  // namespace viaduct::reports::detail
