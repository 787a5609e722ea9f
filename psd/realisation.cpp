#include "psd/realisation.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "psd/errors.hpp"
#include "psd/fft.hpp"
#include "psd/variance.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::psd {

namespace {
// Bins of band b on a grid of n_fft samples at dx, and the PSD power of their cells (gain included).
void band_bins(const Spectrum& s, const Band& b, std::size_t n_fft, double dx, double gain, std::vector<std::size_t>& bins,
               std::vector<double>& amplitude) {
  const double P = static_cast<double>(n_fft) * dx;
  const auto freq = [&](std::size_t k) { return static_cast<double>(k) / P; };
  const std::size_t k_first = static_cast<std::size_t>(std::max(1.0, std::floor(n_lo(b) * P) - 1.0));
  const std::size_t k_last = std::min(n_fft / 2 - 1, static_cast<std::size_t>(std::ceil(n_hi(b) * P) + 1.0));
  std::vector<std::size_t> in;
  for (std::size_t k = k_first; k <= k_last; ++k)
    if (contains(b, freq(k))) in.push_back(k);
  if (in.empty())
    throw InvalidInput("length_m", "band " + b.name + " [" + message_number(b.lambda_min_m) + ", " +
                                       message_number(b.lambda_max_m) + "] m contains no frequency bin of the " +
                                       message_number(P) + " m synthesis period: increase length_m or period_m");
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double lo = i == 0 ? n_lo(b) : 0.5 * (freq(in[i - 1]) + freq(in[i]));
    const double hi = i + 1 == in.size() ? n_hi(b) : 0.5 * (freq(in[i]) + freq(in[i + 1]));
    const double p = gain * band_variance(s, lo, hi);
    bins.push_back(in[i]);
    amplitude.push_back(std::sqrt(2.0 * p));
  }
}

void sort_by_bin(std::vector<std::size_t>& bins, std::vector<double>& a) {
  std::vector<std::size_t> idx(bins.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) { return bins[i] < bins[j]; });
  std::vector<std::size_t> b2;
  std::vector<double> a2;
  for (std::size_t i : idx) {
    b2.push_back(bins[i]);
    a2.push_back(a[i]);
  }
  bins = std::move(b2);
  a = std::move(a2);
}

// Fills X with (a_k/2)·m(n_k)·e^{iφ_k} for the given bins, runs c2r, copies n_out samples × factor.
// `mult` selects the spectral operator: 0 → 1, 1 → i·2πn, 2 → −(2πn)².
void synthesise(const SynthesisPlan& plan, const std::vector<std::size_t>& bins, const std::vector<double>& amp,
                const std::vector<double>& phases, int mult, detail::ComplexBuffer& X, detail::RealBuffer& out,
                std::vector<double>& dest) {
  X.zero();
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const double n = bin_frequency(plan, bins[i]);
    const double half = 0.5 * amp[i];
    const double c = std::cos(phases[i]), s = std::sin(phases[i]);
    double re = half * c, im = half * s;
    if (mult == 1) {  // multiply by i·w
      const double w = two_pi * n;
      const double r2 = -w * im, i2 = w * re;
      re = r2;
      im = i2;
    } else if (mult == 2) {
      const double w = two_pi * n;
      re *= -w * w;
      im *= -w * w;
    }
    X.data[bins[i]][0] = re;
    X.data[bins[i]][1] = im;
  }
  plan.fft->c2r(X.data, out.data);
  dest.assign(out.data, out.data + plan.n_out);
}

std::vector<double> phases_for(const std::vector<std::size_t>& bins, std::uint64_t seed, std::uint64_t k) {
  std::vector<double> ph(bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i) ph[i] = phase(seed, k, bins[i]);
  return ph;
}

}  // namespace

double phase(std::uint64_t seed, std::uint64_t realisation, std::uint64_t bin) {
  using G = r123::Philox4x64;
  G gen;
  const G::key_type key = {{seed, realisation}};
  const G::ctr_type ctr = {{bin, 0, 0, 0}};
  const G::ctr_type r = gen(ctr, key);
  const double u = static_cast<double>(r[0] >> 11) * 0x1.0p-53;  // [0, 1)
  return two_pi * u;
}

