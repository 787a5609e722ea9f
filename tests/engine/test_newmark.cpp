// Newmark average acceleration: second-order accuracy and exact energy conservation without damping.
#include <catch2/catch.hpp>
#include <cmath>

#include "model_file/model_json.hpp"
#include "engine/newmark.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {
Eigen::SparseMatrix<double> scalar(double v) {
  Eigen::SparseMatrix<double> m(1, 1);
  m.insert(0, 0) = v;
  m.makeCompressed();
  return m;
}

// Error at t = 1 s of the free vibration u = cos ωt of a unit-mass oscillator.
double oscillator_error(double dt, double beta, double gamma, double alpha_m = 0.0, double alpha_f = 0.0) {
  const double omega = 2 * M_PI * 2.2;  // t = 1 s is not at an extremum of cos ωt
  const auto M = scalar(1.0), C = scalar(0.0), K = scalar(omega * omega);
  NewmarkIntegrator integ(M, C, K, {dt, beta, gamma, alpha_m, alpha_f});
  Eigen::VectorXd u0(1), zero = Eigen::VectorXd::Zero(1);
  u0 << 1.0;
  integ.initialise(u0, zero, zero);
  const int n = static_cast<int>(std::lround(1.0 / dt));
  for (int i = 0; i < n; ++i) integ.step(zero);
  return std::abs(integ.displacement()[0] - std::cos(omega * integ.time()));
}
}  // namespace

TEST_CASE("Newmark average acceleration is second-order accurate", "[engine][integrator]") {
  const double e1 = oscillator_error(2e-3, 0.25, 0.5), e2 = oscillator_error(1e-3, 0.25, 0.5),
               e3 = oscillator_error(5e-4, 0.25, 0.5);
  CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.05));
  CHECK(std::log2(e2 / e3) == Approx(2.0).margin(0.05));
  // Linear acceleration (β = 1/6) is second order too; γ > 1/2 adds numerical damping and drops to first.
  CHECK(std::log2(oscillator_error(2e-3, 1.0 / 6, 0.5) / oscillator_error(1e-3, 1.0 / 6, 0.5)) == Approx(2.0).margin(0.05));
  CHECK(std::log2(oscillator_error(2e-4, 0.3025, 0.6) / oscillator_error(1e-4, 0.3025, 0.6)) == Approx(1.0).margin(0.1));
}

TEST_CASE("Newmark average acceleration conserves the energy of an undamped beam", "[engine][integrator]") {
  const double L = 20.0, EI = 5e10, mu = 12000;
  const StructureModel m = StructureModel::build(test::simply_supported(L, EI, mu, 0.5), std::nullopt);
  // Start from the static shape under an off-centre point load: excites many modes.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
  add_axle_loads(m, {{0.0, 1e6}}, 0.3 * L, f);
  const Eigen::VectorXd u0 = static_displacement(m, f);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.n_dofs());
  NewmarkIntegrator integ(m.mass(), m.damping(), m.stiffness(), {1e-3, 0.25, 0.5});
  integ.initialise(u0, zero, zero);
  auto energy = [&] {
    const auto& u = integ.displacement();
    const auto& v = integ.velocity();
    return 0.5 * u.dot(m.stiffness() * u) + 0.5 * v.dot(m.mass() * v);
  };
  const double E0 = energy();
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    integ.step(zero);
    worst = std::max(worst, std::abs(energy() - E0) / E0);
  }
  CHECK(worst < 1e-9);
  CHECK(integ.velocity().norm() > 0);  // it did move
}

