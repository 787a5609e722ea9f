#include "campaigns/statistics/sampling.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace viaduct::campaigns {

namespace {

constexpr int sobol_bits = 32;             // direction numbers v_k = m_k 2^(32-k), k = 1..32
constexpr double two_pow_32 = 0x1.0p32;    // 2^32: a Sobol' integer → [0,1)
constexpr double unit_margin = 0x1.0p-53;  // the clamp of the open interval (sampling.hpp)
constexpr std::uint64_t max_sobol_points = std::uint64_t{1} << sobol_bits;

// Joe & Kuo (2008), "Constructing Sobol sequences with better two-dimensional projections", SIAM J. Sci.
// Comput. 30, file new-joe-kuo-6.21201, lines d = 2..64: s the degree of the primitive polynomial, a its
// inner coefficients a_1..a_{s-1} (a_1 the most significant bit), m_1..m_s the initial direction numbers.
// Dimension 1 is van der Corput's (every m_k = 1).
struct Polynomial {
  int s;
  std::uint32_t a;
  std::array<std::uint32_t, 9> m;
};

constexpr std::array<Polynomial, 63> joe_kuo = {{
    {1, 0, {1}},                                   // d = 2
    {2, 1, {1, 3}},                                // d = 3
    {3, 1, {1, 3, 1}},                             // d = 4
    {3, 2, {1, 1, 1}},                             // d = 5
    {4, 1, {1, 1, 3, 3}},                          // d = 6
    {4, 4, {1, 3, 5, 13}},                         // d = 7
    {5, 2, {1, 1, 5, 5, 17}},                      // d = 8
    {5, 4, {1, 1, 5, 5, 5}},                       // d = 9
    {5, 7, {1, 1, 7, 11, 19}},                     // d = 10
    {5, 11, {1, 1, 5, 1, 1}},                      // d = 11
    {5, 13, {1, 1, 1, 3, 11}},                     // d = 12
    {5, 14, {1, 3, 5, 5, 31}},                     // d = 13
    {6, 1, {1, 3, 3, 9, 7, 49}},                   // d = 14
    {6, 13, {1, 1, 1, 15, 21, 21}},                // d = 15
    {6, 16, {1, 3, 1, 13, 27, 49}},                // d = 16
    {6, 19, {1, 1, 1, 15, 7, 5}},                  // d = 17
    {6, 22, {1, 3, 1, 15, 13, 25}},                // d = 18
    {6, 25, {1, 1, 5, 5, 19, 61}},                 // d = 19
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},            // d = 20
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},             // d = 21
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},              // d = 22
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},               // d = 23
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},            // d = 24
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},             // d = 25
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},            // d = 26
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},              // d = 27
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},              // d = 28
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},             // d = 29
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},             // d = 30
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},             // d = 31
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},             // d = 32
    {7, 50, {1, 3, 1, 3, 5, 53, 69}},              // d = 33
    {7, 55, {1, 1, 5, 5, 23, 33, 13}},             // d = 34
    {7, 56, {1, 1, 7, 7, 1, 61, 123}},             // d = 35
    {7, 59, {1, 1, 7, 9, 13, 61, 49}},             // d = 36
    {7, 62, {1, 3, 3, 5, 3, 55, 33}},              // d = 37
    {8, 14, {1, 3, 1, 15, 31, 13, 49, 245}},       // d = 38
    {8, 21, {1, 3, 5, 15, 31, 59, 63, 97}},        // d = 39
    {8, 22, {1, 3, 1, 11, 11, 11, 77, 249}},       // d = 40
    {8, 38, {1, 3, 1, 11, 27, 43, 71, 9}},         // d = 41
    {8, 47, {1, 1, 7, 15, 21, 11, 81, 45}},        // d = 42
    {8, 49, {1, 3, 7, 3, 25, 31, 65, 79}},         // d = 43
    {8, 50, {1, 3, 1, 1, 19, 11, 3, 205}},         // d = 44
    {8, 52, {1, 1, 5, 9, 19, 21, 29, 157}},        // d = 45
    {8, 56, {1, 3, 7, 11, 1, 33, 89, 185}},        // d = 46
    {8, 67, {1, 3, 3, 3, 15, 9, 79, 71}},          // d = 47
    {8, 70, {1, 3, 7, 11, 15, 39, 119, 27}},       // d = 48
    {8, 84, {1, 1, 3, 1, 11, 31, 97, 225}},        // d = 49
    {8, 97, {1, 1, 1, 3, 23, 43, 57, 177}},        // d = 50
    {8, 103, {1, 3, 7, 7, 17, 17, 37, 71}},        // d = 51
    {8, 115, {1, 3, 1, 5, 27, 63, 123, 213}},      // d = 52
    {8, 122, {1, 1, 3, 5, 11, 43, 53, 133}},       // d = 53
    {9, 8, {1, 3, 5, 5, 29, 17, 47, 173, 479}},    // d = 54
    {9, 13, {1, 3, 3, 11, 3, 1, 109, 9, 69}},      // d = 55
    {9, 16, {1, 1, 1, 5, 17, 39, 23, 5, 343}},     // d = 56
    {9, 22, {1, 3, 1, 5, 25, 15, 31, 103, 499}},   // d = 57
    {9, 25, {1, 1, 1, 11, 11, 17, 63, 105, 183}},  // d = 58
    {9, 44, {1, 1, 5, 11, 9, 29, 97, 231, 363}},   // d = 59
    {9, 47, {1, 1, 5, 15, 19, 45, 41, 7, 383}},    // d = 60
    {9, 52, {1, 3, 7, 7, 31, 19, 83, 137, 221}},   // d = 61
    {9, 55, {1, 1, 1, 3, 23, 15, 111, 223, 83}},   // d = 62
    {9, 59, {1, 1, 5, 13, 31, 15, 55, 25, 161}},   // d = 63
    {9, 62, {1, 1, 3, 13, 25, 47, 39, 87, 257}},   // d = 64
}};

