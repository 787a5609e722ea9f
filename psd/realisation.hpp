#pragma once
// Random profile realisations z(x) on a uniform grid (random-phase spectral synthesis).
//
// MODEL. On a synthesis period P = N·dx (N an FFT size ≥ the output window), the profile is the
// trigonometric sum over the frequency bins n_k = k/P that lie in the band set:
//     z(x) = Σ_k a_k cos(2π n_k x + φ_k),      a_k = √(2 p_k),
// with p_k = ∫_{cell k} S dn the PSD integrated over the bin's cell (cells tile each band exactly:
// edges at the band limits and midway between consecutive in-band bins), so that
//     E[z(x)²] = Σ p_k = ∫_bands S dn     exactly (up to the quadrature, variance.hpp).
// The sum is evaluated by one inverse real FFT (FFTW c2r) and the output is the window
// x_j = j·dx, j = 0 … n_out−1, n_out = round(L/dx) + 1. z is the vertical deviation, positive up, [m].
//
// DERIVATIVES are spectral (exact derivatives of the same trigonometric sum), never finite
// differences: z' from a_k·2πn_k, z'' from a_k·(2πn_k)², each by its own c2r.
//
// REPRODUCIBILITY CONTRACT. φ_k = 2π·u, u ∈ [0,1) from Philox4x64-10 (Random123) with
//     key = {seed, realisation}, counter = {k, 0, 0, 0}, u = (word0 >> 11)·2⁻⁵³.
// φ_k depends on (seed, realisation, bin index k) only: not on time, thread, call order or on the
// band set. Hence (i) the same (seed, realisation, spectrum, bands, grid) gives a bit-identical
// profile on any thread, (ii) nested band sets on the same grid share the phases of their common
// bins, so z_{D1+D2} = z_{D1} + z_{D2}. Changing dx or the period changes the bin grid (and P).
//
// SAMPLING RULE. dx ≤ λmin / 10 (λmin = shortest wavelength synthesised, output or scaling band):
// ≥ 10 samples per shortest wavelength, so the piecewise-linear interpolant a solver uses between
// samples errs by at most (2π·dx/λ)²/8 ≤ 4.9 % of the amplitude at λmin (less at longer, more
// energetic wavelengths). Violations throw InvalidInput("dx_m"). The wheel–rail contact patch
// (~1 cm) is far shorter than λmin ≥ 0.5 m of these spectra, so no contact filter is applied here.
//
// SCALING to a target σ in the scaling band (default D1, seed §4.2):
//   scale_psd   — S is multiplied by σ_target² / ∫_D1 S dn: σ in D1 holds on average (E over
//                 realisations); every realisation keeps its own sample σ.
//   scale_exact — each realisation is multiplied by σ_target / σ̂, σ̂ the sample standard
//                 deviation over the output window of its D1 content (same phases): the D1 content
//                 of every realisation has σ = σ_target exactly.
// Both factors depend on the scaling band only, so nested band sets share them.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "psd/bands.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::psd {

enum class Scaling { none, scale_psd, scale_exact };

// Samples per shortest wavelength required by the sampling rule above.
inline constexpr double min_samples_per_wavelength = 10.0;

struct ProfileOptions {
  Spectrum spectrum;
  std::vector<Band> bands = {band_D1()};  // output band set, pairwise disjoint
  double length_m = 0.0;                  // output window [0, length_m]
  double dx_m = 0.0;                      // grid step
  double period_m = 0.0;                  // synthesis period; 0 = automatic: max(L + dx, 2·longest wavelength)
  Scaling scaling = Scaling::none;
  double target_sigma_m = 0.0;  // σ target in scaling_band (scaling != none)
  Band scaling_band = band_D1();
  bool derivatives = false;  // also compute z' and z''
};

namespace detail {
struct FftPlan;
}

// Everything that does not depend on the random phases, computed once and shared (read-only) by
// all realisations of a campaign; realise() may be called concurrently on one plan.
struct SynthesisPlan {
  ProfileOptions options;
  std::size_t n_fft = 0;                    // N, synthesis length in samples
  std::size_t n_out = 0;                    // output samples
  double period_m = 0.0;                    // N·dx
  double psd_gain = 1.0;                    // factor on S (scale_psd), else 1
  std::vector<std::size_t> bins;            // output bins k (ascending)
  std::vector<double> amplitude_m;          // a_k for `bins`, gain included
  std::vector<std::size_t> scaling_bins;    // bins of the scaling band
  std::vector<double> scaling_amplitude_m;  // a_k for `scaling_bins`, gain included
  double expected_variance_m2 = 0.0;        // Σ a_k²/2 over output bins
  std::shared_ptr<const detail::FftPlan> fft;
};

struct Profile {
  double dx_m = 0.0;
  std::vector<double> z_m;            // z(x_j), x_j = j·dx
  std::vector<double> dz_dx;          // z'(x_j) [-] (empty unless derivatives)
  std::vector<double> d2z_dx2_per_m;  // z''(x_j) [1/m] (empty unless derivatives)
  double scale_factor = 1.0;          // amplitude factor applied by scale_exact (1 otherwise)
  std::uint64_t seed = 0;
  std::uint64_t realisation = 0;
};

// Validates the options (InvalidInput naming the field) and precomputes the plan.
SynthesisPlan make_plan(const ProfileOptions& options);

// Realisation `realisation` of the campaign `seed`: a pure function of its arguments.
Profile realise(const SynthesisPlan& plan, std::uint64_t seed, std::uint64_t realisation);
// Same, into `out`, reusing its storage (for campaigns that consume one realisation at a time).
void realise(const SynthesisPlan& plan, std::uint64_t seed, std::uint64_t realisation, Profile& out);

// Convenience: make_plan + realise.
Profile generate_profile(const ProfileOptions& options, std::uint64_t seed, std::uint64_t realisation);

// The phase φ_k ∈ [0, 2π) of bin k (contract above).
double phase(std::uint64_t seed, std::uint64_t realisation, std::uint64_t bin);

// Throws InvalidInput("dx_m") unless 0 < dx ≤ λmin / min_samples_per_wavelength.
void check_sampling(double dx_m, double lambda_min_m);

// Spatial frequency of bin k on the plan's grid [cycles/m].
inline double bin_frequency(const SynthesisPlan& p, std::size_t k) {
  return static_cast<double>(k) / (static_cast<double>(p.n_fft) * p.options.dx_m);
}

}  // namespace viaduct::psd
