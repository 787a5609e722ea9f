#pragma once
// Estimators of a Monte-Carlo reliability study: binomial confidence intervals of a failure probability,
// percentile bootstrap intervals, and Sobol' sensitivity indices from a pick-freeze design.
// Every random draw follows the reproducibility contract of campaigns/statistics/sampling.hpp (tag_bootstrap);
// sums run in index order, so a result is a pure function of the arguments.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace viaduct::campaigns {

struct Interval {
  double lower = 0.0, upper = 0.0;
};

// Wilson (1927) score interval of a binomial proportion, k successes in n trials (1 ≤ n, k ≤ n).
Interval wilson_interval(std::size_t k, std::size_t n, double confidence = 0.95);

// Clopper & Pearson (1934) exact interval: P(X ≥ k | lower) = P(X ≤ k | upper) = (1 − c)/2, binomial
// tails summed in log space (lgamma), bisection on p; k = 0 → lower 0, k = n → upper 1.
Interval clopper_pearson_interval(std::size_t k, std::size_t n, double confidence = 0.95);

// Percentile p ∈ [0, 100] of sorted values, Hyndman & Fan (1996) type 7 (linear between order
// statistics, h = (n − 1) p/100). Empty: NaN. The one percentile of the project (cells, checks, bootstrap).
double percentile_sorted(const std::vector<double>& sorted, double p);
// The same of unsorted values; throws std::invalid_argument for an empty sample or p outside [0, 100].
double percentile_type7(std::vector<double> v, double p);

// Percentile bootstrap (Efron 1979) of statistic(y): resample r draws y.size() indices with replacement,
// random_index(seed, tag_bootstrap, r, i, n); the (1 − c)/2 and (1 + c)/2 type-7 percentiles of the
// n_resamples statistic values.
Interval bootstrap_interval(const std::vector<double>& y, const std::function<double(const std::vector<double>&)>& statistic,
                            int n_resamples, std::uint64_t seed, double confidence = 0.95);

// Sobol' indices by the pick-freeze design: fA[k], fB[k], fAB[i][k] = f at row k of A with column i
// taken from B. first[i] = mean(fB (fAB_i − fA)) / V, Saltelli et al. (2010) Table 2 (b);
// total[i] = mean((fA − fAB_i)²) / (2V), Jansen (1999), Saltelli et al. (2010) Table 2 (f);
// V the sample variance of fA and fB pooled. Percentile bootstrap intervals of both, the n rows resampled
// jointly (the same rows for every index), drawn as in bootstrap_interval; a resample whose pooled
// variance is 0 is left out; n_bootstrap = 0 leaves first_ci and total_ci empty. Throws
// std::invalid_argument for fewer than 2 rows, lengths that differ or an output of zero variance.
struct SobolIndices {
  std::vector<double> first, total;
  std::vector<Interval> first_ci, total_ci;
  double variance = 0.0;
};
SobolIndices sobol_indices(const std::vector<double>& fA, const std::vector<double>& fB,
                           const std::vector<std::vector<double>>& fAB, int n_bootstrap, std::uint64_t seed,
                           double confidence = 0.95);

}  // namespace viaduct::campaigns
