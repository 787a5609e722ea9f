#include "campaigns/statistics/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "campaigns/statistics/sampling.hpp"

namespace viaduct::campaigns {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void check_confidence(double c) {
  if (!(c > 0.0 && c < 1.0)) throw std::invalid_argument("confidence " + std::to_string(c) + " must lie in (0, 1)");
}

void check_binomial(std::size_t k, std::size_t n, double confidence) {
  if (n == 0) throw std::invalid_argument("binomial interval: n = 0 trials");
  if (k > n) throw std::invalid_argument("binomial interval: k = " + std::to_string(k) + " > n = " + std::to_string(n));
  check_confidence(confidence);
}

// The binomial log-pmf ln C(n,i) + i ln p + (n − i) ln(1 − p).
double log_pmf(std::size_t n, std::size_t i, double p) {
  const double lc = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0);
  return lc + i * std::log(p) + (n - i) * std::log1p(-p);
}

// Terms below e^-50 of the largest are left out: the pmf is log-concave, so every further term is
// smaller still and, for n ≤ 10^12, all of them together are below 1e-16 of the sum.
constexpr double log_cut = 50.0;

// ln P(lo ≤ X ≤ hi | n, p), 0 < p < 1, by log-sum-exp around the largest term (the pmf's mode
// floor((n + 1) p), clamped into [lo, hi]); the kept terms summed in index order.
double log_tail(std::size_t n, std::size_t lo, std::size_t hi, double p) {
  const double mode = std::floor((n + 1.0) * p);
  const std::size_t m = std::clamp(static_cast<std::size_t>(std::min(mode, static_cast<double>(n))), lo, hi);
  const double top = log_pmf(n, m, p);
  std::size_t first = m, last = m;
  while (first > lo && log_pmf(n, first - 1, p) - top > -log_cut) --first;
  while (last < hi && log_pmf(n, last + 1, p) - top > -log_cut) ++last;
  double s = 0.0;
  for (std::size_t i = first; i <= last; ++i) s += std::exp(log_pmf(n, i, p) - top);
  return top + std::log(s);
}

// The p in (0,1) where the monotone g(p) crosses target, by bisection to double precision.
template <class G>
double bisect(G g, double target, bool increasing) {
  double lo = 0.0, hi = 1.0;
  constexpr int max_halvings = 1100;  // 2^-1074 is the smallest double: enough for any root in (0,1)
  for (int it = 0; it < max_halvings; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if ((g(mid) < target) == increasing) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

// The pick-freeze estimates for the rows listed (with repeats for a bootstrap resample).
struct Estimate {
  std::vector<double> first, total;
  double variance = 0.0;
};

Estimate estimate(const std::vector<double>& fA, const std::vector<double>& fB, const std::vector<std::vector<double>>& fAB,
                  const std::vector<std::size_t>& rows) {
  const double n = static_cast<double>(rows.size());
  double sum = 0.0;
  for (const std::size_t k : rows) sum += fA[k] + fB[k];
  const double mean = sum / (2.0 * n);
  double ss = 0.0;
  for (const std::size_t k : rows) ss += (fA[k] - mean) * (fA[k] - mean) + (fB[k] - mean) * (fB[k] - mean);
  Estimate e;
  e.variance = ss / (2.0 * n - 1.0);  // the pooled sample variance of fA and fB
  for (const auto& fi : fAB) {
    double s1 = 0.0, st = 0.0;
    for (const std::size_t k : rows) {
      s1 += fB[k] * (fi[k] - fA[k]);            // Saltelli et al. (2010) Table 2 (b)
      st += (fA[k] - fi[k]) * (fA[k] - fi[k]);  // Jansen (1999), Saltelli et al. (2010) Table 2 (f)
    }
    e.first.push_back(s1 / n / e.variance);
    e.total.push_back(st / (2.0 * n) / e.variance);
  }
  return e;
}

std::vector<std::size_t> resample(std::size_t n, std::uint64_t r, std::uint64_t seed) {
  std::vector<std::size_t> rows(n);
  for (std::size_t i = 0; i < n; ++i) rows[i] = random_index(seed, tag_bootstrap, r, i, n);
  return rows;
}

Interval percentile_interval(std::vector<double> values, double confidence) {
  if (values.empty()) return {nan, nan};
  std::sort(values.begin(), values.end());
  return {percentile_type7(values, 50.0 * (1.0 - confidence)), percentile_type7(values, 50.0 * (1.0 + confidence))};
}

void check_pick_freeze(const std::vector<double>& fA, const std::vector<double>& fB, const std::vector<std::vector<double>>& fAB,
                       int n_bootstrap, double confidence) {
  if (fA.size() < 2) throw std::invalid_argument("sobol_indices: at least 2 rows, got " + std::to_string(fA.size()));
  if (fB.size() != fA.size()) throw std::invalid_argument("sobol_indices: fA and fB differ in length");
  for (std::size_t i = 0; i < fAB.size(); ++i)
    if (fAB[i].size() != fA.size())
      throw std::invalid_argument("sobol_indices: fAB[" + std::to_string(i) + "] has " + std::to_string(fAB[i].size()) +
                                  " rows, fA has " + std::to_string(fA.size()));
  if (n_bootstrap < 0) throw std::invalid_argument("sobol_indices: n_bootstrap must be >= 0");
  check_confidence(confidence);
}

}  // namespace

Interval wilson_interval(std::size_t k, std::size_t n, double confidence) {
  check_binomial(k, n, confidence);
  // Wilson (1927): (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), z = Φ^-1((1 + c)/2).
  const double z = normal_quantile(0.5 * (1.0 + confidence));
  const double nn = static_cast<double>(n), p = k / nn, z2 = z * z;
  const double centre = (p + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half = z / (1.0 + z2 / nn) * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

Interval clopper_pearson_interval(std::size_t k, std::size_t n, double confidence) {
  check_binomial(k, n, confidence);
  const double log_target = std::log(0.5 * (1.0 - confidence));
  Interval ci{0.0, 1.0};
  // Clopper & Pearson (1934): lower solves P(X ≥ k | p) = (1 − c)/2 (increasing in p), upper solves
  // P(X ≤ k | p) = (1 − c)/2 (decreasing in p).
  if (k > 0) ci.lower = bisect([&](double p) { return log_tail(n, k, n, p); }, log_target, true);
  if (k < n) ci.upper = bisect([&](double p) { return log_tail(n, 0, k, p); }, log_target, false);
  return ci;
}

double percentile_type7(std::vector<double> v, double p) {
  if (v.empty()) throw std::invalid_argument("percentile of an empty sample");
  if (!(p >= 0.0 && p <= 100.0)) throw std::invalid_argument("percentile " + std::to_string(p) + " outside [0, 100]");
  std::sort(v.begin(), v.end());
  return percentile_sorted(v, p);
}

double percentile_sorted(const std::vector<double>& v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(v.size()) - 1.0) * p / 100.0;  // Hyndman & Fan (1996) type 7
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= v.size()) return v.back();
  return v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]);
}