TEST_CASE("The (u, w1, w2) recurrence is the textbook Newmark update, and recovers velocity and acceleration",
          "[engine][integrator]") {
  // Bathe's form: ü' = c0 (u' − u) − c2 u̇ − c3 ü, u̇' = u̇ + c6 ü + c7 ü', w₁ = c0 u + c2 u̇ + c3 ü,
  // w₂ = c1 u + c4 u̇ + c5 ü — against the eight constants of NewmarkRecurrence, for several schemes.
  const double schemes[][2] = {{0.25, 0.5}, {1.0 / 6, 0.5}, {0.2525, 0.505}, {0.3025, 0.6}, {0.6, 0.9}};
  for (const auto& [beta, gamma] : schemes) {
    const double dt = 7e-4;
    const NewmarkRecurrence r(dt, beta, gamma);
    const double u = 1.3e-3, v = -0.042, a = 0.87, u_next = 1.1e-3;
    const double w1 = r.w1(u, v, a), w2 = r.w2(u, v, a);
    // Recovery: relative to the size of w₁ (c0 u dominates it), the round trip loses a few digits only.
    CHECK(r.velocity(u, w1, w2) == Approx(v).epsilon(1e-9));
    CHECK(r.acceleration(u, w1, w2) == Approx(a).epsilon(1e-7));
    const double a_next = r.c0 * (u_next - u) - r.c2 * v - r.c3 * a;
    const double v_next = v + r.c6 * a + r.c7 * a_next;
    const double w1_next = r.k[0] * u_next + r.k[1] * u + r.k[2] * w1 + r.k[3] * w2;
    const double w2_next = r.k[4] * u_next + r.k[5] * u + r.k[6] * w1 + r.k[7] * w2;
    CHECK(w1_next == Approx(r.w1(u_next, v_next, a_next)).epsilon(1e-10));
    CHECK(w2_next == Approx(r.w2(u_next, v_next, a_next)).epsilon(1e-10));
    CHECK(r.velocity(u_next, w1_next, w2_next) == Approx(v_next).epsilon(1e-8));
    CHECK(r.acceleration(u_next, w1_next, w2_next) == Approx(a_next).epsilon(1e-6));
  }
  // The trapezoidal rule needs no old displacement: w₂' = 2 c1 u' − w₂, w₁' = 16/dt² u' − c2 w₂ − w₁.
  const NewmarkRecurrence t(1e-3, 0.25, 0.5);
  CHECK(std::abs(t.k[1]) < 1e-6 * t.k[0]);
  CHECK(t.k[0] == Approx(16e6));
  CHECK(t.k[3] == Approx(-t.c2));
  // β = γ − ½ leaves (u̇, ü) undetermined by (u, w₁, w₂): refused.
  CHECK_THROWS_AS(NewmarkRecurrence(1e-3, 0.5, 1.0), std::invalid_argument);
}

namespace {
// The Wood–Bossak–Zienkiewicz α-method's parameters for a spectral radius ρ∞ (Wood, Bossak & Zienkiewicz
// 1980): α_m = (ρ∞ − 1)/(ρ∞ + 1), γ = ½ − α_m, β = (1 − α_m)²/4.
struct Bossak {
  double alpha_m, gamma, beta;
  explicit Bossak(double rho)
      : alpha_m((rho - 1) / (rho + 1)), gamma(0.5 - alpha_m), beta(0.25 * (1 - alpha_m) * (1 - alpha_m)) {}
};
}  // namespace