using Directions = std::array<std::uint32_t, sobol_bits>;

// v_k = v_{k-s} ^ (v_{k-s} >> s) ^ XOR_{j=1}^{s-1} a_j v_{k-j} for k > s: Bratley & Fox (1988), ACM TOMS
// 14(1) (Algorithm 659), the recurrence m_k = 2a_1 m_{k-1} ^ ... ^ 2^{s-1} a_{s-1} m_{k-s+1} ^ 2^s m_{k-s} ^ m_{k-s} scaled by
// 2^(32-k) (exact: the shift drops no bit for k ≤ 32).
Directions directions(int dim) {
  Directions v{};
  if (dim == 0) {
    for (int k = 0; k < sobol_bits; ++k) v[k] = std::uint32_t{1} << (sobol_bits - 1 - k);
    return v;
  }
  const Polynomial& p = joe_kuo[dim - 1];
  for (int k = 0; k < p.s; ++k) v[k] = p.m[k] << (sobol_bits - 1 - k);
  for (int k = p.s; k < sobol_bits; ++k) {
    v[k] = v[k - p.s] ^ (v[k - p.s] >> p.s);
    for (int j = 1; j < p.s; ++j)
      if ((p.a >> (p.s - 1 - j)) & 1u) v[k] ^= v[k - j];
  }
  return v;
}

std::vector<Directions> all_directions(int d) {
  std::vector<Directions> v(d);
  for (int j = 0; j < d; ++j) v[j] = directions(j);
  return v;
}

void check_sobol(std::size_t n, int d) {
  if (d < 1 || d > max_sobol_dimensions())
    throw std::invalid_argument("Sobol' design: " + std::to_string(d) + " dimensions, the direction numbers cover 1.." +
                                std::to_string(max_sobol_dimensions()));
  if (n > max_sobol_points)
    throw std::invalid_argument("Sobol' design: " + std::to_string(n) + " points, at most 2^32 with 32-bit direction numbers");
}

// Gray-code order (Antonov & Saleev 1979): point i = point i−1 ^ v_c, c the lowest set bit of i.
std::vector<std::vector<double>> sobol_design(std::size_t n, int d, const std::vector<std::uint32_t>& shift, double offset) {
  const auto v = all_directions(d);
  std::vector<std::uint32_t> x(shift);
  std::vector<std::vector<double>> out(n, std::vector<double>(d));
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const int c = std::countr_zero(static_cast<std::uint64_t>(i));
      for (int j = 0; j < d; ++j) x[j] ^= v[j][c];
    }
    for (int j = 0; j < d; ++j) out[i][j] = (x[j] + offset) / two_pow_32;
  }
  return out;
}

r123::Philox4x64::ctr_type philox(std::uint64_t seed, std::uint64_t tag, r123::Philox4x64::ctr_type ctr) {
  r123::Philox4x64 gen;
  const r123::Philox4x64::key_type key = {{seed, tag}};
  return gen(ctr, key);
}

