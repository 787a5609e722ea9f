// The coupled train–track–bridge solver against independent solutions and limits.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>

#include "engine/coupled_passage.hpp"
#include "model_file/model_json.hpp"  // set_bossak
#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

// A 12 m bridge (EI 1.722e10 N·m², 15 575 kg/m, ζ 1 %) on the Zhai track with `track_m` of rail each side.
StructureModel short_bridge_on_track(double element_m, double track_m) {
  std::optional<TrackInput> track = track_preset("zhai2004");
  track->approach_m = track->after_m = track_m;
  return StructureModel::build(test::simply_supported(12.0, 1.722e10, 15575, element_m, 0.01), track);
}
// ICE 2's first three vehicles: the power car and two coaches.
TrainModel three_ice2_vehicles() {
  TrainInput ti = train_preset("ICE2");
  ti.vehicles.resize(3);
  return TrainModel::build(ti);
}

struct Beam {
  double L = 20.0, EI = 8e10, mu = 14000.0;
  double f1() const { return M_PI / (2 * L * L) * std::sqrt(EI / mu); }
};

// Independent modal solution of a sprung mass (body m_b on k, c) over a wheel m_w in rigid contact with a
// simply supported, undamped beam: φₙ = sin(nπx/L), modal mass μL/2. With z_w = Σ qₙφₙ(vt),
//   (μL/2) q̈ₙ + m_w φₙ Σ q̈ₘφₘ = −(μL/2)ωₙ² qₙ − φₙ [m_w (2v Σ q̇ₘφₘ' + v² Σ qₘφₘ'' + g) − f],
//   m_b z̈_b = −f − m_b g,  f = k (z_b − z_w) + c (ż_b − ż_w),
// integrated by classical RK4 at a step far below the FE model's; starts in static equilibrium at x = 0.
struct ModalResponse {
  double max_abs_midspan_w = 0.0, max_abs_body_a = 0.0;
};
ModalResponse modal_sprung_mass(const Beam& b, double mb, double mw, double k, double c, double v, int n_modes) {
  const int n = n_modes;
  const double ml = b.mu * b.L / 2, g = standard_gravity;
  Eigen::VectorXd w2(n);
  for (int i = 0; i < n; ++i) w2[i] = std::pow((i + 1) * M_PI / b.L, 4) * b.EI / b.mu;
  // state: q (n), q̇ (n), z_b, ż_b
  auto rhs = [&](double t, const Eigen::VectorXd& y, double* body_acc) {
    const double x = v * t;
    Eigen::VectorXd phi(n), dphi(n), ddphi(n);
    for (int i = 0; i < n; ++i) {
      const double a = (i + 1) * M_PI / b.L;
      phi[i] = std::sin(a * x);
      dphi[i] = a * std::cos(a * x);
      ddphi[i] = -a * a * std::sin(a * x);
    }
    const Eigen::VectorXd q = y.head(n), dq = y.segment(n, n);
    const double zb = y[2 * n], dzb = y[2 * n + 1];
    const double zw = phi.dot(q), dzw = phi.dot(dq) + v * dphi.dot(q);
    const double f = k * (zb - zw) + c * (dzb - dzw);
    const double extra = mw * (2 * v * dphi.dot(dq) + v * v * ddphi.dot(q) + g) - f;
    Eigen::MatrixXd Mq = ml * Eigen::MatrixXd::Identity(n, n) + mw * phi * phi.transpose();
    Eigen::VectorXd r = -ml * w2.cwiseProduct(q) - phi * extra;
    Eigen::VectorXd out(2 * n + 2);
    out.head(n) = dq;
    out.segment(n, n) = Mq.ldlt().solve(r);
    out[2 * n] = dzb;
    out[2 * n + 1] = (-f - mb * g) / mb;
    if (body_acc) *body_acc = out[2 * n + 1];
    return out;
  };
  Eigen::VectorXd y = Eigen::VectorXd::Zero(2 * n + 2);
  y[2 * n] = -mb * g / k;  // spring compressed by the body's weight, wheel on the support
  const double T = b.L / v, h = 2e-5;
  const int steps = static_cast<int>(std::ceil(T / h));
  const double dt = T / steps;
  ModalResponse out;
  for (int s = 0; s < steps; ++s) {
    const double t = s * dt;
    double acc = 0.0;
    const Eigen::VectorXd k1 = rhs(t, y, &acc);
    out.max_abs_body_a = std::max(out.max_abs_body_a, std::abs(acc));
    const Eigen::VectorXd k2 = rhs(t + dt / 2, y + dt / 2 * k1, nullptr);
    const Eigen::VectorXd k3 = rhs(t + dt / 2, y + dt / 2 * k2, nullptr);
    const Eigen::VectorXd k4 = rhs(t + dt, y + dt * k3, nullptr);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    double mid = 0.0;
    for (int i = 0; i < n; ++i) mid += y[i] * std::sin((i + 1) * M_PI / 2);
    out.max_abs_midspan_w = std::max(out.max_abs_midspan_w, std::abs(mid));
  }
  return out;
}