TEST_CASE("Bossak: the integrator is the textbook Wood-Bossak-Zienkiewicz update, second order, with spectral radius rho_inf",
          "[engine][integrator]") {
  // Textbook form on (u, u̇, ü): (1 − α_m) m ü' + α_m m ü + c u̇' + k u' = f', with Newmark's u', u̇'.
  const double m = 2.0, c = 0.3, k = 900.0, dt = 4e-3;
  for (const double rho : {0.9, 0.8, 0.5}) {
    const Bossak b(rho);
    const auto M = scalar(m), C = scalar(c), K = scalar(k);  // the integrator keeps references
    NewmarkIntegrator integ(M, C, K, {dt, b.beta, b.gamma, b.alpha_m});
    Eigen::VectorXd u0(1), v0(1), f(1);
    u0 << 1e-3;
    v0 << -0.05;
    f << 0.0;
    integ.initialise(u0, v0, f);
    double u = u0[0], v = v0[0], a = (0.0 - c * v - k * u) / m;
    for (int n = 1; n <= 400; ++n) {
      const double t = n * dt, load = 0.7 * std::sin(31.0 * t);
      const double up = u + dt * v + dt * dt * (0.5 - b.beta) * a, vp = v + dt * (1 - b.gamma) * a;
      const double a1 =
          (load - b.alpha_m * m * a - c * vp - k * up) / ((1 - b.alpha_m) * m + b.gamma * dt * c + b.beta * dt * dt * k);
      u = up + b.beta * dt * dt * a1;
      v = vp + b.gamma * dt * a1;
      a = a1;
      f << load;
      integ.step(f);
    }
    INFO("rho_inf " << rho);
    CHECK(integ.displacement()[0] == Approx(u).epsilon(1e-9));
    CHECK(integ.velocity()[0] == Approx(v).epsilon(1e-7));
    CHECK(integ.acceleration()[0] == Approx(a).epsilon(1e-6));
    // Second order: the free-vibration error falls 4-fold when dt halves (Newmark γ = 0.6 above: 2-fold).
    CHECK(std::log2(oscillator_error(2e-3, b.beta, b.gamma, b.alpha_m) / oscillator_error(1e-3, b.beta, b.gamma, b.alpha_m)) ==
          Approx(2.0).margin(0.1));
    // ω dt → ∞: each step multiplies the amplitude by ρ∞ (the double root of the amplification matrix).
    const auto M1 = scalar(1.0), C0 = scalar(0.0), K1 = scalar(1e10);
    NewmarkIntegrator stiff(M1, C0, K1, {1e-2, b.beta, b.gamma, b.alpha_m});  // ω dt = 1000
    Eigen::VectorXd one(1), zero = Eigen::VectorXd::Zero(1);
    one << 1.0;
    stiff.initialise(one, zero, zero);
    for (int n = 0; n < 300; ++n) stiff.step(zero);
    const double u300 = std::abs(stiff.displacement()[0]);
    for (int n = 0; n < 100; ++n) stiff.step(zero);
    CHECK(std::pow(std::abs(stiff.displacement()[0]) / u300, 1.0 / 100) == Approx(rho).epsilon(0.01));
  }
  // α_m = 0 is plain Newmark: the same constants bit for bit.
  const NewmarkRecurrence plain(1e-3, 0.2525, 0.505), zero_alpha(1e-3, 0.2525, 0.505, 0.0);
  for (int i = 0; i < 8; ++i) CHECK(plain.k[i] == zero_alpha.k[i]);
  CHECK(plain.m0 == plain.c0);
  CHECK_THROWS_AS(NewmarkRecurrence(1e-3, 0.25, 0.5, 0.1), std::invalid_argument);  // α_m > α_f = 0: unstable
}