std::vector<std::uint32_t> sobol_shift(int d, std::uint64_t seed) {
  std::vector<std::uint32_t> s(d);
  for (int j = 0; j < d; ++j)
    s[j] = static_cast<std::uint32_t>(philox(seed, tag_sobol_shift, {{std::uint64_t(j), 0, 0, 0}})[0] >> 32);
  return s;
}

// (w + 1/2) 2^-53 from the top 53 bits: strictly inside (0,1).
double open_unit(std::uint64_t w) { return (static_cast<double>(w >> 11) + 0.5) * 0x1.0p-53; }

std::vector<std::size_t> permutation(std::size_t n, std::uint64_t j, std::uint64_t seed) {
  std::vector<std::size_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = i;
  for (std::size_t i = n; i-- > 1;) std::swap(p[i], p[random_index(seed, tag_lhs, j, i, i + 1)]);  // Fisher & Yates (Durstenfeld)
  return p;
}

std::vector<std::vector<double>> lhs_design(std::size_t n, int d, std::uint64_t seed) {
  std::vector<std::vector<double>> out(n, std::vector<double>(d));
  for (int j = 0; j < d; ++j) {
    const auto p = permutation(n, j, seed);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = open_unit(philox(seed, tag_lhs, {{std::uint64_t(j), i, 0, 1}})[0]);
      const double k = static_cast<double>(p[i]);
      const double top = (k + 1.0) / n;
      out[i][j] = std::min((k + u) / n, std::nextafter(top, 0.0));  // rounding must not reach the next stratum
    }
  }
  return out;
}

double clamp_unit(double u) { return std::clamp(u, unit_margin, 1.0 - unit_margin); }

// Acklam (2003), "An algorithm for computing the inverse normal cumulative distribution function":
// rational approximations, relative error below 1.15e-9 on (0, 1/2].
double acklam(double p) {
  constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                          1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02, 6.680131188771972e+01,
                          -1.328068155288572e+01};
  constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                          -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;  // Acklam's break point between the tail and the central region
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// p in (0, 1/2]. One Halley step (Acklam 2003): e = Φ(x) − p, u = e √(2π) exp(x²/2), x ← x − u/(1 + x u/2).
// For p ≥ 1/4, Φ(x) − p = erf(x/√2)/2 − (p − 1/2), p − 1/2 exact (Sterbenz): no cancellation near x = 0.
// Below, erfc keeps its relative accuracy down the tail. Where exp(x²/2) overflows (p < 6e-311, subnormal,
// where Φ itself has lost digits) Acklam's value stays.
double lower_quantile(double p) {
  const double x = acklam(p);
  const double t = x / std::numbers::sqrt2;
  const double e = p >= 0.25 ? 0.5 * std::erf(t) - (p - 0.5) : 0.5 * std::erfc(-t) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  if (!std::isfinite(u)) return x;
  return x - u / (1.0 + 0.5 * x * u);
}

double normal_pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }

// Φ(β) − Φ(α) for α ≤ β, taken in the upper tail by symmetry when α > 0 (1 − 1 would cancel).
double mass(double alpha, double beta) {
  return alpha > 0.0 ? normal_cdf(-alpha) - normal_cdf(-beta) : normal_cdf(beta) - normal_cdf(alpha);
}

// Φ^-1(Φ(α) + u (Φ(β) − Φ(α))), in the upper tail by symmetry when α > 0.
double truncated_normal_quantile(double alpha, double beta, double u) {
  if (alpha > 0.0) return -truncated_normal_quantile(-beta, -alpha, 1.0 - u);
  const double z = normal_quantile(normal_cdf(alpha) + u * mass(alpha, beta));
  return std::clamp(z, alpha, beta);
}

using Kind = Distribution::Kind;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void check(const Distribution& D) {
  if (std::isnan(D.lower) || std::isnan(D.upper) || !(D.lower < D.upper))
    throw std::invalid_argument("distribution: truncation [" + num(D.lower) + ", " + num(D.upper) + "] is empty");
  if (!std::isfinite(D.a) || !std::isfinite(D.b)) throw std::invalid_argument("distribution: parameters must be finite");
  if (D.kind == Kind::uniform && !(D.a < D.b))
    throw std::invalid_argument("uniform distribution: min " + num(D.a) + " must be below max " + num(D.b));
  if (D.kind != Kind::uniform && !(D.b > 0.0))
    throw std::invalid_argument("distribution: standard deviation " + num(D.b) + " must be > 0");
}

