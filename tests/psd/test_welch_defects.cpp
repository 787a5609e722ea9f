// Welch verification of realisations, and isolated defects (issue 4).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "psd/bands.hpp"
#include "psd/defects.hpp"
#include "psd/errors.hpp"
#include "psd/realisation.hpp"
#include "psd/welch.hpp"

using namespace viaduct::psd;

namespace {
constexpr double pi = std::numbers::pi;
}

TEST_CASE("Welch estimate of a sine integrates to its variance", "[psd][welch]") {
  // z = A sin(2π n0 x), n0 on a segment bin: Σ Ŝ Δn = A²/2 (Hann, density scaling) to rounding.
  const double A = 2e-3, dx = 0.1, n0 = 0.1;
  std::vector<double> z(20000);
  for (std::size_t j = 0; j < z.size(); ++j) z[j] = A * std::sin(2 * pi * n0 * j * dx);
  const WelchEstimate w = welch(z, dx, 1000);
  double v = 0.0;
  for (double s : w.S_m3) v += s * w.dn_cpm;
  CHECK(v == Approx(A * A / 2).epsilon(1e-3));
  CHECK(w.n_segments == 39);
}

TEST_CASE("Welch estimate of a long realisation follows S in the band and is empty outside", "[psd][welch][slow]") {
  // 20 km of German low in D1 at dx = 0.1 m; Welch with 200 m Hann segments, 50 % overlap:
  // K = 199 segments, relative standard error of each Ŝ_k ≈ 1/√(0.95 K) = 0.073 (Gaussian
  // bound; random-phase data with deterministic amplitudes scatter less). Interior bins (2 bins
  // = the Hann main-lobe half-width away from each band edge):
  //   * every bin within 5 SE of S (0.36),
  //   * mean of Ŝ/S within 5 SE/√(m/2) of 1 (m bins, adjacent Hann bins ≈ half-correlated).
  // Outside the band, beyond 4 bins from an edge, only Hann sidelobe leakage remains (sidelobes
  // −31 dB at 2.5 bins, falling 18 dB/octave: ≈ 1e-4 of the variance leaks past 4 bins, mostly
  // below the strong long-wave edge at 25 m); the bound 1e-3 still separates "nothing outside" from
  // an unlimited spectrum, whose D2 content alone would be ≈ 2.8 × the D1 variance (§5.1).
  ProfileOptions o;
  o.spectrum = make_preset("german_low");
  o.bands = {band_D1()};
  o.length_m = 20000.0;
  o.dx_m = 0.1;
  const Profile p = generate_profile(o, 1, 0);
  const std::size_t M = 2000;
  const WelchEstimate w = welch(p.z_m, o.dx_m, M);
  const double se = 1.0 / std::sqrt(0.95 * static_cast<double>(w.n_segments));
  REQUIRE(w.n_segments == 199);
  const double nlo = n_lo(band_D1()), nhi = n_hi(band_D1());
  double ratio_sum = 0.0, out = 0.0, total = 0.0;
  int m = 0;
  for (std::size_t k = 1; k < w.n_cpm.size(); ++k) {
    const double n = w.n_cpm[k];
    total += w.S_m3[k] * w.dn_cpm;
    if (n >= nlo + 2 * w.dn_cpm && n <= nhi - 2 * w.dn_cpm) {
      const double r = w.S_m3[k] / evaluate(o.spectrum, n);
      INFO("n = " << n << " ratio " << r);
      CHECK(std::abs(r - 1.0) < 5.0 * se);
      ratio_sum += r;
      ++m;
    } else if (n < nlo - 4 * w.dn_cpm || n > nhi + 4 * w.dn_cpm) {
      out += w.S_m3[k] * w.dn_cpm;
    }
  }
  REQUIRE(m > 40);
  CHECK(std::abs(ratio_sum / m - 1.0) < 5.0 * se / std::sqrt(m / 2.0));
  INFO("out-of-band fraction " << out / total);
  CHECK(out < 1e-3 * total);
}

TEST_CASE("A cosine dip has the prescribed depth, length and analytic slope", "[psd][defects]") {
  Profile p;
  p.dx_m = 0.01;
  p.z_m.assign(10001, 0.0);  // 100 m flat
  p.dz_dx.assign(p.z_m.size(), 0.0);
  p.d2z_dx2_per_m.assign(p.z_m.size(), 0.0);
  const Defect dip{DefectShape::dip, 50.0, 2.0, 2e-3};  // Frýba-type local irregularity
  const Defect bump{DefectShape::bump, 80.0, 4.0, 1e-3};
  add_defects({dip, bump}, p);
  CHECK(p.z_m[5000] == Approx(-2e-3).epsilon(1e-12));  // centre of the dip
  CHECK(p.z_m[8000] == Approx(1e-3).epsilon(1e-12));
  CHECK(p.z_m[4899] == 0.0);                          // before x_c − ℓ/2 = 49 m
  CHECK(std::abs(p.z_m[4900]) < 1e-15);               // starts at zero
  CHECK(p.z_m[4950] == Approx(-1e-3).epsilon(1e-9));  // half depth at a quarter length
  // Slope against central differences of the shape (error ≈ (k h)²/6 with k = 2π/ℓ: 1.6e-4).
  for (std::size_t j = 4901; j < 5100; ++j) {
    const double fd = (p.z_m[j + 1] - p.z_m[j - 1]) / (2 * p.dx_m);
    CHECK(p.dz_dx[j] == Approx(fd).margin(1e-3 * 2e-3 * pi / 2.0 * 2.0));
  }
  CHECK(p.d2z_dx2_per_m[5000] == Approx(2e-3 / 2 * std::pow(2 * pi / 2.0, 2)).epsilon(1e-12));
}

TEST_CASE("A defect added to a random profile adds exactly its shape, bad defects name the field", "[psd][defects]") {
  ProfileOptions o;
  o.spectrum = make_preset("german_low");
  o.length_m = 200.0;
  o.dx_m = 0.05;
  const Profile base = generate_profile(o, 11, 0);
  Profile p = base;
  const Defect d{DefectShape::dip, 100.0, 3.0, 1.5e-3};
  add_defects({d}, p);
  for (std::size_t j = 0; j < p.z_m.size(); ++j) {
    const double x = j * o.dx_m;
    const double expected = std::abs(x - 100.0) <= 1.5 ? -0.75e-3 * (1 + std::cos(2 * pi * (x - 100.0) / 3.0)) : 0.0;
    REQUIRE(p.z_m[j] - base.z_m[j] == Approx(expected).margin(1e-15));
  }
  Profile q = base;
  try {
    add_defects({d, Defect{DefectShape::bump, 199.5, 3.0, 1e-3}}, q);
    FAIL("defect outside the profile accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "defects/1/x_m");
  }
  try {
    add_defects({Defect{DefectShape::dip, 50.0, 0.2, 1e-3}}, q);
    FAIL("under-sampled defect accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "defects/0/length_m");
  }
}
