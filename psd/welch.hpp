#pragma once
// Welch estimate of the one-sided PSD of a sampled profile, in the internal convention
// (n in cycles/m, S in m²/(cycle/m)), for verification of realisations.
//
// Segments of M samples overlapping by `overlap`·M, mean removed, Hann window w_j = sin²(πj/M);
// per segment Ŝ_k = c_k·|Σ_j w_j z_j e^{−2πi jk/M}|²·dx / Σ_j w_j², c_k = 2 except at k = 0 and
// k = M/2 (c = 1), averaged over segments. Then Σ_k Ŝ_k·Δn ≈ variance, Δn = 1/(M·dx).
// For K segments at 50 % overlap the relative standard error of Ŝ_k is ≈ 1/√(0.95·K) (Welch 1967,
// Hann window; used by the tests to derive tolerances).
#include <cstddef>
#include <vector>

namespace viaduct::psd {

struct WelchEstimate {
  std::vector<double> n_cpm;  // bin frequencies k/(M·dx), k = 0 … M/2
  std::vector<double> S_m3;   // one-sided PSD estimate
  double dn_cpm = 0.0;        // bin spacing 1/(M·dx)
  std::size_t n_segments = 0;
};

// Throws std::invalid_argument unless 4 ≤ M ≤ z.size(), M even, 0 ≤ overlap < 1, dx > 0.
WelchEstimate welch(const std::vector<double>& z_m, double dx_m, std::size_t segment_samples, double overlap = 0.5);

}  // namespace viaduct::psd