PassageResult fe_interaction(const Beam& b, const VehicleInput& v, double speed, double dt, double element_m) {
  const StructureModel s = StructureModel::build(test::simply_supported(b.L, b.EI, b.mu, element_m), std::nullopt);
  const TrainModel t = TrainModel::build({"t", "", {v}});
  InteractionInput in;
  in.speed_m_per_s = speed;
  in.solver.dt_s = dt;
  in.outputs.sections_m = {b.L / 2};
  return run_interaction_passage(s, t, in, false);
}

}  // namespace

TEST_CASE("A sprung mass crossing a simply supported beam matches an independent modal solution within 1 %",
          "[engine][interaction]") {
  const Beam b;
  const double mb = 20000, mw = 2000, k = 2e6, c = 2e4, v = 30.0;
  const ModalResponse ref = modal_sprung_mass(b, mb, mw, k, c, v, 12);
  const PassageResult fe = fe_interaction(b, test::sprung_mass(mb, mw, k, c), v, 2e-4, 0.5);
  // The FE passage runs until the wheel leaves the beam, as the modal solution does.
  CHECK(fe.sections[0].max_abs_displacement_m == Approx(ref.max_abs_midspan_w).epsilon(0.01));
  CHECK(fe.vehicles[0].max_abs_body_acceleration_ms2 == Approx(ref.max_abs_body_a).epsilon(0.01));
  CHECK_FALSE(fe.contact_loss.occurred);
  // Heavier interaction: a wheel mass of 10 t also matches (inertia, Coriolis and centripetal terms).
  const ModalResponse heavy = modal_sprung_mass(b, mb, 10000, k, c, 60.0, 12);
  const PassageResult fe_heavy = fe_interaction(b, test::sprung_mass(mb, 10000, k, c), 60.0, 1e-4, 0.5);
  CHECK(fe_heavy.sections[0].max_abs_displacement_m == Approx(heavy.max_abs_midspan_w).epsilon(0.01));
}

TEST_CASE("Interaction tends to the moving force as the suspension softens and the wheel mass vanishes",
          "[engine][interaction][limits]") {
  // A body on a very soft spring keeps its height: the contact force stays its weight, a moving force.
  const Beam b;
  const double mb = 20000, v = 40.0;
  const PassageResult soft = fe_interaction(b, test::sprung_mass(mb, 1e-3, 2e3, 0.0), v, 2e-4, 0.5);
  PassageInput mf;
  mf.bridge = test::simply_supported(b.L, b.EI, b.mu, 0.5);
  mf.axles = {{0.0, (mb + 1e-3) * standard_gravity}};
  mf.speed_m_per_s = v;
  mf.solver.dt_s = 2e-4;
  mf.outputs.sections_m = {b.L / 2};
  const StructureModel s = StructureModel::build(mf.bridge, std::nullopt);
  const PassageResult forces = run_moving_force_passage(s, mf, false);
  CHECK(soft.sections[0].max_abs_displacement_m == Approx(forces.sections[0].max_abs_displacement_m).epsilon(0.002));
}

