#include "campaigns/summary/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "campaigns/statistics/estimators.hpp"
#include "campaigns/summary/aggregate.hpp"
#include "input/json_input.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

namespace {

json interval_json(const Interval& i) { return json::array({i.lower, i.upper}); }

// Estimates from the first n responses.
json estimates(const std::vector<double>& y, double limit, const Statistic& stat, const UncertainSpec& s, std::uint64_t tag) {
  std::size_t k = 0;
  for (double v : y) k += v > limit;
  const std::size_t n = y.size();
  const auto st = [&](const std::vector<double>& v) { return statistic_of(v, stat); };
  return {{"n", n},
          {"n_exceeding", k},
          {"probability_of_exceedance", n ? static_cast<double>(k) / static_cast<double>(n) : 0.0},
          {"wilson", interval_json(wilson_interval(k, n, s.confidence))},
          {"clopper_pearson", interval_json(clopper_pearson_interval(k, n, s.confidence))},
          {"characteristic", st(y)},
          {"characteristic_bootstrap", interval_json(bootstrap_interval(y, st, s.bootstrap, s.seed ^ tag, s.confidence))}};
}

}  // namespace

namespace {

// The adaptive sampling's stages as the runner took them: initial, 2·initial … up to the N of y, each
// judged on its own estimate (the first n runs, as that stage's summary had it).
json adaptive_json(const AdaptiveSampling& ad, const std::vector<double>& y, double limit, Statistic characteristic,
                   const UncertainSpec& s, std::uint64_t tag) {
  json stages = json::array();
  for (std::size_t n = static_cast<std::size_t>(ad.initial_samples);; n = std::min(2 * n, y.size())) {
    const std::size_t m = std::min(n, y.size());
    const json e = estimates(std::vector<double>(y.begin(), y.begin() + static_cast<long>(m)), limit, characteristic, s, tag);
    const json& i = ad.estimate == "characteristic" ? e["characteristic_bootstrap"] : e["wilson"];
    stages.push_back({{"samples", m}, {"half_width", 0.5 * (i[1].get<double>() - i[0].get<double>())}});
    if (m >= y.size()) break;
  }
  const bool reached = stages.back()["half_width"].get<double>() <= ad.half_width;
  json aj = {{"check", ad.check},
             {"estimate", ad.estimate},
             {"half_width", ad.half_width},
             {"initial_samples", ad.initial_samples},
             {"max_samples", ad.max_samples},
             {"stages", stages},
             {"reached", reached}};
  if (!reached)
    aj["note"] = "the target half width was not reached with " + std::to_string(y.size()) + " samples (max_samples " +
                 std::to_string(ad.max_samples) + "): the estimate holds with its wider interval";
  return aj;
}

// First-order and total Sobol' indices of one check from the pick-freeze runs (A, B, then each A_B^i).
json sensitivity_json(const std::vector<double>& all, const UncertainSpec& s, std::uint64_t tag) {
  const std::size_t n = static_cast<std::size_t>(s.samples), d = s.parameters.size();
  std::vector<double> fa(all.begin(), all.begin() + static_cast<long>(n));
  std::vector<double> fb(all.begin() + static_cast<long>(n), all.begin() + static_cast<long>(2 * n));
  std::vector<std::vector<double>> fab(d);
  for (std::size_t i = 0; i < d; ++i)
    fab[i].assign(all.begin() + static_cast<long>((2 + i) * n), all.begin() + static_cast<long>((3 + i) * n));
  const SobolIndices si = sobol_indices(fa, fb, fab, s.bootstrap, s.seed ^ (tag + 1), s.confidence);
  json first_ci = json::array(), total_ci = json::array();
  for (std::size_t i = 0; i < d; ++i) {
    first_ci.push_back(interval_json(si.first_ci[i]));
    total_ci.push_back(interval_json(si.total_ci[i]));
  }
  return {{"first_order", si.first},
          {"total", si.total},
          {"first_order_ci", first_ci},
          {"total_ci", total_ci},
          {"variance", si.variance},
          {"estimators", "first order Saltelli et al. (2010), total Jansen (1999); bootstrap intervals"}};
}

// One check over the runs whose every case finished with a value: its estimates, mean and std, their
// convergence with the number of runs, the adaptive stages and the Sobol' indices where asked.
void add_estimates(json& cj, json& j, const Campaign& c, const UncertainResponses& r, std::size_t q, const std::vector<double>& y,
                   Statistic characteristic) {
  const UncertainSpec& s = c.uncertain;
  const std::vector<double>& all = r.responses[q];
  const std::uint64_t tag = 0x9e3779b97f4a7c15ull * (q + 1);
  cj.update(estimates(y, r.limits[q], characteristic, s, tag));
  // An upper fractile p is estimated only when some run lies beyond it, n ≥ 1/(1 − p) (20 runs for p95);
  // with fewer it is interpolated among the largest runs: said, next to the value.
  if (characteristic.kind == Statistic::Kind::percentile && characteristic.value > 50.0 && characteristic.value < 100.0) {
    const double need = std::ceil(1.0 / (1.0 - characteristic.value / 100.0) - 1e-9);
    if (static_cast<double>(y.size()) < need)
      cj["characteristic_note"] = "the characteristic value (" + characteristic.name + ") rests on " + std::to_string(y.size()) +
                                  " runs, fewer than 1/(1 - p) = " + format_number(need) +
                                  ": it is interpolated among the largest runs, not an estimate of the fractile (raise samples)";
  }
  double sum = 0.0, ss = 0.0;
  for (double v : y) sum += v;
  const double mean = sum / static_cast<double>(y.size());
  for (double v : y) ss += (v - mean) * (v - mean);
  cj["mean"] = mean;
  cj["std"] = y.size() > 1 ? std::sqrt(ss / static_cast<double>(y.size() - 1)) : 0.0;
  json conv = json::array();
  for (std::size_t n = 8; n < y.size(); n *= 2)
    conv.push_back(
        estimates(std::vector<double>(y.begin(), y.begin() + static_cast<long>(n)), r.limits[q], characteristic, s, tag + n));
  conv.push_back(estimates(y, r.limits[q], characteristic, s, tag));
  cj["convergence"] = conv;
  if (s.adaptive.enabled && s.adaptive.check == r.ids[q])
    j["adaptive"] = adaptive_json(s.adaptive, y, r.limits[q], characteristic, s, tag);
  // A response that does not vary (a parameter the checked quantity does not feel): no indices, said so.
  const double spread = cj["std"].get<double>();
  const bool varies = spread > 1e-9 * std::max(std::abs(mean), std::numeric_limits<double>::min());
  if (!varies)
    cj["variation_note"] = "the response does not vary measurably with the parameters (std " + format_number(spread) +
                           " against mean " + format_number(mean) + "): the parameters do not reach this check";
  if (s.sensitivity && !varies) cj["sensitivity"] = {{"status", "not computable: the response does not vary"}};
  if (s.sensitivity && varies) cj["sensitivity"] = sensitivity_json(all, s, tag);
}

// One check of the uncertainty section: its responses, completeness, contact losses and estimates.
json check_json(json& j, const Campaign& c, const UncertainResponses& r, std::size_t q, Statistic characteristic) {
  const UncertainSpec& s = c.uncertain;
  const std::vector<double>& all = r.responses[q];
  // The base sample: A, and B with the sensitivity design (independent draws of the same law).
  std::vector<double> y;
  std::size_t missing = 0;
  for (std::size_t k = 0; k < s.runs.size(); ++k)
    if (s.runs[k].role != UncertainRun::Role::AB) {
      if (std::isfinite(all[k])) y.push_back(all[k]);
      else ++missing;
    }
  json cj = {{"id", r.ids[q]},       {"quantity", r.quantities[q]},        {"unit", r.unit},
             {"limit", r.limits[q]}, {"limit_source", r.limit_sources[q]}, {"responses", all},
             {"n_missing", missing}};
  // Missing runs (a failed or unfinished case): no estimate, said so (the verdicts are incomplete too).
  // Every run finished but without a value (no passenger vehicle recorded): not checked, as the verdict.
  bool complete = true, valued = true;
  for (std::size_t k = 0; k < all.size(); ++k) {
    complete = complete && r.complete.at(k);
    valued = valued && std::isfinite(all[k]);
  }
  cj["status"] = !complete ? "incomplete" : valued ? "ok" : "not_checked";
  if (complete && !valued)
    cj["note"] = "no run has a value for this check (e.g. no passenger vehicle among the recorded car bodies)";
  std::size_t contact = 0;
  for (bool lost : r.contact_loss) contact += lost;
  cj["n_contact_loss_runs"] = contact;
  if (contact > 0)
    cj["contact_loss_note"] = std::to_string(contact) +
                              " run(s) lost wheel-rail contact in some case: the contact model then carries a tension the "
                              "wheel cannot (docs/interaction.md); their responses are counted as computed";
  if (complete && valued) add_estimates(cj, j, c, r, q, y, characteristic);
  return cj;
}

}  // namespace

