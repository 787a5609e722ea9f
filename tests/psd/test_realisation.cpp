// Random-phase realisations: statistics, scaling, nesting, reproducibility, derivatives (issue 4).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <thread>

#include "psd/bands.hpp"
#include "psd/errors.hpp"
#include "psd/realisation.hpp"
#include "psd/spectral.hpp"
#include "psd/variance.hpp"

using namespace viaduct::psd;

namespace {
constexpr double pi = std::numbers::pi;

double simpson(const std::function<double(double)>& f, double a, double b, int m) {
  const double h = (b - a) / m;
  double s = f(a) + f(b);
  for (int i = 1; i < m; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}
// German low, one-sided in rad/m (fact sheet §5.1), integrated over a wavelength band.
double german_low_band_variance(double lmin, double lmax) {
  const auto S = [](double W) {
    const double Wc = 0.8246, Wr = 0.0206, A = 4.032e-7;
    return A * Wc * Wc / ((W * W + Wr * Wr) * (W * W + Wc * Wc));
  };
  return simpson(S, 2 * pi / lmax, 2 * pi / lmin, 200000);
}

double mean_square(const std::vector<double>& z) {
  double s = 0.0;
  for (double v : z) s += v * v;
  return s / static_cast<double>(z.size());
}
double stddev(const std::vector<double>& z) {
  double m = 0.0;
  for (double v : z) m += v;
  m /= static_cast<double>(z.size());
  double s = 0.0;
  for (double v : z) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(z.size()));
}
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return ab / std::sqrt(aa * bb);
}

ProfileOptions german_options(std::vector<Band> bands, double L, double dx) {
  ProfileOptions o;
  o.spectrum = make_preset("german_low");
  o.bands = std::move(bands);
  o.length_m = L;
  o.dx_m = dx;
  return o;
}
}  // namespace

TEST_CASE("Band variance over many realisations matches the band integral of the PSD", "[psd][realisation]") {
  // Statistic: for realisation r, s_r² = (1/n) Σ_j z_r(x_j)² over a 100 m window of a 1000 m
  // period. With independent uniform phases E[z(x)²] = Σ p_k = ∫_band S dn for every x, so
  // E[s_r²] = ∫_band S dn; the s_r² are i.i.d. over r, so by the CLT their mean lies within
  // 4·ŝ/√R of the expectation with probability ≈ 1 − 6e-5 (ŝ = sample SD of s_r², R realisations).
  const int R = 400;
  for (const auto& band : {band_D1(), band_D2()}) {
    INFO("band " << band.name);
    ProfileOptions o = german_options({band}, 100.0, 0.1);
    o.period_m = 1000.0;
    const SynthesisPlan plan = make_plan(o);
    std::vector<double> s2(R);
    for (int r = 0; r < R; ++r) s2[r] = mean_square(realise(plan, 12345, r).z_m);
    double m = 0.0;
    for (double v : s2) m += v;
    m /= R;
    double var = 0.0;
    for (double v : s2) var += (v - m) * (v - m);
    const double sd = std::sqrt(var / (R - 1));
    const double reference = german_low_band_variance(band.lambda_min_m, band.lambda_max_m);
    REQUIRE(sd > 0.01 * reference);  // the window is not a whole period: s_r² really varies
    CHECK(std::abs(m - reference) <= 4.0 * sd / std::sqrt(R));
    // The plan's discrete variance equals the integral (cells tile the band exactly).
    CHECK(plan.expected_variance_m2 == Approx(reference).epsilon(1e-8));
  }
}

TEST_CASE("scale_psd holds sigma in D1 on average, scale_exact holds it in every realisation", "[psd][realisation][scaling]") {
  const double target = 0.4e-3;  // seed §4.2: EN 13848-6 class A, 230–300 km/h
  ProfileOptions o = german_options({band_D1()}, 100.0, 0.05);
  o.spectrum = make_preset("german_high");
  o.period_m = 1000.0;
  o.target_sigma_m = target;

  SECTION("scale_exact: sample sigma of the D1 profile equals the target to rounding") {
    o.scaling = Scaling::scale_exact;
    const SynthesisPlan plan = make_plan(o);
    for (int r = 0; r < 10; ++r) {
      const Profile p = realise(plan, 7, r);
      CHECK(stddev(p.z_m) == Approx(target).epsilon(1e-12));
      CHECK(p.scale_factor != 1.0);
    }
  }
  SECTION("scale_psd: mean square over realisations equals target² (same CLT bound as above)") {
    o.scaling = Scaling::scale_psd;
    const SynthesisPlan plan = make_plan(o);
    const int R = 300;
    std::vector<double> s2(R);
    double m = 0.0;
    for (int r = 0; r < R; ++r) m += (s2[r] = mean_square(realise(plan, 99, r).z_m));
    m /= R;
    double var = 0.0;
    for (double v : s2) var += (v - m) * (v - m);
    const double sd = std::sqrt(var / (R - 1));
    CHECK(std::abs(m - target * target) <= 4.0 * sd / std::sqrt(R));
    // Individual realisations are NOT exact under scale_psd.
    CHECK(std::abs(std::sqrt(s2[0]) / target - 1.0) > 1e-6);
  }
}