void check_sampling(double dx, double lambda_min) {
  if (!(std::isfinite(dx) && dx > 0.0)) throw InvalidInput("dx_m", message_number(dx) + ": must be > 0 m");
  const double dx_max = lambda_min / min_samples_per_wavelength;
  if (dx > dx_max * (1.0 + 1e-12))
    throw InvalidInput("dx_m", message_number(dx) + " m: sampling rule dx <= lambda_min/" +
                                   message_number(min_samples_per_wavelength) + " = " + message_number(dx_max) +
                                   " m (lambda_min = " + message_number(lambda_min) + " m)");
}

SynthesisPlan make_plan(const ProfileOptions& o) {
  validate_band_set(o.bands, "bands");
  if (!(std::isfinite(o.length_m) && o.length_m > 0.0))
    throw InvalidInput("length_m", message_number(o.length_m) + ": must be > 0 m");
  double lambda_min = shortest_wavelength_m(o.bands);
  double lambda_max = longest_wavelength_m(o.bands);
  if (o.scaling != Scaling::none) {
    if (!(std::isfinite(o.target_sigma_m) && o.target_sigma_m > 0.0))
      throw InvalidInput("sigma_mm", message_number(o.target_sigma_m * 1e3) + ": target sigma must be > 0 mm");
    lambda_min = std::min(lambda_min, o.scaling_band.lambda_min_m);
    lambda_max = std::max(lambda_max, o.scaling_band.lambda_max_m);
  }
  check_sampling(o.dx_m, lambda_min);
  if (!(std::isfinite(o.period_m) && o.period_m >= 0.0))
    throw InvalidInput("period_m", message_number(o.period_m) + ": must be >= 0 m (0 = automatic)");

  SynthesisPlan p;
  p.options = o;
  p.n_out = static_cast<std::size_t>(std::llround(o.length_m / o.dx_m)) + 1;
  if (p.n_out > (std::size_t{1} << 28))
    throw InvalidInput("length_m",
                       message_number(o.length_m) + " m at dx " + message_number(o.dx_m) + " m: more than 2^28 samples");
  double P = o.period_m > 0.0 ? o.period_m : std::max(o.length_m + o.dx_m, 2.0 * lambda_max);
  if (o.period_m > 0.0 && o.period_m < lambda_max)
    throw InvalidInput("period_m", message_number(o.period_m) + " m: must be >= the longest synthesised wavelength " +
                                       message_number(lambda_max) + " m (or 0 = automatic)");
  // Bounded before anything is allocated: a period of 1e15 m or a wavelength of 1e12 m asked for
  // gigabytes in seconds (issue 18). 2^25 samples = 1 678 km at 5 cm.
  if (!(P / o.dx_m <= static_cast<double>(std::size_t{1} << 25)))
    throw InvalidInput(o.period_m > 0.0 ? "period_m" : "wavelength_m",
                       message_number(P) + " m period at dx " + message_number(o.dx_m) +
                           " m: more than 2^25 samples (a shorter period or longest wavelength)");
  const std::size_t n_min = static_cast<std::size_t>(std::ceil(P / o.dx_m - 1e-9));
  if (n_min < p.n_out)
    throw InvalidInput("period_m", message_number(o.period_m) +
                                       " m: must be >= length_m + dx_m = " + message_number(o.length_m + o.dx_m) + " m");
  p.n_fft = detail::next_fast_size(n_min);
  p.period_m = static_cast<double>(p.n_fft) * o.dx_m;

  // Domain of a tabulated S must cover every synthesised band.
  for (std::size_t i = 0; i < o.bands.size(); ++i)
    if (n_lo(o.bands[i]) < domain_lo(o.spectrum) || n_hi(o.bands[i]) > domain_hi(o.spectrum))
      throw InvalidInput("psd", "table covers n = [" + message_number(domain_lo(o.spectrum)) + ", " +
                                    message_number(domain_hi(o.spectrum)) + "] cycles/m but band " + o.bands[i].name +
                                    " needs [" + message_number(n_lo(o.bands[i])) + ", " + message_number(n_hi(o.bands[i])) +
                                    "]");

  if (o.scaling == Scaling::scale_psd) {
    const double v = variance(o.spectrum, o.scaling_band);
    p.psd_gain = o.target_sigma_m * o.target_sigma_m / v;
  }
  for (const auto& b : o.bands) band_bins(o.spectrum, b, p.n_fft, o.dx_m, p.psd_gain, p.bins, p.amplitude_m);
  sort_by_bin(p.bins, p.amplitude_m);
  if (o.scaling == Scaling::scale_exact)
    band_bins(o.spectrum, o.scaling_band, p.n_fft, o.dx_m, p.psd_gain, p.scaling_bins, p.scaling_amplitude_m);
  for (double a : p.amplitude_m) p.expected_variance_m2 += 0.5 * a * a;
  p.fft = std::make_shared<const detail::FftPlan>(detail::FftPlan::Kind::c2r, p.n_fft);
  return p;
}