TEST_CASE("Interaction tends to the moving mass as the suspension stiffens and the body mass vanishes",
          "[engine][interaction][limits]") {
  const Beam b;
  const double mw = 15000, v = 50.0;
  const ModalResponse moving_mass = modal_sprung_mass(b, 1e-6, mw, 1e3, 0.0, v, 12);  // body decoupled and weightless
  const PassageResult fe = fe_interaction(b, test::sprung_mass(1.0, mw, 1e6, 0.0), v, 1e-4, 0.5);
  CHECK(fe.sections[0].max_abs_displacement_m == Approx(moving_mass.max_abs_midspan_w).epsilon(0.01));
}

TEST_CASE("Undamped coupled Newmark conserves the energy of a slowly moving train on a bridge", "[engine][interaction][energy]") {
  // Average acceleration conserves the energy of a linear, undamped, time-invariant system. A sprung
  // mass creeping at 1 µm/s at mid-span (where the deflected beam is level, so the wheel does no work
  // moving along it) is that system: released with the beam's first mode as initial velocity, its total
  // energy (beam, body, wheel, spring, gravity) is constant over 3 s, about 30 beam periods.
  const Beam b;
  const StructureModel s = StructureModel::build(test::simply_supported(b.L, b.EI, b.mu, 0.5), std::nullopt);
  const double mb = 20000, mw = 2000, k = 2e6, g = standard_gravity;
  const TrainModel t = TrainModel::build({"t", "", {test::sprung_mass(mb, mw, k, 0.0)}});
  const ModalResult modes = compute_modes(s.stiffness(), s.mass(), 1);
  InteractionInput in;
  in.speed_m_per_s = 1e-6;
  in.start_x_m = 0.5 * b.L;
  in.duration_s = 3.0;
  in.solver = {1e-3, 0.25, 0.5, 0.0};
  in.outputs.sections_m = {b.L / 2};
  in.initial_structure_velocity = 50 * modes.shapes.col(0);  // ≈ 0.13 m/s at mid-span
  std::vector<double> energy;
  const int body = t.vehicles()[0].body_z;
  in.observer = [&](double time, const Eigen::VectorXd& us, const Eigen::VectorXd& vs, const Eigen::VectorXd& uv,
                    const Eigen::VectorXd& vv) {
    const DofCombination N = beam_field_at(s.bridge_beam(), in.start_x_m + in.speed_m_per_s * time, BeamField::displacement);
    const double zw = N.evaluate(us), dzw = N.evaluate(vs);
    energy.push_back(0.5 * vs.dot(s.mass() * vs) + 0.5 * us.dot(s.stiffness() * us) + 0.5 * mb * vv[body] * vv[body] +
                     0.5 * mw * dzw * dzw + 0.5 * k * std::pow(uv[body] - zw, 2) + g * (mb * uv[body] + mw * zw));
  };
  const PassageResult r = run_interaction_passage(s, t, in, false);
  REQUIRE(energy.size() == 3000u);
  double kinetic0 = 0.5 * in.initial_structure_velocity.dot(s.mass() * in.initial_structure_velocity);
  double drift = 0.0;
  for (double e : energy) drift = std::max(drift, std::abs(e - energy.front()));
  CHECK(drift < 1e-7 * kinetic0);
  CHECK(r.sections[0].max_abs_velocity_ms > 0.05);  // it did vibrate
}

