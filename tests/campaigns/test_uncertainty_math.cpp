// The mathematics of uncertainty campaigns (campaigns/statistics/sampling.hpp, campaigns/statistics/estimators.hpp), checked
// against what this code did not produce: SciPy's Sobol' points, ndtri, binomtest and truncnorm, NumPy's
// percentile, the net property of digital sequences, the Ishigami function's closed-form indices and
// numerical integration of the densities.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "campaigns/statistics/estimators.hpp"
#include "campaigns/statistics/sampling.hpp"

using namespace viaduct::campaigns;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

struct ReferencePoint {
  std::uint64_t index;
  std::vector<std::uint64_t> bits;  // x_j · 2^32
};

std::vector<ReferencePoint> scipy_sobol_reference() {
  std::ifstream in(VIADUCT_SOURCE_DIR "/tests/campaigns/data/sobol_scipy_reference.txt");
  REQUIRE(in.good());
  std::vector<ReferencePoint> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    ReferencePoint p;
    s >> p.index;
    for (std::uint64_t b; s >> b;) p.bits.push_back(b);
    rows.push_back(p);
  }
  return rows;
}

double relative_error(double x, double ref) { return ref == 0.0 ? std::abs(x) : std::abs(x / ref - 1.0); }

// Composite Simpson's rule on [lo, hi] with n (even) panels.
template <class F>
double simpson(F f, double lo, double hi, int n) {
  const double h = (hi - lo) / n;
  double s = f(lo) + f(hi);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(lo + i * h);
  return s * h / 3.0;
}

double sample_correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k] / n, my += y[k] / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// fA, fB, fAB of f on the pick-freeze design: A the first d columns of a 2d-dimensional shifted Sobol'
// design, B the last d, each column mapped by to_x.
struct PickFreeze {
  std::vector<double> fA, fB;
  std::vector<std::vector<double>> fAB;
};

