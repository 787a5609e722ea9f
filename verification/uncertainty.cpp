// Uncertain parameters (issue 23, docs/uncertainty.md): the probability of exceedance of a response whose
// law is known in closed form, and Sobol' indices of a test function with exact indices.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "campaigns/procedure/summarise.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/statistics/estimators.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/runner.hpp"
#include "campaigns/statistics/sampling.hpp"
#include "input/json_input.hpp"
#include "verification/groups.hpp"

namespace viaduct::verification {
namespace {

using json = nlohmann::json;

// A bare 20 m deck under HSLM-A1 around its first resonance (v = n0·D ≈ 294 km/h), one mode.
json resonance(double damping_ratio) {
  return {
      {"schema", campaigns::campaign_schema},
      {"name", "verification: single-mode resonance"},
      {"bridge",
       {{"spans_m", {20.0}}, {"EI_Nm2", 2.0e10}, {"mass_kg_per_m", 15000}, {"damping_ratio", damping_ratio}, {"element_m", 1.0}}},
      {"outputs", {{"sections_m", {10.0}}}},
      {"trains",
       {{{"name", "hslm"},
         {"solver", "modal"},
         {"modal", {{"n_modes", 1}}},
         {"trains", {"HSLM-A1"}},
         {"speeds", {{"kmh", {280, 295, 310}}}}}}},
      {"checks", {{"line_speed_kmh", 260}}},
      {"convergence", false}};
}

// The summary of a campaign run in memory (every case, in case order).
json summary_of(const json& root) {
  const campaigns::Campaign c = campaigns::parse_campaign(root);
  const auto prepared = campaigns::prepare(c);
  const std::vector<campaigns::Case> cases = campaigns::expand_cases(c);
  std::vector<campaigns::CaseResult> results;
  for (const campaigns::Case& k : cases) results.push_back(campaigns::run_case(*prepared, k));
  return campaigns::summarise(*prepared, cases, results).json;
}

double deck_verdict(const json& s) {
  for (const auto& v : s.at("verdicts"))
    if (v.at("id") == "deck_acceleration") return v.at("value").get<double>();
  return std::nan("");
}

CaseResult lognormal_damping() {
  CaseResult r;
  constexpr double median = 0.01, sigma_ln = 0.4, q = 0.25;
  constexpr int n = 32;
  r.purpose =
      "A campaign with an uncertain damping ratio ζ, lognormal (median 1 %, σ_ln 0.4), 32 Sobol' runs of a 20 m deck "
      "under HSLM-A1 at its first resonance (one mode). The peak deck acceleration Y(ζ) falls with ζ, so with the "
      "limit set to Y(ζ_q), ζ_q the 25 % quantile of ζ, P(Y > limit) = P(ζ < ζ_q) = 0.25 exactly.";
  r.reference =
      "The closed form P = Φ((ln ζ_q − μ)/σ) = q; a 2^m-point Sobol' design in one dimension has one point in each "
      "[k/N, (k+1)/N), so the estimate must be within 1/N of q, and both confidence intervals must contain q. The "
      "runs' responses, ordered by ζ, must fall (the monotonicity the closed form rests on).";
  r.source = "Lognormal law (closed form); Sobol' net property (Niederreiter 1992); HSLM-A1: EN 1991-2 Table 6.3 [V2]";
  const double zeta_q = median * std::exp(sigma_ln * campaigns::normal_quantile(q));
  const double limit = deck_verdict(summary_of(resonance(zeta_q)));
  json u = resonance(median);
  u["limits"] = {
      {"deck_acceleration_ballasted_ms2", {{"value", limit}, {"source", "verification: Y at the 25 % damping quantile"}}}};
  u["uncertain"] = {{"parameters",
                     {{{"pointer", "/bridge/damping_ratio"},
                       {"distribution", "lognormal"},
                       {"mu_ln", std::log(median)},
                       {"sigma_ln", sigma_ln}}}},
                    {"samples", n},
                    {"seed", 3}};
  const json s = summary_of(u);
  const json& deck = s.at("uncertainty").at("checks").at(0);
  const double p = deck.at("probability_of_exceedance").get<double>();
  add_check(r, "P(Y > Y(ζ_0.25)) from 32 Sobol' runs", p, q, 1.0 / n, Criterion::absolute);
  auto outside = [&](const char* key) {
    const auto i = deck.at(key).get<std::vector<double>>();
    return std::max({0.0, i[0] - q, q - i[1]});
  };
  add_check(r, "distance of q outside the Wilson 95 % interval", outside("wilson"), 0.0, 0.0, Criterion::absolute);
  add_check(r, "distance of q outside the Clopper–Pearson 95 % interval", outside("clopper_pearson"), 0.0, 0.0,
            Criterion::absolute);
  const auto y = deck.at("responses").get<std::vector<double>>();
  std::vector<std::pair<double, double>> by_zeta;
  for (std::size_t k = 0; k < y.size(); ++k)
    by_zeta.emplace_back(s.at("uncertainty").at("run_values").at(k).at("values").at(0).get<double>(), y[k]);
  std::sort(by_zeta.begin(), by_zeta.end());
  double rises = 0.0;
  for (std::size_t k = 1; k < by_zeta.size(); ++k) rises += by_zeta[k].second >= by_zeta[k - 1].second;
  add_check(r, "responses that do not fall as ζ grows", rises, 0.0, 0.0, Criterion::absolute);
  finish(r);
  return r;
}

CaseResult sobol_ishigami() {
  CaseResult r;
  r.purpose =
      "The Sobol' estimators the uncertainty chapter uses (first order Saltelli et al. 2010, total Jansen 1999, "
      "pick-freeze design of the production sampler: 2^14 Sobol' points in 6 dimensions) on the Ishigami function "
      "f = sin x1 + 7 sin² x2 + 0.1 x3⁴ sin x1, x_i ~ U(−π, π).";
  r.reference = "The exact indices of the Ishigami function (closed forms of its variance decomposition).";
  r.source = "Ishigami & Homma (1990); Saltelli et al. (2010) Comput. Phys. Commun. 181; Jansen (1999)";
  constexpr double a = 7.0, b = 0.1, pi = std::numbers::pi;
  const double v1 = 0.5 * std::pow(1.0 + b * std::pow(pi, 4) / 5.0, 2), v2 = a * a / 8.0;
  const double v13 = b * b * std::pow(pi, 8) * (1.0 / 18.0 - 1.0 / 50.0);
  const double v = v1 + v2 + v13;
  const std::size_t n = 1 << 14;
  const auto u = campaigns::unit_design(campaigns::Design::sobol, n, 6, 11);
  auto f = [&](double x1, double x2, double x3) {
    return std::sin(x1) + a * std::pow(std::sin(x2), 2) + b * std::pow(x3, 4) * std::sin(x1);
  };
  auto x = [&](double unit) { return -pi + 2.0 * pi * unit; };
  std::vector<double> fa(n), fb(n);
  std::vector<std::vector<double>> fab(3, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const double a1 = x(u[k][0]), a2 = x(u[k][1]), a3 = x(u[k][2]), b1 = x(u[k][3]), b2 = x(u[k][4]), b3 = x(u[k][5]);
    fa[k] = f(a1, a2, a3);
    fb[k] = f(b1, b2, b3);
    fab[0][k] = f(b1, a2, a3);
    fab[1][k] = f(a1, b2, a3);
    fab[2][k] = f(a1, a2, b3);
  }
  const campaigns::SobolIndices si = campaigns::sobol_indices(fa, fb, fab, 0, 5);
  const double first[3] = {v1 / v, v2 / v, 0.0}, total[3] = {(v1 + v13) / v, v2 / v, v13 / v};
  for (int i = 0; i < 3; ++i) {
    add_check(r, "S" + std::to_string(i + 1), si.first[static_cast<std::size_t>(i)], first[i], 0.02, Criterion::absolute);
    add_check(r, "ST" + std::to_string(i + 1), si.total[static_cast<std::size_t>(i)], total[i], 0.02, Criterion::absolute);
  }
  finish(r);
  return r;
}

}  // namespace

std::vector<VerificationCase> uncertainty_cases() {
  return {
      {"uncertainty.lognormal_damping", "Probability of exceedance with a lognormal damping ratio (closed form)",
       "Uncertain parameters", false, lognormal_damping},
      {"uncertainty.sobol_ishigami", "Sobol' indices of the Ishigami function", "Uncertain parameters", false, sobol_ishigami},
  };
}

}  // namespace viaduct::verification