Interval bootstrap_interval(const std::vector<double>& y, const std::function<double(const std::vector<double>&)>& statistic,
                            int n_resamples, std::uint64_t seed, double confidence) {
  if (y.empty()) throw std::invalid_argument("bootstrap of an empty sample");
  if (n_resamples < 1) throw std::invalid_argument("bootstrap: n_resamples must be >= 1");
  check_confidence(confidence);
  std::vector<double> values(n_resamples), ys(y.size());
  for (int r = 0; r < n_resamples; ++r) {
    const auto rows = resample(y.size(), r, seed);
    for (std::size_t i = 0; i < rows.size(); ++i) ys[i] = y[rows[i]];
    values[r] = statistic(ys);
  }
  return percentile_interval(values, confidence);
}

SobolIndices sobol_indices(const std::vector<double>& fA, const std::vector<double>& fB,
                           const std::vector<std::vector<double>>& fAB, int n_bootstrap, std::uint64_t seed, double confidence) {
  check_pick_freeze(fA, fB, fAB, n_bootstrap, confidence);
  std::vector<std::size_t> all(fA.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  const Estimate point = estimate(fA, fB, fAB, all);
  if (!(point.variance > 0.0)) throw std::invalid_argument("sobol_indices: the output has zero variance");
  SobolIndices out{point.first, point.total, {}, {}, point.variance};
  if (n_bootstrap == 0) return out;
  // A resample whose pooled variance is 0 (e.g. an indicator with no failure drawn) has no index: it is left out.
  std::vector<std::vector<double>> first(fAB.size()), total(fAB.size());
  for (int r = 0; r < n_bootstrap; ++r) {
    const Estimate e = estimate(fA, fB, fAB, resample(fA.size(), r, seed));
    if (!(e.variance > 0.0)) continue;
    for (std::size_t i = 0; i < fAB.size(); ++i) {
      first[i].push_back(e.first[i]);
      total[i].push_back(e.total[i]);
    }
  }
  for (std::size_t i = 0; i < fAB.size(); ++i) {
    out.first_ci.push_back(percentile_interval(first[i], confidence));
    out.total_ci.push_back(percentile_interval(total[i], confidence));
  }
  return out;
}

}  // namespace viaduct::campaigns