TEST_CASE("Nested bands share phases: the D1 part of a D1+D2 profile is the D1 profile", "[psd][realisation][bands]") {
  for (Scaling sc : {Scaling::none, Scaling::scale_exact}) {
    ProfileOptions o = german_options({band_D1()}, 350.0, 0.05);
    o.period_m = 400.0;  // same grid for all three sets
    o.scaling = sc;
    o.target_sigma_m = 0.4e-3;
    const Profile d1 = generate_profile(o, 2016, 3);
    o.bands = {band_D2()};
    const Profile d2 = generate_profile(o, 2016, 3);
    o.bands = {band_D3()};
    const Profile d3 = generate_profile(o, 2016, 3);
    o.bands = nested_bands(2);
    const Profile d12 = generate_profile(o, 2016, 3);
    o.bands = nested_bands(3);
    const Profile d123 = generate_profile(o, 2016, 3);
    REQUIRE(d1.z_m.size() == d12.z_m.size());
    const double scale = stddev(d12.z_m);
    double e12 = 0.0, e123 = 0.0;
    for (std::size_t j = 0; j < d1.z_m.size(); ++j) {
      e12 = std::max(e12, std::abs(d12.z_m[j] - d2.z_m[j] - d1.z_m[j]));
      e123 = std::max(e123, std::abs(d123.z_m[j] - d3.z_m[j] - d2.z_m[j] - d1.z_m[j]));
    }
    CHECK(e12 <= 1e-12 * scale);
    CHECK(e123 <= 1e-12 * scale);
    // The D1 part is a genuine part: D2 adds a non-negligible signal.
    CHECK(stddev(d2.z_m) > 0.5 * stddev(d1.z_m));
    // The measured D1 content of the D1+D2 profile (DFT band filter) is close to the D1 profile:
    // not exact, since the 350 m window is not a whole period of the 400 m synthesis (leakage).
    const std::vector<double> f = band_filter(d12.z_m, o.dx_m, {band_D1()});
    CHECK(stddev(f) == Approx(stddev(d1.z_m)).epsilon(0.1));
    CHECK(d1.scale_factor == d12.scale_factor);
  }
}

TEST_CASE("Same (seed, k) is bit-identical on any thread, different k or seed are uncorrelated",
          "[psd][realisation][reproducibility]") {
  const ProfileOptions o = german_options({band_D1()}, 600.0, 0.05);
  const SynthesisPlan plan = make_plan(o);
  const Profile ref = realise(plan, 42, 17);
  Profile t1, t2, t3;
  std::thread a([&] { t1 = realise(plan, 42, 17); });
  std::thread b([&] { t2 = realise(make_plan(o), 42, 17); });  // an independently built plan
  std::thread c([&] { t3 = realise(plan, 42, 18); });
  a.join();
  b.join();
  c.join();
  const std::size_t bytes = ref.z_m.size() * sizeof(double);
  CHECK(std::memcmp(ref.z_m.data(), t1.z_m.data(), bytes) == 0);
  CHECK(std::memcmp(ref.z_m.data(), t2.z_m.data(), bytes) == 0);
  CHECK(std::memcmp(ref.z_m.data(), t3.z_m.data(), bytes) != 0);

  // Uncorrelated: over (nearly) a whole period, ρ = Σ p_k cos(φ_k − ψ_k)/Σ p_k for independent
  // uniform phases has mean 0 and variance v = Σ p_k² / (2 (Σ p_k)²). Over 60 pairs: each |ρ| < 5√v,
  // and mean ρ²/v ~ χ²₆₀/60 (SD 0.18) lies within [0.4, 1.6] (±3.3 SD).
  double P = 0.0, P2 = 0.0;
  for (double a_k : plan.amplitude_m) {
    P += 0.5 * a_k * a_k;
    P2 += 0.25 * a_k * a_k * a_k * a_k;
  }
  const double v = P2 / (2.0 * P * P);
  double sum_r2 = 0.0;
  const int pairs = 60;
  for (int k = 0; k < pairs; ++k) {
    const auto seed = static_cast<std::uint64_t>(k < 30 ? 42 : 1000 + k);  // half: other seeds
    const double rho = correlation(realise(plan, 42, k).z_m, realise(plan, seed, k < 30 ? k + 1 : k).z_m);
    CHECK(std::abs(rho) < 5.0 * std::sqrt(v));
    sum_r2 += rho * rho;
  }
  const double ratio = sum_r2 / pairs / v;
  CHECK(ratio > 0.4);
  CHECK(ratio < 1.6);
}