namespace {
// Per-thread scratch buffers, reused across realisations of the same FFT size (allocation and page
// faults otherwise dominate). They hold no state that survives a call: results never depend on them.
struct Workspace {
  std::size_t n = 0;
  std::unique_ptr<detail::ComplexBuffer> X;
  std::unique_ptr<detail::RealBuffer> buf;
  std::vector<double> zs;
  void ensure(std::size_t n_fft) {
    if (n == n_fft) return;
    X = std::make_unique<detail::ComplexBuffer>(n_fft / 2 + 1);
    buf = std::make_unique<detail::RealBuffer>(n_fft);
    n = n_fft;
  }
};
}  // namespace

void realise(const SynthesisPlan& plan, std::uint64_t seed, std::uint64_t k, Profile& out) {
  thread_local Workspace ws;
  ws.ensure(plan.n_fft);
  out.dx_m = plan.options.dx_m;
  out.seed = seed;
  out.realisation = k;
  out.scale_factor = 1.0;
  const std::vector<double> ph = phases_for(plan.bins, seed, k);
  synthesise(plan, plan.bins, plan.amplitude_m, ph, 0, *ws.X, *ws.buf, out.z_m);
  if (plan.options.derivatives) {
    synthesise(plan, plan.bins, plan.amplitude_m, ph, 1, *ws.X, *ws.buf, out.dz_dx);
    synthesise(plan, plan.bins, plan.amplitude_m, ph, 2, *ws.X, *ws.buf, out.d2z_dx2_per_m);
  } else {
    out.dz_dx.clear();
    out.d2z_dx2_per_m.clear();
  }
  if (plan.options.scaling == Scaling::scale_exact) {
    std::vector<double>& zs = ws.zs;
    synthesise(plan, plan.scaling_bins, plan.scaling_amplitude_m, phases_for(plan.scaling_bins, seed, k), 0, *ws.X, *ws.buf, zs);
    double mean = 0.0;
    for (double v : zs) mean += v;
    mean /= static_cast<double>(zs.size());
    double ss = 0.0;
    for (double v : zs) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / static_cast<double>(zs.size()));
    out.scale_factor = plan.options.target_sigma_m / sd;
    for (auto* v : {&out.z_m, &out.dz_dx, &out.d2z_dx2_per_m})
      for (double& x : *v) x *= out.scale_factor;
  }
}

Profile realise(const SynthesisPlan& plan, std::uint64_t seed, std::uint64_t k) {
  Profile out;
  realise(plan, seed, k, out);
  return out;
}

Profile generate_profile(const ProfileOptions& o, std::uint64_t seed, std::uint64_t k) { return realise(make_plan(o), seed, k); }

}  // namespace viaduct::psd