template <class F, class Map>
PickFreeze pick_freeze(F f, Map to_x, int d, std::size_t n, std::uint64_t seed) {
  const auto u = unit_design(Design::sobol, n, 2 * d, seed);
  PickFreeze out{std::vector<double>(n), std::vector<double>(n), std::vector<std::vector<double>>(d, std::vector<double>(n))};
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> a(d), b(d);
    for (int j = 0; j < d; ++j) a[j] = to_x(u[k][j]), b[j] = to_x(u[k][d + j]);
    out.fA[k] = f(a);
    out.fB[k] = f(b);
    for (int i = 0; i < d; ++i) {
      std::vector<double> ab = a;
      ab[i] = b[i];
      out.fAB[i][k] = f(ab);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("Unshifted Sobol' points equal SciPy's qmc.Sobol(scramble=False) bit for bit", "[uncertainty][sobol]") {
  const auto ref = scipy_sobol_reference();
  REQUIRE(ref.size() == 64 + 2 * 26 + 3);
  const int d = max_sobol_dimensions();
  REQUIRE(d >= 21);
  REQUIRE(static_cast<int>(ref[0].bits.size()) == d);  // the reference covers every built-in dimension
  // Every row, the high indices 2^k − 1, 2^k (k ≤ 31) included: all 32 direction numbers of every dimension.
  for (const auto& r : ref) {
    const auto x = sobol_point_bits(r.index, d);
    for (int j = 0; j < d; ++j) {
      INFO("point " << r.index << ", dimension " << j + 1);
      REQUIRE(x[j] == r.bits[j]);
    }
  }
  // The Gray-code iteration that unit_design uses, through index 2^16 (SciPy's point 0 is the origin too).
  const std::size_t n = (std::size_t{1} << 16) + 1;
  const auto pts = sobol_points_unshifted(n, d);
  int compared = 0;
  for (const auto& r : ref) {
    if (r.index >= n) continue;
    for (int j = 0; j < d; ++j) {
      INFO("point " << r.index << ", dimension " << j + 1);
      REQUIRE(pts[r.index][j] == static_cast<double>(r.bits[j]) * 0x1.0p-32);
    }
    ++compared;
  }
  CHECK(compared == 64 + 2 * 11);
  CHECK_THROWS_AS(sobol_points_unshifted(4, d + 1), std::invalid_argument);
}

TEST_CASE("A digitally shifted Sobol' design keeps its net stratification", "[uncertainty][sobol]") {
  const int d = max_sobol_dimensions();
  const int m = 10;
  const std::size_t n = std::size_t{1} << m;
  for (const std::uint64_t seed : {1u, 2u, 12345u}) {
    const auto x = unit_design(Design::sobol, n, d, seed);
    // A digital shift: x_i = (sobol_i XOR s) + 1/2 cell with one s per dimension, s ≠ 0 (point 0 is not the origin).
    for (int j = 0; j < d; ++j) {
      const auto shift = static_cast<std::uint32_t>(x[0][j] * 0x1.0p32);
      CHECK(shift != 0u);
      for (std::size_t i = 0; i < n; i += 37) {
        const auto xi = static_cast<std::uint32_t>(x[i][j] * 0x1.0p32);
        REQUIRE((xi ^ shift) == sobol_point_bits(i, d)[j]);
        REQUIRE(x[i][j] == (xi + 0.5) * 0x1.0p-32);
      }
    }
    for (int j = 0; j < d; ++j) {
      // One point in every [k/n, (k+1)/n): the 1-D projections are (0,m,1)-nets.
      std::vector<int> count(n, 0);
      for (const auto& p : x) {
        REQUIRE(p[j] > 0.0);
        REQUIRE(p[j] < 1.0);
        ++count[static_cast<std::size_t>(p[j] * n)];
      }
      INFO("seed " << seed << ", dimension " << j + 1);
      CHECK(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
    }
    // Dimensions 1 and 2 form a (0,2)-sequence (Sobol' 1967): one point in every elementary interval
    // [a/2^q, (a+1)/2^q) × [b/2^(m−q), (b+1)/2^(m−q)) of area 1/n.
    for (int q = 0; q <= m; ++q) {
      std::set<std::pair<std::size_t, std::size_t>> boxes;
      for (const auto& p : x)
        boxes.insert({static_cast<std::size_t>(std::ldexp(p[0], q)), static_cast<std::size_t>(std::ldexp(p[1], m - q))});
      CHECK(boxes.size() == n);
    }
  }
  CHECK(unit_design(Design::sobol, 256, 8, 7) == unit_design(Design::sobol, 256, 8, 7));
  CHECK(unit_design(Design::sobol, 256, 8, 7) != unit_design(Design::sobol, 256, 8, 8));
}

TEST_CASE("Shifted Sobol' integrates a smooth function faster than Monte Carlo's 1/sqrt(n)", "[uncertainty][sobol]") {
  // f = Π_j (1 + (x_j − 1/2)) over [0,1]^5: integral 1, variance (13/12)^5 − 1.
  const int d = 5;
  auto rms_error = [&](std::size_t n) {
    double ss = 0.0;
    const int n_seeds = 8;
    for (int s = 0; s < n_seeds; ++s) {
      double sum = 0.0;
      for (const auto& p : unit_design(Design::sobol, n, d, 100 + s)) {
        double f = 1.0;
        for (double xj : p) f *= 1.0 + (xj - 0.5);
        sum += f;
      }
      ss += std::pow(sum / n - 1.0, 2);
    }
    return std::sqrt(ss / n_seeds);
  };
  const double sigma = std::sqrt(std::pow(13.0 / 12.0, d) - 1.0);
  const std::size_t n_small = 1 << 8, n_large = 1 << 14;
  const double e_small = rms_error(n_small), e_large = rms_error(n_large);
  INFO("rms error " << e_small << " at 2^8, " << e_large << " at 2^14; Monte Carlo " << sigma / std::sqrt(n_large));
  CHECK(e_large < 0.1 * sigma / std::sqrt(static_cast<double>(n_large)));
  CHECK(e_small / e_large > 3.0 * std::sqrt(static_cast<double>(n_large / n_small)));  // MC: ratio 8 = sqrt(64)
}

TEST_CASE("A Latin hypercube has one point in every stratum of every dimension", "[uncertainty][lhs]") {
  const std::size_t n = 1000;
  const int d = 7;
  const auto x = unit_design(Design::lhs, n, d, 42);
  REQUIRE(x.size() == n);
  for (int j = 0; j < d; ++j) {
    std::vector<int> count(n, 0);
    for (const auto& p : x) {
      REQUIRE(p.size() == static_cast<std::size_t>(d));
      REQUIRE(p[j] > 0.0);
      REQUIRE(p[j] < 1.0);
      ++count[static_cast<std::size_t>(p[j] * n)];
    }
    INFO("dimension " << j);
    CHECK(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; }));
  }
  CHECK(unit_design(Design::lhs, n, d, 42) == x);
  const auto y = unit_design(Design::lhs, n, d, 43);
  CHECK(y != x);
  // Another seed permutes the strata differently in every dimension (chance of a repeat: d/n!).
  for (int j = 0; j < d; ++j) {
    int same_stratum = 0;
    for (std::size_t i = 0; i < n; ++i) same_stratum += static_cast<int>(x[i][j] * n) == static_cast<int>(y[i][j] * n);
    CHECK(same_stratum < 20);  // a random permutation fixes 1 point on average (Poisson(1): P(≥ 20) < 1e-18)
  }
  // The columns are independent permutations: the sample correlation is of order 1/sqrt(n).
  std::vector<double> c0(n), c1(n);
  for (std::size_t i = 0; i < n; ++i) c0[i] = x[i][0], c1[i] = x[i][1];
  CHECK(std::abs(sample_correlation(c0, c1)) < 4.0 / std::sqrt(static_cast<double>(n)));
  CHECK(unit_design(Design::lhs, 1, 3, 0).size() == 1);
}

TEST_CASE("normal_quantile matches SciPy's ndtri to 1e-13 and inverts normal_cdf", "[uncertainty][distributions]") {
  // {p, scipy.special.ndtri(p)}, SciPy 1.10.1 (Cephes ndtri), printed with %.17g.
  const std::vector<std::pair<double, double>> ref = {
      {1e-300, -37.047096299361201},
      {1e-100, -21.273453560965322},
      {9.9999999999999995e-21, -9.2623400897984087},
      {1e-10, -6.3613409024040557},
      {1.0000000000000001e-05, -4.2648907939228247},
      {0.001, -3.0902323061678132},
      {0.024250000000000001, -1.9729610513118849},
      {0.025000000000000001, -1.9599639845400545},
      {0.10000000000000001, -1.2815515655446004},
      {0.25, -0.67448975019608171},
      {0.29999999999999999, -0.52440051270804089},
      {0.4999999, -2.5066282747031068e-07},
      {0.49999999999900002, -2.5065728237018607e-12},
      {0.5, 0},
      {0.50000000099999997, 2.5066282037387115e-09},
      {0.59999999999999998, 0.25334710313579972},
      {0.90000000000000002, 1.2815515655446004},
      {0.97499999999999998, 1.959963984540054},
      {0.999, 3.0902323061678132},
      {0.99999999989999999, 6.3613408896974217},
      {0.99999999999999989, 8.2095361516013874},
  };
  double worst = 0.0;
  for (const auto& [p, x] : ref) {
    INFO("p = " << p);
    const double e = relative_error(normal_quantile(p), x);
    CHECK(e < 1e-13);
    worst = std::max(worst, e);
  }
  INFO("worst relative error " << worst);
  CHECK(normal_quantile(0.975) == Approx(1.959963984540054).epsilon(1e-15));  // tabulated
  CHECK(normal_quantile(1e-10) == Approx(-6.361340902404056).epsilon(1e-15));
  // Round trip through std::erfc down the lower tail and by symmetry in the upper one. Φ's condition number
  // is d ln Φ / d ln|x| ≈ 1 + x² in the tail (Mills ratio), so a last-bit error in x shows as eps (1 + x²) in
  // Φ (measured: at most 1.03 eps (1 + x²)); in the upper tail 1 − p itself rounds by up to eps/2.
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (double p = 0.5; p > 1e-300; p *= 0.37) {
    const double x = normal_quantile(p);
    INFO("p = " << p << ", x = " << x);
    CHECK(relative_error(normal_cdf(x), p) < 4 * eps * (1 + x * x));
    CHECK(relative_error(normal_cdf(-normal_quantile(1.0 - p)), p) < 4 * eps * (1 + x * x) + eps / p);
  }
  CHECK(normal_quantile(0.0) == -inf);
  CHECK(normal_quantile(1.0) == inf);
  CHECK(std::isnan(normal_quantile(-0.1)));
  CHECK(std::isnan(normal_quantile(1.1)));
}

TEST_CASE("Distribution quantiles invert their cdfs and match SciPy, truncated or not", "[uncertainty][distributions]") {
  using K = Distribution::Kind;
  const std::vector<Distribution> laws = {
      {K::normal, 3.0, 2.0},
      {K::lognormal, 0.1, 0.3},
      {K::uniform, -1.0, 4.0},
      {K::normal, 2.0, 3.0, 0.0, 5.0},
      {K::normal, 0.0, 1.0, 8.0, inf},  // the far upper tail (Φ(8) = 1 − 6e-16)
      {K::normal, 0.0, 1.0, -inf, -9.0},
      {K::lognormal, 0.1, 0.3, 1.0, 2.0},
      {K::lognormal, 0.1, 0.3, -5.0, 0.9},  // a lower bound ≤ 0 is no truncation
      {K::uniform, -1.0, 4.0, 0.0, 2.0},
  };
  for (std::size_t l = 0; l < laws.size(); ++l) {
    const Distribution& D = laws[l];
    for (double u = 0.001; u < 1.0; u += 0.0173) {
      INFO("law " << l << ", u = " << u);
      const double x = D.quantile(u);
      REQUIRE(std::isfinite(x));
      CHECK(x >= D.lower);
      CHECK(x <= D.upper);
      CHECK(D.cdf(x) == Approx(u).margin(1e-12));
    }
    CHECK(std::isfinite(D.quantile(0.0)));
    CHECK(std::isfinite(D.quantile(1.0)));
    CHECK(D.quantile(0.2) < D.quantile(0.8));
  }
  // scipy.stats.truncnorm((0-2)/3, (5-2)/3, loc=2, scale=3).ppf(u), truncnorm(8, inf).ppf(u),
  // lognorm(s=0.3, scale=exp(0.1)).ppf(u), SciPy 1.10.1.
  CHECK(laws[3].quantile(0.01) == Approx(0.05496631950772901).epsilon(1e-11));
  CHECK(laws[3].quantile(0.3) == Approx(1.4643704103942878).epsilon(1e-12));
  CHECK(laws[3].quantile(0.9) == Approx(4.3415799387427505).epsilon(1e-12));
  CHECK(laws[4].quantile(0.01) == Approx(8.00123742466429).epsilon(1e-12));
  CHECK(laws[4].quantile(0.5) == Approx(8.084911007391545).epsilon(1e-12));
  CHECK(laws[4].quantile(0.99) == Approx(8.5487588055355).epsilon(1e-12));
  CHECK(laws[1].quantile(0.01) == Approx(0.5499629524466553).epsilon(1e-12));
  CHECK(laws[1].quantile(0.5) == Approx(1.1051709180756477).epsilon(1e-14));
  CHECK(laws[1].quantile(0.9) == Approx(1.6233070700205041).epsilon(1e-12));
  CHECK(laws[8].quantile(0.25) == Approx(0.5).epsilon(1e-14));
  CHECK(laws[0].cdf(3.0) == Approx(0.5).epsilon(1e-15));
  CHECK(laws[6].cdf(0.5) == 0.0);
  CHECK(laws[6].cdf(2.5) == 1.0);
  CHECK_THROWS_AS((Distribution{K::normal, 0.0, 0.0}.quantile(0.5)), std::invalid_argument);
  CHECK_THROWS_AS((Distribution{K::uniform, 1.0, 1.0}.mean()), std::invalid_argument);
  CHECK_THROWS_AS((Distribution{K::normal, 0.0, 1.0, 1.0, 1.0}.cdf(0.0)), std::invalid_argument);
  CHECK_THROWS_AS((Distribution{K::normal, 0.0, 1.0, 40.0, inf}.mean()), std::invalid_argument);  // zero probability
}

TEST_CASE("Truncated means equal the numerically integrated density's", "[uncertainty][distributions]") {
  using K = Distribution::Kind;
  const int panels = 20000;
  auto normal_density = [](double mu, double sd) {
    return [=](double x) { return std::exp(-0.5 * std::pow((x - mu) / sd, 2)); };  // unnormalised
  };
  struct Case {
    Distribution law;
    double lo, hi;  // the integration range: the truncation, infinite bounds at 14 sd (e^-98 beyond)
  };
  const std::vector<Case> normal_cases = {
      {{K::normal, 2.0, 3.0, 0.0, 5.0}, 0.0, 5.0},
      {{K::normal, 2.0, 3.0, -inf, 1.0}, 2.0 - 14 * 3.0, 1.0},
      {{K::normal, 0.0, 1.0, 8.0, inf}, 8.0, 8.0 + 14.0},
      {{K::normal, -1.0, 0.5}, -1.0 - 7.0, -1.0 + 7.0},
  };
  for (const auto& c : normal_cases) {
    const auto f = normal_density(c.law.a, c.law.b);
    const double m = simpson([&](double x) { return x * f(x); }, c.lo, c.hi, panels) / simpson(f, c.lo, c.hi, panels);
    INFO("normal truncated to [" << c.law.lower << ", " << c.law.upper << "]");
    CHECK(c.law.mean() == Approx(m).epsilon(1e-10));
  }
  // Lognormal: integrate over y = ln x, E[X] = ∫ e^y φ((y − μ)/σ) dy / ∫ φ((y − μ)/σ) dy.
  const std::vector<Case> lognormal_cases = {
      {{K::lognormal, 0.1, 0.3, 1.0, 2.0}, 0.0, std::log(2.0)},
      {{K::lognormal, 0.1, 0.3, 1.5, inf}, std::log(1.5), 0.1 + 0.09 + 14 * 0.3},
      {{K::lognormal, 0.1, 0.3}, 0.1 - 14 * 0.3, 0.1 + 0.09 + 14 * 0.3},
  };
  for (const auto& c : lognormal_cases) {
    const auto f = normal_density(c.law.a, c.law.b);
    const double m = simpson([&](double y) { return std::exp(y) * f(y); }, c.lo, c.hi, panels) / simpson(f, c.lo, c.hi, panels);
    INFO("lognormal truncated to [" << c.law.lower << ", " << c.law.upper << "]");
    CHECK(c.law.mean() == Approx(m).epsilon(1e-10));
  }
  // scipy.stats truncnorm((0-2)/3, 1, loc=2, scale=3).mean(), truncnorm(8, inf).mean(), lognorm(s=0.3, scale=e^0.1).mean().
  CHECK(normal_cases[0].law.mean() == Approx(2.3947201685685666).epsilon(1e-12));
  CHECK(normal_cases[2].law.mean() == Approx(8.12136811223618).epsilon(1e-12));
  CHECK(lognormal_cases[2].law.mean() == Approx(1.1560395702680217).epsilon(1e-14));
  CHECK((Distribution{K::uniform, -1.0, 4.0, 0.0, inf}.mean()) == 2.0);
}

TEST_CASE("correlate_uniforms gives normal scores of correlation R and refuses a bad R", "[uncertainty][copula]") {
  const std::vector<std::vector<double>> R = {{1.0, 0.6, -0.3}, {0.6, 1.0, 0.2}, {-0.3, 0.2, 1.0}};
  const std::size_t n = 4096;
  const auto u = unit_design(Design::sobol, n, 3, 11);
  const auto v = correlate_uniforms(u, R);
  REQUIRE(v.size() == n);
  std::vector<std::vector<double>> z(3, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < 3; ++j) {
      REQUIRE(v[k][j] > 0.0);
      REQUIRE(v[k][j] < 1.0);
      z[j][k] = normal_quantile(v[k][j]);
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < i; ++j) {
      INFO("R[" << i << "][" << j << "]");
      // 3e-4 measured; an iid sample would scatter by (1 − ρ²)/√n ≈ 0.01.
      CHECK(sample_correlation(z[i], z[j]) == Approx(R[i][j]).margin(0.005));
    }
  // Marginals stay uniform: 256 points expected in each 1/16 slab, ±52 is 3.4 binomial standard deviations.
  for (int j = 0; j < 3; ++j) {
    std::vector<int> count(16, 0);
    for (const auto& p : v) ++count[static_cast<std::size_t>(p[j] * 16)];
    for (int c : count) CHECK(std::abs(c - 256) < 52);
  }
  for (std::size_t k = 0; k < n; ++k) CHECK(v[k][0] == Approx(u[k][0]).margin(1e-15));  // L's first row is e_1
  const std::vector<std::vector<double>> indefinite = {{1.0, 0.9, 0.9}, {0.9, 1.0, -0.9}, {0.9, -0.9, 1.0}};
  CHECK_THROWS_WITH(correlate_uniforms(u, indefinite), Catch::Contains("R[2][2]") && Catch::Contains("not positive definite"));
  const std::vector<std::vector<double>> asymmetric = {{1.0, 0.5, 0.0}, {0.4, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  CHECK_THROWS_WITH(correlate_uniforms(u, asymmetric), Catch::Contains("R[1][0]") && Catch::Contains("not symmetric"));
  const std::vector<std::vector<double>> diagonal = {{1.0, 0.0, 0.0}, {0.0, 0.9, 0.0}, {0.0, 0.0, 1.0}};
  CHECK_THROWS_WITH(correlate_uniforms(u, diagonal), Catch::Contains("R[1][1]"));
  CHECK_THROWS_AS(correlate_uniforms(u, {{1.0, 0.0}, {0.0, 1.0}}), std::invalid_argument);  // rows of 3
}

TEST_CASE("Wilson and Clopper-Pearson intervals match SciPy's binomtest", "[uncertainty][estimators]") {
  struct Ref {
    std::size_t k, n;
    double c, exact_lo, exact_hi, wilson_lo, wilson_hi;
  };
  // Clopper-Pearson: scipy.stats.beta.ppf((1-c)/2, k, n-k+1) and beta.ppf((1+c)/2, k+1, n-k) (the exact
  // interval's beta form; binomtest's method='exact' root-finds with brentq to an absolute 2e-12 only), which
  // agree with a 50-digit mpmath bisection on the binomial sums to 1.3e-15. Wilson:
  // scipy.stats.binomtest(k, n).proportion_ci(confidence_level=c, method='wilson'). SciPy 1.10.1.
  const std::vector<Ref> ref = {
      {0, 10, 0.95, 0, 0.30849710781876077, 0, 0.27753279986288926},
      {10, 10, 0.95, 0.69150289218123917, 1, 0.72246720013711085, 1},
      {3, 10, 0.95, 0.066739511177734495, 0.65245285005999731, 0.10779126740630102, 0.60322185253885463},
      {1, 100, 0.95, 0.00025314603297742086, 0.054459385392080645, 0.001767432064140647, 0.054486196178705315},
      {50, 100, 0.95, 0.39832112950330106, 0.60167887049669888, 0.40383153036599562, 0.59616846963400438},
      {7, 1000, 0.95, 0.0028188587596205254, 0.014369194978918632, 0.0033948684009907646, 0.014378315465766588},
      {0, 1000, 0.95, 0, 0.0036820838968656712, 0, 0.0038267584855551234},
      {999, 1000, 0.95, 0.99444107572017337, 0.99997468251250876, 0.99435744140204207, 0.99982345362937386},
      {123, 100000, 0.95, 0.0010223513683246855, 0.0014673898394555118, 0.0010310834214437672, 0.0014672351948823183},
      {0, 10, 0.99, 0, 0.41129598134752532, 0, 0.39885409330490806},
      {10, 10, 0.99, 0.58870401865247468, 1, 0.60114590669509194, 1},
      {3, 10, 0.99, 0.037007221096232092, 0.73511398528713068, 0.079566316523065783, 0.67997532079889744},
      {1, 100, 0.99, 5.0124161977656463e-05, 0.071957682401636303, 0.0011751454265122932, 0.079801128534994242},
      {50, 100, 0.99, 0.36886143735892407, 0.63113856264107593, 0.37527962504483986, 0.6247203749551602},
      {7, 1000, 0.99, 0.0020413865714447601, 0.017046931835088576, 0.0027411771547325072, 0.017757711440026629},
      {0, 1000, 0.99, 0, 0.0052843060394974425, 0, 0.0065911649034068286},
      {999, 1000, 0.99, 0.99259371306164701, 0.99999498747073923, 0.9915394337800183, 0.99988258364638161},
      {123, 100000, 0.99, 0.00096323985037779093, 0.0015453324004865083, 0.0009756912451214469, 0.0015504901113678076},
  };
  for (const auto& r : ref) {
    INFO("k = " << r.k << ", n = " << r.n << ", confidence " << r.c);
    const Interval e = clopper_pearson_interval(r.k, r.n, r.c);
    const Interval w = wilson_interval(r.k, r.n, r.c);
    // ln C(n, i) from lgamma(n + 1) ≈ n ln n carries about eps·n ln n of rounding (1e-10 at n = 1e5) into
    // the tails: 5e-12 in p at n = 1e5, below 2e-13 up to n = 1000 (measured).
    CHECK(relative_error(e.lower, r.exact_lo) < 1e-11);
    CHECK(relative_error(e.upper, r.exact_hi) < 1e-11);
    CHECK(relative_error(w.lower, r.wilson_lo) < 1e-13);  // 2e-15 measured
    CHECK(relative_error(w.upper, r.wilson_hi) < 1e-13);
  }
  CHECK(clopper_pearson_interval(0, 5).lower == 0.0);
  CHECK(clopper_pearson_interval(5, 5).upper == 1.0);
  CHECK_THROWS_AS(wilson_interval(3, 2), std::invalid_argument);
  CHECK_THROWS_AS(clopper_pearson_interval(0, 0), std::invalid_argument);
  CHECK_THROWS_AS(wilson_interval(1, 2, 1.0), std::invalid_argument);
}

TEST_CASE("percentile_type7 matches NumPy's default percentile", "[uncertainty][estimators]") {
  // numpy.percentile([3, 1, 4, 1, 5, 9, 2, 6], p) (method 'linear', Hyndman & Fan type 7), NumPy 1.24.2.
  const std::vector<double> v = {3, 1, 4, 1, 5, 9, 2, 6};
  const std::vector<std::pair<double, double>> ref = {
      {0, 1}, {10, 1}, {25, 1.75}, {50, 3.5}, {62.5, 4.375}, {90, 6.8999999999999995}, {100, 9}};
  for (const auto& [p, x] : ref) CHECK(percentile_type7(v, p) == Approx(x).epsilon(1e-15));
  CHECK(percentile_type7({7.0}, 30.0) == 7.0);
  CHECK_THROWS_AS(percentile_type7({}, 50.0), std::invalid_argument);
  CHECK_THROWS_AS(percentile_type7(v, 101.0), std::invalid_argument);
}

TEST_CASE("The bootstrap interval of a normal sample's mean has the textbook width", "[uncertainty][estimators]") {
  const double mu = 10.0, sigma = 2.0;
  const std::size_t n = 400;
  std::mt19937_64 gen(20240601);  // the standard's generator, independent of the code under test
  std::vector<double> y(n);
  for (auto& v : y) v = mu + sigma * normal_quantile((static_cast<double>(gen() >> 11) + 0.5) * 0x1.0p-53);
  auto mean = [](const std::vector<double>& s) {
    double t = 0.0;
    for (double v : s) t += v;
    return t / s.size();
  };
  const Interval ci = bootstrap_interval(y, mean, 2000, 5);
  const double width = 2.0 * 1.959963984540054 * sigma / std::sqrt(static_cast<double>(n));  // 2 z σ/√n
  INFO("[" << ci.lower << ", " << ci.upper << "], width " << ci.upper - ci.lower << " against " << width);
  CHECK(ci.lower < mu);
  CHECK(ci.upper > mu);
  CHECK(ci.upper - ci.lower == Approx(width).epsilon(0.15));
  const Interval again = bootstrap_interval(y, mean, 2000, 5);
  CHECK((again.lower == ci.lower && again.upper == ci.upper));
  const Interval other = bootstrap_interval(y, mean, 2000, 6);
  CHECK(other.lower != ci.lower);
}

TEST_CASE("Sobol' indices of the Ishigami function agree with the closed forms", "[uncertainty][sensitivity]") {
  // Ishigami & Homma (1990): f = sin x1 + a sin² x2 + b x3⁴ sin x1, X_i ~ U(−π, π). Its partial variances
  // integrate in closed form: V1 from sin x1 (1 + b x3⁴), V2 from a sin² x2, V13 from b x3⁴ sin x1 less its mean in x3.
  const double a = 7.0, b = 0.1;
  const double V = a * a / 8 + b * std::pow(pi, 4) / 5 + b * b * std::pow(pi, 8) / 18 + 0.5;
  const double V1 = 0.5 * std::pow(1 + b * std::pow(pi, 4) / 5, 2), V2 = a * a / 8;
  const double V13 = b * b * std::pow(pi, 8) * (1.0 / 18 - 1.0 / 50);
  const std::vector<double> S = {V1 / V, V2 / V, 0.0}, ST = {(V1 + V13) / V, V2 / V, V13 / V};
  CHECK(S[0] == Approx(0.3139).margin(5e-5));  // the brief's quoted values, as a check on the formulas
  CHECK(ST[2] == Approx(0.2437).margin(5e-5));
  auto f = [&](const std::vector<double>& x) {
    return std::sin(x[0]) + a * std::pow(std::sin(x[1]), 2) + b * std::pow(x[2], 4) * std::sin(x[0]);
  };
  const auto pf = pick_freeze(
      f, [](double u) { return -pi + 2 * pi * u; }, 3, std::size_t{1} << 14, 2024);
  const SobolIndices s = sobol_indices(pf.fA, pf.fB, pf.fAB, 200, 99);
  CHECK(s.variance == Approx(V).epsilon(0.02));
  REQUIRE(s.first_ci.size() == 3);
  for (int i = 0; i < 3; ++i) {
    INFO("X" << i + 1 << ": S = " << s.first[i] << " (exact " << S[i] << ") in [" << s.first_ci[i].lower << ", "
             << s.first_ci[i].upper << "], ST = " << s.total[i] << " (exact " << ST[i] << ") in [" << s.total_ci[i].lower << ", "
             << s.total_ci[i].upper << "]");
    CHECK(std::abs(s.first[i] - S[i]) < 0.02);
    CHECK(std::abs(s.total[i] - ST[i]) < 0.02);
    CHECK(s.first_ci[i].lower < S[i]);
    CHECK(s.first_ci[i].upper > S[i]);
    CHECK(s.total_ci[i].lower < ST[i]);
    CHECK(s.total_ci[i].upper > ST[i]);
  }
  const SobolIndices again = sobol_indices(pf.fA, pf.fB, pf.fAB, 200, 99);
  CHECK((again.first_ci[0].lower == s.first_ci[0].lower && again.total_ci[2].upper == s.total_ci[2].upper));
}

TEST_CASE("Sobol' indices of an additive linear function are c_i^2 / sum c_j^2", "[uncertainty][sensitivity]") {
  const std::vector<double> c = {1.0, 2.0, 3.0, 0.5};
  double sum_c2 = 0.0;
  for (double ci : c) sum_c2 += ci * ci;
  auto f = [&](const std::vector<double>& x) {
    double y = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) y += c[i] * x[i];
    return y;
  };
  const auto pf = pick_freeze(
      f, [](double u) { return u; }, 4, std::size_t{1} << 12, 77);
  const SobolIndices s = sobol_indices(pf.fA, pf.fB, pf.fAB, 0, 1);
  CHECK(s.first_ci.empty());
  CHECK(s.variance == Approx(sum_c2 / 12.0).epsilon(0.01));  // Var U(0,1) = 1/12
  for (std::size_t i = 0; i < c.size(); ++i) {
    INFO("X" << i + 1 << ": S = " << s.first[i] << ", ST = " << s.total[i] << ", exact " << c[i] * c[i] / sum_c2);
    CHECK(std::abs(s.first[i] - c[i] * c[i] / sum_c2) < 0.01);
    CHECK(std::abs(s.total[i] - c[i] * c[i] / sum_c2) < 0.01);
  }
  CHECK_THROWS_AS(sobol_indices({1.0, 1.0}, {1.0, 1.0}, {{1.0, 1.0}}, 0, 1), std::invalid_argument);  // zero variance
  CHECK_THROWS_AS(sobol_indices({1.0, 2.0}, {1.0}, {}, 0, 1), std::invalid_argument);
}
