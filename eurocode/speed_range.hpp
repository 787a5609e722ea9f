#pragma once
// Speeds for a dynamic analysis, EN 1991-2 §6.4.6.2 [M]: from 40 m/s (or a user minimum) up to the maximum
// design speed 1.2 × the maximum line speed. EN 1991-2 fixes no step; it asks for smaller increments near
// resonant speeds. We use a uniform step (default 5 km/h) plus a finer step around every predicted
// resonant speed v = n₀·λ/i, λ = D (the coach length), i = 1 … 4 (EN 1991-2 6.4.6.3 [M]).

#include <nlohmann/json.hpp>
#include <vector>

#include "engine/model_input.hpp"

namespace viaduct::eurocode {

struct SpeedRangeOptions {
  double max_line_speed_m_per_s = 0.0;  // required, > 0
  double min_speed_m_per_s = 40.0;      // EN 1991-2 6.4.6.2 [M]
  double max_speed_factor = 1.2;        // EN 1991-2 6.4.6.2 [M]
  double step_m_per_s = 5.0 / 3.6;      // 5 km/h (practice; no value in EN 1991-2)
  // Refinement: around each resonant speed inside the range, extra speeds every refine_step within
  // ± refine_halfwidth (both > 0 to refine; 0 disables).
  double refine_step_m_per_s = 1.0 / 3.6;
  double refine_halfwidth_m_per_s = 5.0 / 3.6;
  std::vector<double> frequencies_hz;  // n₀ (and any other frequencies to predict resonance for)
  std::vector<double> wavelengths_m;   // λ, e.g. the D of each HSLM train
  int max_order = 4;                   // i = 1 … max_order
};

struct ResonantSpeed {
  double speed_m_per_s = 0.0;
  double frequency_hz = 0.0;
  double wavelength_m = 0.0;
  int order = 1;  // i
  bool in_range = false;
};

struct SpeedRange {
  double min_m_per_s = 0.0, max_m_per_s = 0.0;
  std::vector<double> speeds_m_per_s;     // ascending, unique, includes both ends and every in-range resonance
  std::vector<ResonantSpeed> resonances;  // every predicted v = n·λ/i, sorted by speed
};

// Speeds live on an exact decimal grid in km/h (the unit engineers read): the uniform grid is
// min + k·step, the refinement windows are multiples of refine_step (not offsets from an irrational
// resonant speed), and each resonant speed itself is rounded to 0.1 km/h; a speed within a quarter of
// the finest step of one already present is merged into it (issue 17: no 144.00156 or 240.00000000000003,
// no near-duplicates 0.002 km/h apart).
// Throws std::invalid_argument on a non-positive line speed or step, or an empty range.
SpeedRange design_speed_range(const SpeedRangeOptions& options);
// Speeds in m/s and, at this edge, km/h; the resonances with (n, λ, i, in_range).
nlohmann::json to_json(const SpeedRange& r);

// km/h at the edges: v·3.6 rounded to 1e-6 km/h, so a speed given or generated as a decimal in km/h is
// printed as that decimal (240, not 240.00000000000003).
double speed_kmh(double speed_m_per_s);
// A km/h value on the 1e-6 km/h grid (the same rounding), for grids built in km/h.
double round_kmh(double kmh);

// The λ = D of HSLM-A1 … A10 (Table 6.3), for SpeedRangeOptions::wavelengths_m.
std::vector<double> hslm_a_wavelengths_m();

// The wavelengths at which a train's axles load a mode in step: the local maxima of its load spectrum
// A(λ) = |Σ_j P_j·exp(2πi·x_j/λ)| / Σ_j P_j (x_j the axle offsets) on [λ_min, λ_max]. N equal coaches of
// length D peak at λ = D/i (EN 1991-2 6.4.6.3 practice: v = n0·D/i), with side lobes of about 2/(3π) of
// the peak between; a real train's coaches of several lengths give peaks of their own. The resonance of
// a mode of frequency n at speed v reads the train at λ = v/n. Kept: maxima of at least
// `fraction_of_largest` × the largest A on the interval (its ends included, so that the side lobes beside a
// peak just outside stay out), at most `max_count` of the largest, in increasing λ.
struct TrainWavelength {
  double wavelength_m = 0.0;
  double amplitude = 0.0;  // A(λ), 0…1
};
std::vector<TrainWavelength> train_resonance_wavelengths(const std::vector<Axle>& axles, double lambda_min_m, double lambda_max_m,
                                                         double fraction_of_largest = 0.5, int max_count = 6);
// A(λ) of train_resonance_wavelengths.
double train_load_spectrum(const std::vector<Axle>& axles, double lambda_m);

}  // namespace viaduct::eurocode