TEST_CASE("HHT-alpha and generalised-alpha: the textbook Chung-Hulbert update, second order, spectral radius rho_inf",
          "[engine][integrator]") {
  // Chung & Hulbert 1993 (J. Appl. Mech. 60: 371–375) on (u, u̇, ü), written out independently of the
  // recurrence: m ü_{n+1−α_m} + c u̇_{n+1−α_f} + k u_{n+1−α_f} = f_{n+1−α_f}, x_{n+1−α} = (1 − α) x_{n+1} + α x_n,
  // with Newmark's u', u̇'. Their parameters for ρ∞ (Eqs. 17, 20, 25): generalised-α α_m = (2ρ∞ − 1)/(ρ∞ + 1),
  // α_f = ρ∞/(ρ∞ + 1); HHT-α (their Table 1) α_m = 0, α_f = (1 − ρ∞)/(1 + ρ∞); γ = ½ − α_m + α_f,
  // β = (1 − α_m + α_f)²/4 — set_scheme's.
  const double m = 2.0, c = 0.3, k = 900.0, dt = 4e-3;
  for (const TimeScheme family : {TimeScheme::hht, TimeScheme::generalised_alpha})
    for (const double rho : {family == TimeScheme::hht ? 1.0 : max_generalised_alpha_rho_infinity, 0.9, 0.7, 0.5}) {
      SolverSettings st;
      st.dt_s = dt;
      set_scheme(st, family, rho);
      const double am = st.alpha_m(), af = st.alpha_f(), beta = st.newmark_beta, gamma = st.newmark_gamma;
      INFO(scheme_name(family) << " rho_inf " << rho << " alpha_m " << am << " alpha_f " << af);
      if (family == TimeScheme::hht) {
        CHECK(am == 0.0);
        CHECK(af == Approx((1 - rho) / (1 + rho)));
      } else {
        CHECK(am == Approx((2 * rho - 1) / (rho + 1)));
        CHECK(af == Approx(rho / (rho + 1)));
      }
      CHECK(gamma == Approx(0.5 - am + af));
      const auto M = scalar(m), C = scalar(c), K = scalar(k);
      NewmarkIntegrator integ(M, C, K, st.scheme());
      Eigen::VectorXd u0(1), v0(1), f(1);
      u0 << 1e-3;
      v0 << -0.05;
      f << 0.2;  // a load at t = 0 too: the α_f point weighs the last step's load
      integ.initialise(u0, v0, f);
      double u = u0[0], v = v0[0], a = (0.2 - c * v - k * u) / m, load_old = 0.2;
      for (int n = 1; n <= 400; ++n) {
        const double t = n * dt, load = 0.2 + 0.7 * std::sin(31.0 * t);
        const double up = u + dt * v + dt * dt * (0.5 - beta) * a, vp = v + dt * (1 - gamma) * a;
        // (1 − α_m) m ü' + α_m m ü + c [(1 − α_f)(vp + γ dt ü') + α_f u̇] + k [(1 − α_f)(up + β dt² ü') + α_f u] = f_α
        const double a1 =
            ((1 - af) * load + af * load_old - am * m * a - c * ((1 - af) * vp + af * v) - k * ((1 - af) * up + af * u)) /
            ((1 - am) * m + (1 - af) * (gamma * dt * c + beta * dt * dt * k));
        u = up + beta * dt * dt * a1;
        v = vp + gamma * dt * a1;
        a = a1;
        load_old = load;
        f << load;
        integ.step(f);
      }
      CHECK(integ.displacement()[0] == Approx(u).epsilon(1e-9));
      CHECK(integ.velocity()[0] == Approx(v).epsilon(1e-7));
      CHECK(integ.acceleration()[0] == Approx(a).epsilon(1e-6));
      // Second order for every ρ∞ (Chung & Hulbert's γ): the error falls 4-fold when dt halves.
      CHECK(std::log2(oscillator_error(2e-3, beta, gamma, am, af) / oscillator_error(1e-3, beta, gamma, am, af)) ==
            Approx(2.0).margin(0.1));
      // ω dt → ∞: the amplitude falls by ρ∞ a step (ρ∞ = 1: none — the trapezoidal limit).
      const auto M1 = scalar(1.0), C0 = scalar(0.0), K1 = scalar(1e10);
      SolverSettings coarse = st;
      coarse.dt_s = 1e-2;  // ω dt = 1000
      NewmarkIntegrator stiff(M1, C0, K1, coarse.scheme());
      Eigen::VectorXd one(1), zero = Eigen::VectorXd::Zero(1);
      one << 1.0;
      stiff.initialise(one, zero, zero);
      double peak[2] = {0.0, 0.0};  // |u| over steps 200–299 and 300–399 (ρ∞ = 1 oscillates undamped)
      for (int n = 0; n < 400; ++n) {
        stiff.step(zero);
        if (n >= 200) peak[n / 300] = std::max(peak[n / 300], std::abs(stiff.displacement()[0]));
      }
      CHECK(std::pow(peak[1] / peak[0], 1.0 / 100) == Approx(rho).epsilon(0.02));
    }
  // The family's stability bounds (Chung & Hulbert: α_m ≤ α_f ≤ ½) are the recurrence's.
  CHECK_THROWS_AS(NewmarkRecurrence(1e-3, 0.3, 0.6, 0.0, 0.6), std::invalid_argument);
  CHECK_THROWS_AS(NewmarkRecurrence(1e-3, 0.3, 0.6, 0.3, 0.2), std::invalid_argument);
  // α_f = 0 keeps the Bossak constants bit for bit.
  const NewmarkRecurrence b(1e-3, 0.277, 0.5526, -1.0 / 19), b0(1e-3, 0.277, 0.5526, -1.0 / 19, 0.0);
  for (int i = 0; i < 8; ++i) CHECK(b.k[i] == b0.k[i]);
}