TEST_CASE("A parked vehicle lowers the bridge frequency less than Frýba's concentrated mass (seed §4.1)",
          "[engine][interaction][modes][seed]") {
  // Seed §4.1: an 84 t locomotive at mid-span lowers the Skidträsk bridge's first frequency by 3.16 %,
  // where the concentrated-mass formula f = f₀/√(1 + 2M/(μL)) predicts 12.4 %: the suspension decouples
  // most of the body. Here the ICE 2 power car (80 t) plays the locomotive.
  const double L = 36.0, EI = 1.722e11, mu = 15575;
  const StructureModel s = StructureModel::build(test::simply_supported(L, EI, mu, 0.6), track_preset("zhai2004"));
  const TrainModel loco = TrainModel::build({"loco", "", {vehicle_preset("ICE2_power_car")}});
  const double centre = loco.wheels().back().offset_m / 2;  // leading wheel position that centres the car
  const ParkedModes bare = parked_train_modes(s, loco, -1000.0, 6);
  const ParkedModes parked = parked_train_modes(s, loco, L / 2 + centre, 12);
  REQUIRE(bare.first_bridge_mode >= 0);
  REQUIRE(parked.first_bridge_mode >= 0);
  const double f0 = bare.frequencies_hz[bare.first_bridge_mode];
  const double f = parked.frequencies_hz[parked.first_bridge_mode];
  const double f_fryba = f0 / std::sqrt(1 + 2 * loco.total_mass_kg() / (mu * L));
  CHECK(f < f0);
  CHECK(f > f_fryba);
  CHECK((f0 - f) / f0 < 0.5 * (f0 - f_fryba) / f0);
  CHECK(f0 == Approx(3.86).margin(0.01));
}

TEST_CASE("A rigidly suspended mass parked at mid-span gives Frýba's concentrated-mass frequency",
          "[engine][interaction][modes]") {
  const Beam b;
  const double M = 0.05 * b.mu * b.L;  // a light mass: Rayleigh's estimate is then accurate
  const StructureModel s = StructureModel::build(test::simply_supported(b.L, b.EI, b.mu, 0.25), std::nullopt);
  const TrainModel t = TrainModel::build({"t", "", {test::sprung_mass(M / 2, M / 2, 1e12, 0.0)}});
  const ParkedModes m = parked_train_modes(s, t, b.L / 2, 3);
  REQUIRE(m.first_bridge_mode == 0);
  CHECK(m.frequencies_hz[0] == Approx(b.f1() / std::sqrt(1 + 2 * M / (b.mu * b.L))).epsilon(0.002));
}

// [slow]: a speed sweep of whole ICE 2 passages, 76 s under the sanitizers (CI's "~[slow]" stage); the
// default build runs it, and `viaduct verify` checks the same peak in CI.
TEST_CASE("Seed §3: ICE 2 on the Skidträsk bridge resonates near 365 km/h, where moving forces overestimate interaction",
          "[engine][interaction][seed][slow]") {
  // Cantero et al. (2016) §3.2: "for the 36 m bridge traversed by the ICE 2 train, the resonant speed is
  // 365 km/h" (Figure 9), and the moving-load model gives larger deck accelerations than the interaction
  // model at resonance (§3.1). Coach pitch 26.4 m × n₀ 3.86 Hz = 367 km/h.
  PassageInput in;
  in.bridge = test::simply_supported(36.0, 1.722e11, 15575, 0.6, 0.005);
  in.track = track_preset("zhai2004");
  in.solver.dt_s = 5e-4;
  in.outputs.sections_m = {18.0};
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel ice2 = TrainModel::build(train_preset("ICE2"));
  in.axles = ice2.static_axle_loads();
  double best_kmh = 0.0, best_a = 0.0;
  for (double kmh = 330; kmh <= 400; kmh += 5) {
    in.speed_m_per_s = kmh / 3.6;
    const double a = run_moving_force_passage(s, in, false).sections[0].max_abs_acceleration_ms2;
    if (a > best_a) best_a = a, best_kmh = kmh;
  }
  CHECK(best_kmh >= 355);
  CHECK(best_kmh <= 375);

  InteractionInput vbi;
  vbi.speed_m_per_s = best_kmh / 3.6;
  vbi.solver = {0.2 * 0.2 / vbi.speed_m_per_s, 0.2525, 0.505, 0.0};  // 5 steps per 0.2 m rail element
  vbi.outputs.sections_m = {18.0};
  const PassageResult r = run_interaction_passage(s, ice2, vbi, false);
  CHECK(r.sections[0].max_abs_acceleration_ms2 < best_a);
  CHECK(r.sections[0].max_abs_acceleration_ms2 > 0.3 * best_a);  // the same order: a reduction, not a different case
  CHECK_FALSE(r.contact_loss.occurred);
}