// Standard-normal scores (α, β) of the truncation bounds; ln X for the lognormal (a bound ≤ 0 is −inf).
std::pair<double, double> scores(const Distribution& D) {
  auto score = [&](double x) {
    if (D.kind == Kind::normal) return (x - D.a) / D.b;
    if (x <= 0.0) return -std::numeric_limits<double>::infinity();
    return (std::log(x) - D.a) / D.b;
  };
  const double alpha = score(D.lower), beta = score(D.upper);
  if (!(mass(alpha, beta) > 0.0))
    throw std::invalid_argument("distribution: truncation [" + num(D.lower) + ", " + num(D.upper) + "] has zero probability");
  return {alpha, beta};
}

// The uniform law's support within the truncation.
std::pair<double, double> uniform_support(const Distribution& D) {
  const double lo = std::max(D.a, D.lower), hi = std::min(D.b, D.upper);
  if (!(lo < hi)) throw std::invalid_argument("uniform distribution: truncation misses [" + num(D.a) + ", " + num(D.b) + "]");
  return {lo, hi};
}

std::string entry(std::size_t i, std::size_t j) { return "R[" + std::to_string(i) + "][" + std::to_string(j) + "]"; }

// A matrix typed in decimal is symmetric digit for digit; this only forgives rounding in a computed one.
constexpr double symmetry_tolerance = 1e-12;

void check_correlation(const std::vector<std::vector<double>>& R) {
  const std::size_t d = R.size();
  if (d == 0) throw std::invalid_argument("correlation matrix R is empty");
  for (std::size_t i = 0; i < d; ++i) {
    if (R[i].size() != d)
      throw std::invalid_argument("correlation matrix: row " + std::to_string(i) + " has " + std::to_string(R[i].size()) +
                                  " entries, R is " + std::to_string(d) + " x " + std::to_string(d));
    if (!(std::abs(R[i][i] - 1.0) <= symmetry_tolerance))
      throw std::invalid_argument("correlation matrix: " + entry(i, i) + " = " + num(R[i][i]) + ", the diagonal must be 1");
    for (std::size_t j = 0; j < i; ++j)
      if (!(std::abs(R[i][j] - R[j][i]) <= symmetry_tolerance))
        throw std::invalid_argument("correlation matrix: " + entry(i, j) + " = " + num(R[i][j]) + " but " + entry(j, i) + " = " +
                                    num(R[j][i]) + ": not symmetric");
  }
}

// Cholesky–Banachiewicz: R = L Lᵀ, L lower triangular; a pivot ≤ 0 means R is not positive definite.
std::vector<std::vector<double>> cholesky(const std::vector<std::vector<double>>& R) {
  const std::size_t d = R.size();
  std::vector<std::vector<double>> L(d, std::vector<double>(d, 0.0));
  for (std::size_t i = 0; i < d; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      double s = R[i][j];
      for (std::size_t k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
      if (i == j) {
        if (!(s > 0.0))
          throw std::invalid_argument("correlation matrix is not positive definite: Cholesky pivot at " + entry(i, i) + " is " +
                                      num(s) + " (the leading " + std::to_string(i + 1) + " x " + std::to_string(i + 1) +
                                      " block is singular or indefinite)");
        L[i][i] = std::sqrt(s);
      } else {
        L[i][j] = s / L[j][j];
      }
    }
  }
  return L;
}

}  // namespace

std::uint64_t random_index(std::uint64_t seed, std::uint64_t tag, std::uint64_t c0, std::uint64_t c1, std::uint64_t bound) {
  if (bound == 0) throw std::invalid_argument("random_index: bound must be >= 1");
  constexpr std::uint64_t top = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t excess = (top % bound + 1) % bound;  // 2^64 mod bound
  for (std::uint64_t attempt = 0;; ++attempt) {
    const auto r = philox(seed, tag, {{c0, c1, attempt, 0}});
    for (const std::uint64_t w : r)
      if (w <= top - excess) return w % bound;
  }
}

int max_sobol_dimensions() { return static_cast<int>(joe_kuo.size()) + 1; }

std::vector<std::uint32_t> sobol_point_bits(std::uint64_t i, int d) {
  check_sobol(i, d);
  if (i >= max_sobol_points) throw std::invalid_argument("Sobol' point index " + std::to_string(i) + " is past 2^32 - 1");
  const std::uint64_t gray = i ^ (i >> 1);
  std::vector<std::uint32_t> x(d, 0);
  for (int j = 0; j < d; ++j) {
    const Directions v = directions(j);
    for (int k = 0; k < sobol_bits; ++k)
      if ((gray >> k) & 1u) x[j] ^= v[k];
  }
  return x;
}