TEST_CASE("HHT-alpha and generalised-alpha moving-force passages converge to the Newmark solution as dt falls",
          "[engine][integrator][passage]") {
  // A bare 20 m span (n0 ≈ 4.9 Hz, ζ 1 %) under four 170 kN axles at 250 km/h. The α_f schemes balance
  // the axle loads at the α_f point (the last step's positions weigh α_f): a load taken at t_{n+1} instead
  // would leave an O(dt) error, where these fall as dt² with Newmark's.
  const StructureModel s = StructureModel::build(test::simply_supported(20.0, 2e10, 15000, 0.5, 0.01), std::nullopt);
  auto passage = [&](TimeScheme family, double dt) {
    PassageInput in;
    in.axles = {{0.0, 170e3}, {3.0, 170e3}, {17.0, 170e3}, {20.0, 170e3}};
    in.speed_m_per_s = 250 / 3.6;
    in.solver.dt_s = dt;
    if (family != TimeScheme::newmark) set_scheme(in.solver, family, 0.8);
    in.outputs.sections_m = {10.0};
    return run_moving_force_passage(s, in, true);
  };
  auto run = [&](TimeScheme family, double dt) { return passage(family, dt).sections[0]; };
  // The mid-span displacement at t = 0.2 s (the third axle on the span): a load taken a fraction α_f of
  // a step late shifts the response by α_f dt, which the peaks do not see but a time history does.
  auto at_02s = [&](TimeScheme family, double dt) {
    const PassageResult r = passage(family, dt);
    const std::size_t width = r.history.columns.size(), row = static_cast<std::size_t>(std::lround(0.2 / dt));
    REQUIRE(r.history.columns[1] == "w_m@x=10");
    REQUIRE(r.history.values[row * width] == Approx(0.2).margin(1e-12));
    return r.history.values[row * width + 1];
  };
  const auto reference = run(TimeScheme::newmark, 1.25e-4);
  const double w_ref = at_02s(TimeScheme::newmark, 1.25e-4);
  for (const TimeScheme family : {TimeScheme::hht, TimeScheme::generalised_alpha}) {
    INFO(scheme_name(family));
    const double e1 = std::abs(at_02s(family, 1e-3) / w_ref - 1), e2 = std::abs(at_02s(family, 5e-4) / w_ref - 1);
    CAPTURE(e1, e2);
    CHECK(e1 / e2 > 3.0);
  }
  for (const TimeScheme family : {TimeScheme::hht, TimeScheme::generalised_alpha}) {
    INFO(scheme_name(family));
    double error[3], acc_error[3];
    for (int i = 0; i < 3; ++i) {
      const auto r = run(family, 2e-3 / (1 << i));
      error[i] = std::abs(r.max_abs_displacement_m / reference.max_abs_displacement_m - 1);
      acc_error[i] = std::abs(r.max_abs_acceleration_ms2 / reference.max_abs_acceleration_ms2 - 1);
      CAPTURE(i, r.max_abs_displacement_m, r.max_abs_acceleration_ms2, reference.max_abs_acceleration_ms2);
    }
    CHECK(error[2] < 1e-4);
    CHECK(error[2] < error[0]);
    // The peak acceleration (2.19 m/s²) converges at second order: 4.2–4.9 %, 0.9–1.2 %, 0.3 % (measured).
    CHECK(acc_error[2] < 0.005);
    CHECK(acc_error[0] / acc_error[1] > 3.0);
    CHECK(acc_error[1] / acc_error[2] > 3.0);
  }
}