TEST_CASE("Entering the track from the rigid ground leaves the vehicle almost undisturbed", "[engine][interaction]") {
  // Wheels come onto the model at its clamped, stiffened rail end (docs/interaction.md). Over a bridge
  // made 1000 times stiffer, nothing else excites the car: its body acceleration must stay far below the
  // comfort limits of EN 1990 A2.4.4.3 (1.0 m/s² "very good"), and the contact forces reported (outside
  // the end transitions) within ±15 % of their static values (the sleeper-passing modulation of a
  // discretely supported rail remains, ±2 % here).
  const StructureModel s = StructureModel::build(test::simply_supported(36.0, 1.722e14, 15575, 0.6), track_preset("zhai2004"));
  const TrainModel coach = TrainModel::build({"coach", "", {vehicle_preset("ICE2_coach")}});
  InteractionInput in;
  in.speed_m_per_s = 300 / 3.6;
  in.solver = {4.5e-4, 0.2525, 0.505, 0.0};  // 5.3 steps per 0.2 m rail element at 300 km/h
  in.outputs.sections_m = {18.0};
  const PassageResult r = run_interaction_passage(s, coach, in, false);
  CHECK(r.vehicles[0].max_abs_body_acceleration_ms2 < 0.05);
  const double q0 = coach.wheels()[0].static_load_N;
  CHECK(r.vehicles[0].min_contact_force_N > 0.85 * q0);
  CHECK(r.vehicles[0].max_contact_force_N < 1.15 * q0);
}

TEST_CASE("The constant-factor Woodbury solver equals rebuilding and factorising the whole coupled system every step",
          "[engine][interaction][solver]") {
  // Two formulations of the same step: the production solver (vehicles condensed, A₀ factorised once, the
  // wheels' rank-r term by Woodbury with inverse entries from elimination-tree paths) against assembling
  // [A_SS A_SV; A_VS A_VV] from triplets and solving it with KLU (analysis and factorisation) every step.
  // Three ICE 2 vehicles (power car, Jacobs-free coaches) enter, cross and leave a short bridge on an
  // irregular track, so wheels come on and off the model and change elements throughout.
  const StructureModel s = short_bridge_on_track(0.6, 6.0);
  const TrainModel t = three_ice2_vehicles();
  for (const bool bossak : {false, true}) {
    INFO((bossak ? "Bossak rho_inf 0.9" : "Newmark gamma 0.505"));
    InteractionInput fast;
    fast.speed_m_per_s = 250 / 3.6;
    fast.solver = {0.2 * 0.2 / fast.speed_m_per_s, 0.2525, 0.505, 0.0};  // 5 steps per rail element
    if (bossak) set_bossak(fast.solver, 0.9);
    fast.outputs.sections_m = {6.0};
    fast.irregularity =
        IrregularityProfile::sample([](double xm) { return 1e-3 * std::sin(1.4 * xm) * std::sin(0.1 * xm); }, -80.0, 120.0, 0.1);
    fast.duration_s = 1.2;
    std::vector<Eigen::VectorXd> u_fast, u_ref;
    fast.observer = [&](double, const Eigen::VectorXd& us, const Eigen::VectorXd&, const Eigen::VectorXd& uv,
                        const Eigen::VectorXd&) {
      Eigen::VectorXd both(us.size() + uv.size());
      both << us, uv;
      u_fast.push_back(both);
    };
    InteractionInput reference = fast;
    reference.reference_rebuild_every_step = true;
    reference.observer = [&](double, const Eigen::VectorXd& us, const Eigen::VectorXd&, const Eigen::VectorXd& uv,
                             const Eigen::VectorXd&) {
      Eigen::VectorXd both(us.size() + uv.size());
      both << us, uv;
      u_ref.push_back(both);
    };
    const PassageResult a = run_interaction_passage(s, t, fast, false);
    const PassageResult b = run_interaction_passage(s, t, reference, false);
    REQUIRE(u_fast.size() == u_ref.size());
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < u_fast.size(); ++k) {
      worst = std::max(worst, (u_fast[k] - u_ref[k]).lpNorm<Eigen::Infinity>());
      scale = std::max(scale, u_ref[k].lpNorm<Eigen::Infinity>());
    }
    CHECK(scale > 1e-4);  // the train did load the model
    CHECK(worst < 1e-9 * scale);
    CHECK(a.sections[0].max_abs_acceleration_ms2 == Approx(b.sections[0].max_abs_acceleration_ms2).epsilon(1e-8));
    CHECK(a.vehicles[1].max_contact_force_N == Approx(b.vehicles[1].max_contact_force_N).epsilon(1e-8));
  }
}