TEST_CASE("Phases are a pure function of (seed, realisation, bin) and uniform on 0 to 2pi",
          "[psd][realisation][reproducibility]") {
  CHECK(phase(1, 2, 3) == phase(1, 2, 3));
  CHECK(phase(1, 2, 3) != phase(1, 3, 3));
  CHECK(phase(1, 2, 3) != phase(2, 2, 3));
  // Uniformity: 10 equal bins over 20000 phases; chi-square with 9 dof < 27.9 (p = 0.001).
  int count[10] = {};
  for (std::uint64_t b = 0; b < 20000; ++b) {
    const double p = phase(5, 0, b);
    REQUIRE(p >= 0.0);
    REQUIRE(p < 2 * pi);
    ++count[static_cast<int>(p / (2 * pi) * 10)];
  }
  double chi2 = 0.0;
  for (int c : count) chi2 += (c - 2000.0) * (c - 2000.0) / 2000.0;
  CHECK(chi2 < 27.9);
}

TEST_CASE("Spectral derivatives of a sine are exact", "[psd][derivatives]") {
  // z = A sin(2πx/λ) + B cos(2πx/μ) on a period of 50 m holding whole numbers of both waves.
  const double A = 1e-3, B = 3e-4, lam = 5.0, mu = 12.5, dx = 0.05;
  const std::size_t N = 1000;
  std::vector<double> z(N);
  for (std::size_t j = 0; j < N; ++j) {
    const double x = j * dx;
    z[j] = A * std::sin(2 * pi * x / lam) + B * std::cos(2 * pi * x / mu);
  }
  const Derivatives d = spectral_derivatives(z, dx);
  const double ka = 2 * pi / lam, kb = 2 * pi / mu;
  double e1 = 0.0, e2 = 0.0;
  for (std::size_t j = 0; j < N; ++j) {
    const double x = j * dx;
    e1 = std::max(e1, std::abs(d.dz_dx[j] - (A * ka * std::cos(ka * x) - B * kb * std::sin(kb * x))));
    e2 = std::max(e2, std::abs(d.d2z_dx2_per_m[j] - (-A * ka * ka * std::sin(ka * x) - B * kb * kb * std::cos(kb * x))));
  }
  INFO("e1 = " << e1 << ", e2 = " << e2);
  CHECK(e1 <= 1e-12 * A * ka);
  CHECK(e2 <= 1e-10 * A * ka * ka);  // round-off amplified by (2πn)² up to the Nyquist bin
}

TEST_CASE("Realisation derivatives agree with fine-grid central differences", "[psd][derivatives]") {
  // Central differences on dx = 0.01 m err by ≈ (k dx)²/6 (z') and (k dx)²/12 (z'') relative to the
  // amplitude at wavenumber k = 2π/λ; at λmin = 3 m that is 7e-5 and 4e-5: a 1e-3 bound is safe,
  // while a wrong sign or factor 2π would fail it by orders of magnitude.
  ProfileOptions o = german_options({band_D1(), band_D2()}, 100.0, 0.01);
  o.derivatives = true;
  const Profile p = generate_profile(o, 3, 0);
  double e1 = 0.0, e2 = 0.0, m1 = 0.0, m2 = 0.0;
  const double h = o.dx_m;
  for (std::size_t j = 1; j + 1 < p.z_m.size(); ++j) {
    const double fd1 = (p.z_m[j + 1] - p.z_m[j - 1]) / (2 * h);
    const double fd2 = (p.z_m[j + 1] - 2 * p.z_m[j] + p.z_m[j - 1]) / (h * h);
    e1 = std::max(e1, std::abs(fd1 - p.dz_dx[j]));
    e2 = std::max(e2, std::abs(fd2 - p.d2z_dx2_per_m[j]));
    m1 = std::max(m1, std::abs(p.dz_dx[j]));
    m2 = std::max(m2, std::abs(p.d2z_dx2_per_m[j]));
  }
  CHECK(e1 <= 1e-3 * m1);
  CHECK(e2 <= 1e-3 * m2);
}

TEST_CASE("The sampling rule dx <= lambda_min/10 is enforced", "[psd][realisation]") {
  ProfileOptions o = german_options({band_D1()}, 100.0, 0.3);
  CHECK_NOTHROW(make_plan(o));
  o.dx_m = 0.31;
  try {
    make_plan(o);
    FAIL("coarse grid accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "dx_m");
  }
  o.dx_m = 0.05;
  o.period_m = 20.0;  // shorter than λmax = 25 m of D1 (and than the window)
  try {
    make_plan(o);
    FAIL("period shorter than the longest wavelength accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "period_m");
  }
  o.period_m = 0.0;
  o.length_m = -1.0;
  CHECK_THROWS_AS(make_plan(o), InvalidInput);
  o.length_m = 100.0;
  o.scaling = Scaling::scale_exact;  // without a target
  try {
    make_plan(o);
    FAIL("scaling without target accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "sigma_mm");
  }
}
