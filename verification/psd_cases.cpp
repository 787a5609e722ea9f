// Track-irregularity realisations (psd/) against their target spectra: band variance over many
// realisations and the Welch spectrum of one long realisation (the checks of tests/psd).
#include <algorithm>
#include <cmath>

#include "psd/bands.hpp"
#include "psd/realisation.hpp"
#include "psd/spectrum.hpp"
#include "psd/welch.hpp"
#include "verification/groups.hpp"
#include "verification/reference.hpp"

namespace viaduct::verification {
namespace {

double mean_square(const std::vector<double>& z) {
  double s = 0.0;
  for (double v : z) s += v * v;
  return s / static_cast<double>(z.size());
}

// The German low spectrum in the internal convention, from the seed's Eq. 2 written here: S(n) = 2π S_Ω(2πn).
double german_low_cycles(double n) { return 2 * M_PI * reference::german_low_rad(2 * M_PI * n); }

CaseResult band_variance() {
  CaseResult r;
  r.purpose =
      "Random-phase realisations of the German low spectrum carry, on average, the variance of the spectrum "
      "in each EN 13848 band (D1 3–25 m, D2 25–70 m, D3 70–150 m): 400 realisations (Philox seed 12345) of a "
      "100 m window, dx = 0.1 m.";
  r.reference =
      "The band integral of the seed's Eq. 2 (one-sided in Ω) by composite Simpson, 200 000 panels, written "
      "here; tolerance 4·ŝ/√R from the central limit theorem (ŝ the sample SD of the realisations' mean "
      "squares). Also the fact sheet's σ = 0.98 mm in D1.";
  r.source =
      "Cantero et al. 2016 Eq. 2; constants: fact sheet §5.1 [V2] (IrrPy, CNpsd, TTB-2D); σ(D1) 0.98 mm: fact sheet §5.1 [C]";
  const int R = 400;
  Plot p{"Mean square of each realisation, D1 (German low)", "realisation", "s² [mm²]"};
  for (const psd::Band& band : {psd::band_D1(), psd::band_D2(), psd::band_D3()}) {
    psd::ProfileOptions o;
    o.spectrum = psd::make_preset("german_low");
    o.bands = {band};
    o.length_m = 100.0;
    o.dx_m = 0.1;
    o.period_m = 1000.0;
    const psd::SynthesisPlan plan = psd::make_plan(o);
    std::vector<double> s2(R);
    for (int k = 0; k < R; ++k) s2[k] = mean_square(psd::realise(plan, 12345, k).z_m);
    double m = 0.0;
    for (double v : s2) m += v;
    m /= R;
    double var = 0.0;
    for (double v : s2) var += (v - m) * (v - m);
    const double sd = std::sqrt(var / (R - 1));
    const double expected = reference::german_low_band_variance_m2(band.lambda_min_m, band.lambda_max_m);
    add_check(r, band.name + ": mean of s² over 400 realisations [mm²]", 1e6 * m, 1e6 * expected, 1e6 * 4.0 * sd / std::sqrt(R),
              Criterion::absolute);
    if (band.name == "D1") {
      Curve c{"s² of realisation k", false, true}, e{"band integral of the PSD", true};
      for (int k = 0; k < 100; ++k) c.x.push_back(k), c.y.push_back(1e6 * s2[k]);
      e.x = {0.0, 99.0}, e.y = {1e6 * expected, 1e6 * expected};
      p.curves = {c, e};
    }
  }
  add_check(r, "σ of German low in D1 [mm] vs fact sheet", 1e3 * std::sqrt(reference::german_low_band_variance_m2(3, 25)), 0.98,
            0.005, Criterion::absolute);
  r.plots.push_back(p);
  return r;
}

CaseResult welch_spectrum() {
  CaseResult r;
  r.purpose =
      "The Welch spectrum of one 20 km realisation of German low in D1 (dx = 0.1 m; 200 m Hann segments, 50 % "
      "overlap, K = 199) follows the target PSD inside the band and is empty outside it.";
  r.reference =
      "The target S(n) = 2π S_Ω(2πn) of the seed's Eq. 2 written here; tolerances from the Welch estimator's "
      "relative standard error 1/√(0.95 K) = 0.073 (Hann, 50 % overlap): every interior bin within 5 SE, the "
      "mean ratio within 5 SE/√(m/2); out-of-band energy below 1e-3 of the total (Hann leakage ≈ 1e-4).";
  r.source = "Welch P.D. (1967), IEEE Trans. Audio Electroacoust. 15(2):70; Cantero et al. 2016 Eq. 2; fact sheet §5.1";
  psd::ProfileOptions o;
  o.spectrum = psd::make_preset("german_low");
  o.bands = {psd::band_D1()};
  o.length_m = 20000.0;
  o.dx_m = 0.1;
  const psd::Profile prof = psd::generate_profile(o, 1, 0);
  const psd::WelchEstimate w = psd::welch(prof.z_m, o.dx_m, 2000);
  const double se = 1.0 / std::sqrt(0.95 * static_cast<double>(w.n_segments));
  const double nlo = psd::n_lo(psd::band_D1()), nhi = psd::n_hi(psd::band_D1());
  double ratio_sum = 0.0, out = 0.0, total = 0.0, worst = 0.0;
  int m = 0;
  Plot p{"Welch estimate of one 20 km realisation against the target PSD (D1)", "n [cycles/m]", "S [m³]"};
  p.vlines = {nlo, nhi};
  p.xscale = p.yscale = "log";
  Curve c{"Welch estimate (psd::welch)"}, t{"target S(n), seed Eq. 2", true};
  for (std::size_t k = 1; k < w.n_cpm.size(); ++k) {
    const double n = w.n_cpm[k];
    total += w.S_m3[k] * w.dn_cpm;
    if (n >= nlo + 2 * w.dn_cpm && n <= nhi - 2 * w.dn_cpm) {
      const double ratio = w.S_m3[k] / german_low_cycles(n);
      worst = std::max(worst, std::abs(ratio - 1.0));
      ratio_sum += ratio;
      ++m;
    } else if (n < nlo - 4 * w.dn_cpm || n > nhi + 4 * w.dn_cpm) {
      out += w.S_m3[k] * w.dn_cpm;
    }
    if (n >= 0.5 * nlo && n <= 1.5 * nhi && w.S_m3[k] > 0) {
      c.x.push_back(n), c.y.push_back(w.S_m3[k]);
      if (n >= nlo && n < nhi) t.x.push_back(n), t.y.push_back(german_low_cycles(n));
    }
  }
  add_check(r, "mean of Ŝ/S over " + std::to_string(m) + " interior bins", ratio_sum / m, 1.0, 5.0 * se / std::sqrt(m / 2.0),
            Criterion::absolute);
  add_check(r, "worst |Ŝ/S − 1| of a bin", worst, 0.0, 5.0 * se, Criterion::absolute);
  add_check(r, "out-of-band energy / total", out / total, 0.0, 1e-3, Criterion::absolute);
  p.curves = {c, t};
  r.plots.push_back(p);
  return r;
}

}  // namespace

std::vector<VerificationCase> psd_cases() {
  return {
      {"psd.band_variance", "Irregularity realisations: band variance", "Track irregularities", false, band_variance},
      {"psd.welch_spectrum", "Irregularity realisations: Welch spectrum", "Track irregularities", false, welch_spectrum},
  };
}

}  // namespace viaduct::verification