json uncertainty_json(const Campaign& c, const UncertainResponses& r) {
  const UncertainSpec& s = c.uncertain;
  const Statistic characteristic = parse_statistic(s.characteristic, "/uncertain/characteristic");
  json j = {{"design", s.design == Design::sobol ? "sobol" : "lhs"},
            {"samples", s.samples},
            {"runs", s.runs.size()},
            {"seed", s.seed},
            {"irregularities", s.join ? "join" : "cross"},
            {"sensitivity", s.sensitivity},
            {"confidence", s.confidence},
            {"statistic", s.characteristic},
            {"case_statistic", c.checks.statistic.name},
            {"note",
             "each run is the campaign with the parameters' sampled values; its response to a check is the largest checked "
             "statistic of its cases (as the verdict over the nominal groups); the verdicts stay those of the nominal "
             "campaign"}};
  j["parameters"] = c.normalised.at("uncertain").at("parameters");
  j["notes"] = s.notes;
  json runs = json::array();
  for (const UncertainRun& run : s.runs) runs.push_back({{"name", run.name}, {"values", run.values}});
  j["run_values"] = runs;
  j["checks"] = json::array();
  for (std::size_t q = 0; q < r.ids.size(); ++q) {
    json cj = check_json(j, c, r, q, characteristic);  // (may add j["adaptive"]: no reference into j held)
    j["checks"].push_back(std::move(cj));
  }
  return j;
}

}  // namespace viaduct::campaigns
