#pragma once
// Sampling designs for uncertainty campaigns: points on the unit hypercube (Sobol', Latin hypercube),
// the input distributions they are mapped through, and the Gaussian copula that correlates them.
//
// REPRODUCIBILITY CONTRACT. Every random draw is Philox4x64-10 (Random123) with key = {seed, tag}, the
// tag naming the purpose (the constants below), and a counter that names the draw; nothing depends on
// time, thread or call order, so a design is a pure function of its arguments:
//   Sobol' digital shift of dimension j:  tag_sobol_shift, counter {j, 0, 0, 0}, shift = word0 >> 32;
//   LHS permutation of dimension j:       tag_lhs, counter {j, i, attempt, 0} (Fisher–Yates step i);
//   LHS position of point i in dim j:     tag_lhs, counter {j, i, 0, 1};
//   bootstrap resample r, draw i:         tag_bootstrap, counter {r, i, attempt, 0} (estimators.hpp).
// A uniform integer below `bound` is a 64-bit word w accepted when w < 2^64 − (2^64 mod bound), as
// w mod bound (no modulo bias; a rejected word moves to the next word, then the next attempt).
//
// OPEN INTERVAL. unit_design returns points strictly inside (0,1): a Sobol' point is the midpoint of its
// 2^-32 cell (the cell, hence every net stratum, is unchanged), an LHS position is (k + 1/2)·2^-53.
// Distribution::quantile and correlate_uniforms also clamp to [2^-53, 1 − 2^-53], so a law without
// truncation never maps to ±inf (Φ^-1(2^-53) = −8.13).

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace viaduct::campaigns {

inline constexpr std::uint64_t tag_sobol_shift = 1;
inline constexpr std::uint64_t tag_lhs = 2;
inline constexpr std::uint64_t tag_bootstrap = 3;

// Uniform integer in [0, bound) (bound ≥ 1) from Philox4x64-10, key {seed, tag}, counter {c0, c1, attempt, 0}.
std::uint64_t random_index(std::uint64_t seed, std::uint64_t tag, std::uint64_t c0, std::uint64_t c1, std::uint64_t bound);

enum class Design { sobol, lhs };

// n points in (0,1)^d, points[i][j] (i = sample, j = dimension), a pure function of (design, n, d, seed).
// sobol: Sobol' sequence, Joe & Kuo (2008) new-joe-kuo-6.21201 direction numbers, Gray-code order
//   (Antonov & Saleev 1979), points 0..n-1 of the digitally shifted sequence: dimension j XORed with a
//   32-bit Philox integer, so point 0 is not the origin and every 2^m-point prefix keeps its (t,m,s)-net
//   stratification. n ≤ 2^32, d ≤ max_sobol_dimensions().
// lhs: Latin hypercube (McKay, Beckman & Conover 1979): in each dimension a Fisher–Yates permutation of
//   the n strata and a uniform position inside each stratum.
// Throws std::invalid_argument for d < 1 or a design too large.
std::vector<std::vector<double>> unit_design(Design design, std::size_t n, int d, std::uint64_t seed);

// How many dimensions the built-in direction numbers cover.
int max_sobol_dimensions();

// The first n points of the unshifted sequence, x = integer / 2^32 (point 0 is the origin): the
// sequence SciPy's qmc.Sobol(d, scramble=False) gives, for the tests.
std::vector<std::vector<double>> sobol_points_unshifted(std::size_t n, int d);

// The unshifted point of index i (0 ≤ i < 2^32) as 32-bit integers x_j · 2^32, by its Gray code.
std::vector<std::uint32_t> sobol_point_bits(std::uint64_t i, int d);

double normal_cdf(double x);  // Φ(x) = erfc(−x/√2)/2

// Φ^-1(p), p in (0,1) (0 → −inf, 1 → +inf, otherwise NaN outside): Acklam's rational approximation
// (relative error 1.15e-9) refined by one Halley step on Φ computed with erf/erfc.
double normal_quantile(double p);

struct Distribution {
  enum class Kind { normal, lognormal, uniform };
  Kind kind = Kind::normal;
  double a = 0.0, b = 1.0;  // normal: mean, standard deviation; lognormal: mu, sigma of ln X; uniform: min, max
  double lower = -std::numeric_limits<double>::infinity();  // truncation (may be infinite): cdf, quantile
  double upper = std::numeric_limits<double>::infinity();   // and mean are of the truncated law

  double cdf(double x) const;
  double quantile(double u) const;  // u in [0,1] (clamped as above) → x = F^-1(F(lo) + u (F(hi) − F(lo)))
  double mean() const;              // closed form, truncated or not
};
// Distribution members throw std::invalid_argument for b ≤ 0 (normal, lognormal), a ≥ b (uniform),
// lower ≥ upper or a truncation interval of zero probability.

// Gaussian copula (Nataf 1962): rows of u (independent uniforms) → correlated uniforms Φ(L Φ^-1(u)), L the
// Cholesky factor of the normal-score correlation matrix R (d × d). Throws std::invalid_argument, naming
// the entry, if R is not square of the rows' width, not symmetric with unit diagonal or not positive
// definite.
std::vector<std::vector<double>> correlate_uniforms(const std::vector<std::vector<double>>& u,
                                                    const std::vector<std::vector<double>>& R);

}  // namespace viaduct::campaigns