TEST_CASE("Bossak's wheel inertia: the second-order default converges to the Newmark solution on an irregular rail",
          "[engine][interaction][solver]") {
  // The Bossak step balances each wheel's inertia at (1 − α_m) z̈_{n+1} + α_m z̈_n, with terms of its own
  // (N·ü_n, the Coriolis and r'' parts, the wheel's z̈_n) that plain Newmark does not have. Three ICE 2
  // vehicles over a short bridge on a rail with 2 m and 7 m waves (wheel accelerations of several m/s²):
  // Bossak at 10 steps per rail element against Newmark γ = 0.505 at 20 (both converge to the same
  // solution; a wrong α_m term shifts the wheels' inertia by 5 % of its dynamic part).
  const StructureModel s = short_bridge_on_track(0.3, 12.0);
  const TrainModel t = three_ice2_vehicles();
  auto run = [&](double nu, bool bossak) {
    InteractionInput x;
    x.speed_m_per_s = 250 / 3.6;
    x.solver = {nu * 0.2 / x.speed_m_per_s, 0.2525, 0.505, 0.0};
    if (bossak) set_bossak(x.solver, 0.9);
    x.outputs.sections_m = {6.0};
    x.irregularity = IrregularityProfile::sample(
        [](double xm) { return 1e-4 * std::sin(2 * M_PI * xm / 2.0) + 5e-4 * std::sin(2 * M_PI * xm / 7.0); }, -80.0, 120.0,
        0.02);
    return run_interaction_passage(s, t, x, false);
  };
  const PassageResult b = run(0.1, true), n = run(0.05, false);
  for (std::size_t k = 0; k < b.vehicles.size(); ++k) {
    INFO("vehicle " << k);
    double q0 = 0.0;
    for (const Wheel& w : t.wheels())
      if (w.vehicle == static_cast<int>(k)) q0 = std::max(q0, w.static_load_N);
    CHECK(b.vehicles[k].max_contact_force_N - q0 > 0.05 * q0);  // a dynamic contact
    CHECK(b.vehicles[k].max_contact_force_N == Approx(n.vehicles[k].max_contact_force_N).epsilon(0.003));
    // The leading vehicle's minimum is set by its entry into the measured zone (it moves by 5 % at ν = 0.025).
    if (k > 0) CHECK(b.vehicles[k].min_contact_force_N == Approx(n.vehicles[k].min_contact_force_N).epsilon(0.005));
  }
  CHECK(b.sections[0].max_abs_displacement_m == Approx(n.sections[0].max_abs_displacement_m).epsilon(0.003));
}