std::vector<std::vector<double>> sobol_points_unshifted(std::size_t n, int d) {
  check_sobol(n, d);
  return sobol_design(n, d, std::vector<std::uint32_t>(d, 0), 0.0);
}

std::vector<std::vector<double>> unit_design(Design design, std::size_t n, int d, std::uint64_t seed) {
  if (d < 1) throw std::invalid_argument("design: " + std::to_string(d) + " dimensions, at least 1");
  if (design == Design::lhs) return lhs_design(n, d, seed);
  check_sobol(n, d);
  return sobol_design(n, d, sobol_shift(d, seed), 0.5);  // the midpoint of the 2^-32 cell: inside (0,1)
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

double normal_quantile(double p) {
  if (std::isnan(p) || p < 0.0 || p > 1.0) return std::numeric_limits<double>::quiet_NaN();
  if (p == 0.0) return -std::numeric_limits<double>::infinity();
  if (p == 1.0) return std::numeric_limits<double>::infinity();
  if (p > 0.5) return -lower_quantile(1.0 - p);  // 1 − p is exact for p ≥ 1/2 (Sterbenz)
  return lower_quantile(p);
}

double Distribution::cdf(double x) const {
  check(*this);
  if (std::isnan(x)) return x;
  if (x <= lower) return 0.0;
  if (x >= upper) return 1.0;
  if (kind == Kind::uniform) {
    const auto [lo, hi] = uniform_support(*this);
    return std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
  }
  const auto [alpha, beta] = scores(*this);
  if (kind == Kind::lognormal && x <= 0.0) return 0.0;
  const double z = kind == Kind::normal ? (x - a) / b : (std::log(x) - a) / b;
  if (z <= alpha) return 0.0;
  if (z >= beta) return 1.0;
  return std::clamp(mass(alpha, z) / mass(alpha, beta), 0.0, 1.0);
}

double Distribution::quantile(double u) const {
  check(*this);
  if (std::isnan(u)) return u;
  const double v = clamp_unit(u);
  if (kind == Kind::uniform) {
    const auto [lo, hi] = uniform_support(*this);
    return lo + v * (hi - lo);
  }
  const auto [alpha, beta] = scores(*this);
  const double z = truncated_normal_quantile(alpha, beta, v);
  const double x = kind == Kind::normal ? a + b * z : std::exp(a + b * z);
  return std::clamp(x, lower, upper);
}

double Distribution::mean() const {
  check(*this);
  if (kind == Kind::uniform) {
    const auto [lo, hi] = uniform_support(*this);
    return 0.5 * (lo + hi);
  }
  const auto [alpha, beta] = scores(*this);
  // Truncated normal: μ + σ (φ(α) − φ(β)) / Z, Z = Φ(β) − Φ(α), since φ'(z) = −z φ(z).
  if (kind == Kind::normal) return a + b * (normal_pdf(alpha) - normal_pdf(beta)) / mass(alpha, beta);
  // Truncated lognormal: exp(μ + σ²/2) (Φ(β − σ) − Φ(α − σ)) / Z, E[e^{σZ}; α < Z < β] by completing the square.
  return std::exp(a + 0.5 * b * b) * mass(alpha - b, beta - b) / mass(alpha, beta);
}

std::vector<std::vector<double>> correlate_uniforms(const std::vector<std::vector<double>>& u,
                                                    const std::vector<std::vector<double>>& R) {
  check_correlation(R);
  const auto L = cholesky(R);
  const std::size_t d = R.size();
  std::vector<std::vector<double>> out(u.size(), std::vector<double>(d));
  std::vector<double> z(d);
  for (std::size_t r = 0; r < u.size(); ++r) {
    if (u[r].size() != d)
      throw std::invalid_argument("correlate_uniforms: row " + std::to_string(r) + " has " + std::to_string(u[r].size()) +
                                  " values, R is " + std::to_string(d) + " x " + std::to_string(d));
    for (std::size_t j = 0; j < d; ++j) z[j] = normal_quantile(clamp_unit(u[r][j]));
    for (std::size_t i = 0; i < d; ++i) {
      double y = 0.0;
      for (std::size_t k = 0; k <= i; ++k) y += L[i][k] * z[k];
      out[r][i] = clamp_unit(normal_cdf(y));
    }
  }
  return out;
}

}  // namespace viaduct::campaigns
