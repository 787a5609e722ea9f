// Spectra, conversion into the internal convention and band variance (issue 4).
//
// References used here are independent of the library: every preset formula is re-typed below in
// the variable and units of its source (constants from ../shared/reference/eurocode-and-data.md §5
// and the seed paper Eq. 1–3) and integrated by composite Simpson on a fine uniform grid.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "psd/bands.hpp"
#include "psd/errors.hpp"
#include "psd/spectrum.hpp"
#include "psd/variance.hpp"

using namespace viaduct::psd;

namespace {
constexpr double pi = std::numbers::pi;

// Composite Simpson on [a, b] with m (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int m) {
  const double h = (b - a) / m;
  double s = f(a) + f(b);
  for (int i = 1; i < m; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

// Source formulas, source variables.
double german_rad(double W, double A) {  // m²/(rad/m), Ω in rad/m; fact sheet §5.1
  const double Wc = 0.8246, Wr = 0.0206;
  return A * Wc * Wc / ((W * W + Wr * Wr) * (W * W + Wc * Wc));
}
double fra_v2_rad_cm2(double W, double Av) {  // cm²/(rad/m); fact sheet §5.2
  const double Wc = 0.8245, k = 0.25;
  return k * Av * Wc * Wc / (W * W * (W * W + Wc * Wc));
}
double sncf_cyc(double n, double A) { return A / std::pow(1.0 + n / 0.0489, 3); }  // m³; §5.3
double fryba_cyc(double n, double A) {                                             // m³; seed Eq. 3 constants
  const double w1 = 23.294e-3, w2 = 13.123e-2;
  return A * w2 * w2 * (n * n + w1 * w1) / (std::pow(n, 4) * (n * n + w2 * w2));
}

// σ² in D1 by Simpson in the source variable: Ω over [2π/25, 2π/3] or n over [1/25, 1/3].
double d1_rad(const std::function<double(double)>& S_omega) { return simpson(S_omega, 2 * pi / 25.0, 2 * pi / 3.0, 200000); }
double d1_cyc(const std::function<double(double)>& S_n) { return simpson(S_n, 1.0 / 25.0, 1.0 / 3.0, 200000); }
}  // namespace

TEST_CASE("Conversion from rad/m to cycles/m is S(n) = 2*pi*S_Omega(2*pi*n) and keeps the variance", "[psd][spectrum]") {
  CHECK(density_cycles_from_rad(1.0) == Approx(2 * pi).epsilon(1e-15));
  const Spectrum g = make_preset("german_low");
  for (double n : {0.005, 0.04, 0.1, 0.3, 1.0}) {
    INFO("n = " << n);
    CHECK(evaluate(g, n) == Approx(2 * pi * german_rad(2 * pi * n, 4.032e-7)).epsilon(1e-13));
  }
  // ∫ S dn over D1 in cycles/m (library quadrature) equals ∫ S_Ω dΩ in rad/m (Simpson, test-side).
  const double v_rad = d1_rad([](double W) { return german_rad(W, 4.032e-7); });
  CHECK(variance(g, band_D1()) == Approx(v_rad).epsilon(1e-9));
  // A wrong conversion (no 2π Jacobian) would be off by 2π: make sure the test discriminates.
  CHECK(std::abs(variance(g, band_D1()) / (v_rad / (2 * pi)) - 1.0) > 1.0);
}

TEST_CASE("Each preset's sigma in D1 equals an independent Simpson integration of its formula", "[psd][spectrum][variance]") {
  struct Case {
    std::string name;
    double reference_variance;
  };
  const double fra_v2_A[6] = {1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339};
  const double fryba_A[6] = {15.53e-8, 8.85e-8, 4.92e-8, 2.75e-8, 1.57e-8, 0.98e-8};
  std::vector<Case> cases = {
      {"german_low", d1_rad([](double W) { return german_rad(W, 4.032e-7); })},
      {"german_high", d1_rad([](double W) { return german_rad(W, 1.080e-6); })},
      {"sncf_good", d1_cyc([](double n) { return sncf_cyc(n, 0.509 * 308e-6); })},
      {"sncf_poor", d1_cyc([](double n) { return sncf_cyc(n, 1.790 * 308e-6); })},
  };
  for (int c = 0; c < 6; ++c) {
    const double Av = fra_v2_A[c], A = fryba_A[c];
    cases.push_back({"fra_v2_class" + std::to_string(c + 1), d1_rad([Av](double W) { return 1e-4 * fra_v2_rad_cm2(W, Av); })});
    cases.push_back({"fra_fryba_class" + std::to_string(c + 1), d1_cyc([A](double n) { return fryba_cyc(n, A); })});
  }
  REQUIRE(cases.size() == preset_names().size());
  for (const auto& c : cases) {
    INFO(c.name);
    const Spectrum s = make_preset(c.name);
    CHECK(variance(s, band_D1()) == Approx(c.reference_variance).epsilon(1e-9));
  }
}

TEST_CASE("German and FRA v2 sigmas match the fact-sheet values (one-sided rad/m reading)", "[psd][spectrum]") {
  // eurocode-and-data.md §5.1 [C]: German low 0.98/1.65/2.12 mm, high 1.61/2.70/3.47 mm in
  // D1/D2/D3; quoted to 0.01 mm, so the tolerance is half a unit of the last digit (+ rounding slack).
  const double tol_mm = 0.006;
  const Spectrum lo = make_preset("german_low"), hi = make_preset("german_high");
  CHECK(sigma(lo, band_D1()) * 1e3 == Approx(0.98).margin(tol_mm));
  CHECK(sigma(lo, band_D2()) * 1e3 == Approx(1.65).margin(tol_mm));
  CHECK(sigma(lo, band_D3()) * 1e3 == Approx(2.12).margin(tol_mm));
  CHECK(sigma(hi, band_D1()) * 1e3 == Approx(1.61).margin(tol_mm));
  CHECK(sigma(hi, band_D2()) * 1e3 == Approx(2.70).margin(tol_mm));
  CHECK(sigma(hi, band_D3()) * 1e3 == Approx(3.47).margin(tol_mm));
  // TTB-2D rescales German low by (0.4/0.9843)² to reach 0.4 mm in 3–25 m: σ_D1 = 0.9843 mm.
  CHECK(sigma(lo, band_D1()) * 1e3 == Approx(0.9843).margin(0.00006));
  // §5.2 [C] FRA v2 D1 σ: 8.5, 7.8, 6.4, 5.7, 3.6 mm (to 0.1 mm) and 1.43 mm (to 0.01 mm).
  const double fra[5] = {8.5, 7.8, 6.4, 5.7, 3.6};
  for (int c = 0; c < 5; ++c) {
    INFO("FRA v2 class " << c + 1);
    CHECK(sigma(make_preset("fra_v2_class" + std::to_string(c + 1)), band_D1()) * 1e3 == Approx(fra[c]).margin(0.06));
  }
  CHECK(sigma(make_preset("fra_v2_class6"), band_D1()) * 1e3 == Approx(1.43).margin(tol_mm));
}

TEST_CASE("A tabulated PSD is interpolated log-log and integrated exactly for a power law", "[psd][spectrum][variance]") {
  // S = c·n^-3 tabulated at 3 nodes: the log-log interpolant is the power law itself.
  const double c = 2e-9;
  const std::vector<double> n = {0.01, 0.1, 1.0};
  const std::vector<double> S = {c * 1e6, c * 1e3, c};
  const Spectrum t = make_table(n, S);
  CHECK(evaluate(t, std::sqrt(0.01 * 0.1)) == Approx(std::sqrt(S[0] * S[1])).epsilon(1e-13));
  CHECK(evaluate(t, 0.05) == Approx(c * std::pow(0.05, -3.0)).epsilon(1e-12));
  // ∫ c n^-3 dn = c/2 (a^-2 − b^-2): closed form.
  const double a = 0.02, b = 0.7;
  CHECK(band_variance(t, a, b) == Approx(0.5 * c * (1 / (a * a) - 1 / (b * b))).epsilon(1e-11));
  // Outside the table: an error, never an extrapolation.
  CHECK_THROWS_AS(evaluate(t, 2.0), InvalidInput);
  CHECK_THROWS_AS(band_variance(t, 0.005, 0.5), InvalidInput);
  // Invalid tables name the row.
  try {
    make_table({0.1, 0.05}, {1.0, 1.0});
    FAIL("decreasing n accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "psd/table/1");
  }
  CHECK_THROWS_AS(make_table({0.1, 0.2}, {1.0, -1.0}), InvalidInput);
}

TEST_CASE("An unknown preset is an error that lists the valid names", "[psd][spectrum]") {
  try {
    make_preset("chinese_tbt3352");
    FAIL("unknown preset accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "psd");
    CHECK(std::string(e.what()).find("german_low") != std::string::npos);
  }
}
