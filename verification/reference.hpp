#pragma once
// Independent references of the verification cases, written apart from the production code: closed forms
// and small solvers that use only the textbook equations (no engine or eurocode function). Each names its
// source. Some are ported from the library tests (tests/engine, tests/eurocode, tests/psd), where the same
// reference already guards the code.

#include <vector>

namespace viaduct::verification::reference {

// ---- Euler–Bernoulli beams ----
// fₙ = (βₙL)²/(2πL²)·√(EI/μ) for a uniform beam whose end conditions give the root βₙL.
double beam_frequency_hz(double betaL, double L, double EI, double mu);

// ---- One force P crossing a simply supported beam (Frýba 1999, "Vibration of solids and structures
// under moving loads", §1.3: modal series, each mode in closed form) ----
// Mid-span deflection (w positive up, so −) at time t after the force entered at x = 0 with speed v;
// after t = L/v the modes vibrate freely from their state at exit. Modal damping ζₙ = α/(2ωₙ) + βωₙ/2
// (Rayleigh; 0, 0 for none); modes with ζₙ ≥ 0.99 are left out (their share is < 1e-4).
double fryba_midspan_m(double t, double P, double v, double L, double EI, double mu, double rayleigh_alpha, double rayleigh_beta,
                       int n_modes);

// Free-vibration amplitude of the first mode after one force has crossed (undamped, closed form):
// A₁ = (2P/μL)·2Ω|cos(ω₁L/2v)| / (ω₁|ω₁² − Ω²|), Ω = πv/L. It vanishes at the cancellation speeds
// v = 2n₀L/(2i − 1), i = 2, 3, … (ω₁L/2v an odd multiple of π/2).
double single_force_residual_amplitude_m(double P, double v, double L, double EI, double mu);

// ---- A sprung mass (body m_b on k, c, over a wheel m_w in rigid contact) crossing a simply supported,
// undamped beam: independent modal solution integrated by classical RK4 (ported from
// tests/engine/test_interaction.cpp). Starts in static equilibrium with the wheel at x = 0, ends when it
// leaves the beam. ----
struct SprungMassResponse {
  double max_abs_midspan_w_m = 0.0, max_abs_body_a_ms2 = 0.0;
  std::vector<double> t_s, midspan_w_m;  // every `keep_every`-th step
};
SprungMassResponse sprung_mass_modal_rk4(double L, double EI, double mu, double body_kg, double wheel_kg, double k, double c,
                                         double v, int n_modes, double h_s, int keep_every = 50);

// ---- Moving forces on a simply supported beam by analytic sine modes, Newmark average acceleration per
// mode (a different integrator from the production modal solver's exact piecewise-linear recurrence).
// Modes n = 1 … n_modes (ωₙ = (nπ/L)²√(EI/μ)), uniform damping ζ, modal mass μL/2. Forces act while
// 0 ≤ x ≤ L; the passage lasts until the last axle leaves. Peaks of |w| and |a| per section. ----
struct AxleLoad {
  double offset_m, load_N;
};
struct SectionPeak {
  double max_abs_w_m = 0.0, max_abs_a_ms2 = 0.0;
};
std::vector<SectionPeak> analytic_modal_passage(double L, double EI, double mu, double zeta, int n_modes,
                                                const std::vector<AxleLoad>& axles, double v,
                                                const std::vector<double>& sections_m, double dt_s);

// ---- Track irregularity PSD: the German vertical spectrum as the seed's Eq. 2 writes it, one-sided in
// Ω [rad/m]: S(Ω) = A Ωc² / ((Ω² + Ωr²)(Ω² + Ωc²)), Ωr = 0.0206, Ωc = 0.8246 rad/m, A = 4.032e-7 m²·rad/m
// (low disturbance; fact sheet §5.1 [V2]). ----
double german_low_rad(double omega_rad_per_m);
// Its variance over the wavelengths [λmin, λmax] by composite Simpson in Ω (m panels).
double german_low_band_variance_m2(double lambda_min_m, double lambda_max_m, int m = 200000);

}  // namespace viaduct::verification::reference
