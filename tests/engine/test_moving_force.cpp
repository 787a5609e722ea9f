// Moving forces on a simply supported beam against Frýba's modal series (Frýba 1999, "Vibration of solids
// and structures under moving loads", §1.3), and resonance of regularly spaced forces.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

// Mid-span deflection of a simply supported beam under a constant force P moving at v, by the modal
// series w(L/2, t) = −Σ qₙ(t) sin(nπ/2), each mode q̈ + 2ζₙωₙq̇ + ωₙ²q = (2P/μL) sin(nπvt/L) solved in
// closed form (particular + homogeneous solution, zero initial conditions).
double fryba_midspan(double t, double P, double v, double L, double EI, double mu, double alpha_r, double beta_r, int n_modes) {
  double w = 0.0;
  for (int n = 1; n <= n_modes; ++n) {
    const double s = std::sin(n * M_PI / 2);
    if (s == 0.0) continue;
    const double wn = std::pow(n * M_PI / L, 2) * std::sqrt(EI / mu);
    const double z = alpha_r / (2 * wn) + beta_r * wn / 2;  // Rayleigh: the same ζₙ as the FE model
    // Stiffness-proportional damping over-damps the high modes; their share of the mid-span deflection
    // is of order Σ_{n>15} n⁻⁴ < 1e-4 of the first mode's, so they are left out.
    if (z >= 0.99) continue;
    const double W = n * M_PI * v / L, F = 2 * P / (mu * L);
    const double D = std::pow(wn * wn - W * W, 2) + std::pow(2 * z * wn * W, 2);
    const double qp = F * ((wn * wn - W * W) * std::sin(W * t) - 2 * z * wn * W * std::cos(W * t)) / D;
    const double qp0 = -F * 2 * z * wn * W / D, dqp0 = F * (wn * wn - W * W) * W / D;
    const double wd = wn * std::sqrt(1 - z * z);
    const double A = -qp0, B = (z * wn * A - dqp0) / wd;
    const double q = qp + std::exp(-z * wn * t) * (A * std::cos(wd * t) + B * std::sin(wd * t));
    w -= q * s;
  }
  return w;
}

struct Fixture {
  double L = 20.0, EI = 8e10, mu = 14000.0, P = 2e5;
  double f1() const { return M_PI / (2 * L * L) * std::sqrt(EI / mu); }
};

}  // namespace

TEST_CASE("One force crossing a simply supported beam follows Frýba's series (undamped and damped)", "[engine][moving_force]") {
  Fixture fx;
  for (double zeta : {0.0, 0.02}) {
    for (double speed_parameter : {0.2, 0.6}) {  // α = v/(2 f₁ L); the dynamic amplification peaks near 0.6
      PassageInput in;
      in.bridge = test::simply_supported(fx.L, fx.EI, fx.mu, fx.L / 40, zeta);
      in.axles = {{0.0, fx.P}};
      in.speed_m_per_s = speed_parameter * 2 * fx.f1() * fx.L;
      in.solver.dt_s = 1.0 / (fx.f1() * 2000);
      in.outputs.sections_m = {fx.L / 2};
      const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
      const PassageResult r = run_moving_force_passage(m, in);
      const auto& h = r.history;
      double fe_peak = 0.0, ref_peak = 0.0, worst = 0.0;
      for (std::size_t row = 0; row < h.n_rows(); ++row) {
        const double t = h.values[row * h.columns.size()];
        const double w_fe = h.values[row * h.columns.size() + 1];
        const double w_ref =
            fryba_midspan(t, fx.P, in.speed_m_per_s, fx.L, fx.EI, fx.mu, m.rayleigh().alpha_per_s, m.rayleigh().beta_s, 199);
        fe_peak = std::max(fe_peak, std::abs(w_fe));
        ref_peak = std::max(ref_peak, std::abs(w_ref));
        worst = std::max(worst, std::abs(w_fe - w_ref));
      }
      INFO("zeta = " << zeta << ", alpha = " << speed_parameter);
      CHECK(fe_peak == Approx(ref_peak).epsilon(0.01));
      CHECK(worst < 0.01 * ref_peak);  // the whole history, not only the peak
      CHECK(r.sections[0].max_abs_displacement_m == Approx(fe_peak).epsilon(1e-12));
      // Dynamic amplification over the static PL³/48EI is above 1 and grows with α up to ≈ 0.6 (Frýba Fig 1.3).
      const double static_w = fx.P * fx.L * fx.L * fx.L / (48 * fx.EI);
      CHECK(ref_peak / static_w > 1.0);
      if (speed_parameter == 0.6 && zeta == 0.0) CHECK(ref_peak / static_w == Approx(1.7).margin(0.1));
    }
  }
}

TEST_CASE("Regularly spaced forces resonate at v = n₀·d", "[engine][moving_force][resonance]") {
  // N equal forces at spacing d excite the first mode at the frequency v/d: resonance at v = n₀·d/i (i = 1).
  Fixture fx;
  const double d = 18.0;
  const double v_res = fx.f1() * d;
  std::vector<Axle> axles;
  for (int k = 0; k < 12; ++k) axles.push_back({k * d, fx.P});
  double best_v = 0.0, best_a = 0.0, a_at_res = 0.0;
  for (double ratio = 0.80; ratio <= 1.2001; ratio += 0.02) {
    PassageInput in;
    in.bridge = test::simply_supported(fx.L, fx.EI, fx.mu, 0.5, 0.01);
    in.axles = axles;
    in.speed_m_per_s = ratio * v_res;
    in.solver.dt_s = 1.0 / (fx.f1() * 200);
    in.outputs.sections_m = {fx.L / 2};
    const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
    const PassageResult r = run_moving_force_passage(m, in, false);
    const double a = r.sections[0].max_abs_acceleration_ms2;
    if (a > best_a) best_a = a, best_v = in.speed_m_per_s;
    if (std::abs(ratio - 1.0) < 1e-9) a_at_res = a;
  }
  CHECK(best_v == Approx(v_res).epsilon(0.021));  // the scan's peak is at the resonant speed (±1 step)
  CHECK(a_at_res > 0.8 * best_a);
}
