// The coupled passage's energy balance (engine/energy_balance.hpp), its guard, and the step and scheme
// check that refuses what the balance shows to be unstable or under-resolved (docs/interaction.md).
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/coupled_passage.hpp"
#include "engine/divergence.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/modes.hpp"
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

// Two ICE 2 cars (power car and coach) over a 20 m, 1 % damped bridge on the Zhai track.
struct TwoCars {
  StructureModel structure =
      StructureModel::build(test::simply_supported(20.0, 3e10, 12000, 0.5, 0.01), track_preset("zhai2004"));
  TrainModel train = [] {
    TrainInput ti = train_preset("ICE2");
    ti.vehicles.resize(2);
    return TrainModel::build(ti);
  }();
};

}  // namespace

TEST_CASE("The solver's energy balance closes exactly for the textbook scheme on a time-invariant coupled system",
          "[engine][interaction][energy]") {
  // A sprung mass creeping at mid-span (the deflected beam is level there: the contact does no work) is a
  // linear time-invariant system; for it the average-acceleration rule satisfies the discrete balance
  // exactly, with the dashpots and the Rayleigh damping dissipating (Δuᵀ C Δu / dt with Δu = dt·ū).
  const double L = 20.0, EI = 8e10, mu = 14000.0;
  for (const double zeta : {0.0, 0.02}) {
    const StructureModel s = StructureModel::build(test::simply_supported(L, EI, mu, 0.5, zeta), std::nullopt);
    const TrainModel t = TrainModel::build({"t", "", {test::sprung_mass(20000, 2000, 2e6, zeta > 0 ? 4e4 : 0.0)}});
    const ModalResult modes = compute_modes(s.stiffness(), s.mass(), 1);
    InteractionInput in;
    in.speed_m_per_s = 1e-6;
    in.start_x_m = 0.5 * L;
    in.duration_s = 2.0;
    in.solver = {1e-3, 0.25, 0.5, 0.0};
    in.outputs.sections_m = {L / 2};
    in.initial_structure_velocity = 50 * modes.shapes.col(0);
    const PassageResult r = run_interaction_passage(s, t, in, false);
    const EnergyBalance& e = r.energy;
    REQUIRE(e.computed);
    INFO("zeta " << zeta << ": kinetic " << e.kinetic_J << ", strain " << e.strain_J << ", dissipated " << e.dissipated_J
                 << ", numerical " << e.numerical_J);
    const double kinetic0 = 0.5 * in.initial_structure_velocity.dot(s.mass() * in.initial_structure_velocity);
    CHECK(std::abs(e.numerical_J) < 1e-8 * kinetic0);
    if (zeta > 0) CHECK(e.dissipated_J > 0.5 * kinetic0);    // most of the initial energy is damped out in 2 s
    else CHECK(std::abs(e.dissipated_J) < 1e-8 * kinetic0);  // energy conserved: nothing left for damping
  }
}

TEST_CASE("With no damping anywhere, the balance of a moving passage finds no dissipation", "[engine][interaction][energy]") {
  // A sprung mass crossing an undamped beam at 30 m/s with the textbook scheme: the moving contact does
  // work and its discretisation adds some (numerical ≠ 0), but with no dashpot and no Rayleigh damping the
  // balance input − Δkinetic − Δstrain − numerical must leave nothing: the per-wheel imbalance e
  // (engine/energy_balance.hpp) has to be exactly what the structure's and vehicle's exact trapezoidal
  // identities do not account for.
  const double L = 20.0;
  const StructureModel s = StructureModel::build(test::simply_supported(L, 8e10, 14000, 0.5, 0.0), std::nullopt);
  for (const double wheel_kg : {2000.0, 10000.0}) {
    const TrainModel t = TrainModel::build({"t", "", {test::sprung_mass(20000, wheel_kg, 2e6, 0.0)}});
    InteractionInput in;
    in.speed_m_per_s = 30.0;
    in.solver = {2e-4, 0.25, 0.5, 0.2};
    in.outputs.sections_m = {L / 2};
    const EnergyBalance e = run_interaction_passage(s, t, in, false).energy;
    INFO("wheel " << wheel_kg << " kg: input " << e.input_J << ", kinetic " << e.kinetic_J << ", strain " << e.strain_J
                  << ", dissipated " << e.dissipated_J << ", numerical " << e.numerical_J);
    CHECK(std::abs(e.input_J) > 1.0);
    CHECK(std::abs(e.numerical_J) > 1e-9 * e.scale_J);   // the moving contact is not exact …
    CHECK(std::abs(e.dissipated_J) < 1e-9 * e.scale_J);  // … and all of the rest is accounted for
  }
}

TEST_CASE("A resolved passage's balance closes, and Newmark with gamma > 1/2 and Bossak only dissipate",
          "[engine][interaction][energy]") {
  // An ICE 2 power car and coach at 300 km/h over a 20 m bridge on the Zhai track, 5 steps per rail
  // element: the energy the moving contact and gravity put in ends in the dashpots, the Rayleigh damping
  // and the final state; what the scheme takes is a small positive remainder, and it shrinks with dt.
  const TwoCars m;
  const StructureModel& s = m.structure;
  const TrainModel& t = m.train;
  const double v = 300 / 3.6, h = 0.2;
  for (const bool bossak : {false, true}) {
    double previous = 0.0;
    for (const double nu : {0.2, 0.1}) {
      InteractionInput in;
      in.speed_m_per_s = v;
      in.solver = {nu * h / v, 0.2525, 0.505, 0.2};
      if (bossak) set_bossak(in.solver, 0.9);
      in.outputs.sections_m = {10.0};
      const EnergyBalance e = run_interaction_passage(s, t, in, false).energy;
      INFO(std::string(bossak ? "Bossak" : "Newmark")
           << " nu " << nu << ": input " << e.input_J << ", dissipated " << e.dissipated_J << ", numerical " << e.numerical_J);
      CHECK(e.input_J > 0);
      CHECK(e.dissipated_J > 0.5 * e.input_J);
      CHECK(e.numerical_J > -1e-4 * e.scale_J);  // never created beyond rounding
      CHECK(e.relative_error < 3e-3);
      CHECK(e.max_created_J < 1e-3 * e.scale_J);
      if (nu < 0.2) CHECK(std::abs(e.numerical_J) < std::abs(previous));
      previous = e.numerical_J;
    }
  }
}

TEST_CASE("Input checks refuse the average-acceleration rule and an under-resolved step for interaction, unless forced",
          "[engine][interaction][input]") {
  SolverSettings s;
  s.dt_s = 1e-3;
  s.newmark_gamma = 0.5;
  s.newmark_beta = 0.25;
  const double v = 300 / 3.6;
  auto pointer_of = [&](const SolverSettings& x, double h) -> std::string {
    try {
      check_interaction_scheme(x, h, v, "/solver");
    } catch (const InputError& e) {
      return e.pointer();
    }
    return "";
  };
  CHECK(pointer_of(s, 0.2) == "/solver/newmark_gamma");
  s.newmark_gamma = 0.505;
  s.newmark_beta = 0.2525;
  CHECK(pointer_of(s, 0.2) == "/solver/dt_s");  // 2.4 steps per element
  s.dt_s = 0.2 * 0.2 / v;
  CHECK(pointer_of(s, 0.2) == "");  // exactly 5 steps per element
  s.dt_s *= 1.01;
  CHECK(pointer_of(s, 0.2) == "/solver/dt_s");
  s.force = true;
  CHECK(pointer_of(s, 0.2) == "");
  // Bossak: ρ∞ from 0.8 to 0.9 (measured, docs/interaction.md), the same step rule.
  SolverSettings b;
  b.dt_s = 0.2 * 0.2 / v;
  set_bossak(b, 0.9);
  CHECK(pointer_of(b, 0.2) == "");
  set_bossak(b, 0.8);
  CHECK(pointer_of(b, 0.2) == "");
  set_bossak(b, 0.95);
  CHECK(pointer_of(b, 0.2) == "/solver/rho_infinity");
  set_bossak(b, 1.0);  // the trapezoidal rule
  CHECK(pointer_of(b, 0.2) == "/solver/rho_infinity");
  set_bossak(b, 0.7);
  CHECK(pointer_of(b, 0.2) == "/solver/rho_infinity");
  set_bossak(b, 0.9);
  b.dt_s *= 1.01;
  CHECK(pointer_of(b, 0.2) == "/solver/dt_s");
}

TEST_CASE("Each wheel's contact extremes are the engine's measured-zone values that its vehicle reports",
          "[engine][interaction]") {
  const TwoCars m;
  const StructureModel& s = m.structure;
  const TrainModel& t = m.train;
  InteractionInput in;
  in.speed_m_per_s = 250 / 3.6;
  in.solver = {0.2 * 0.2 / in.speed_m_per_s, 0.2525, 0.505, 0.0};
  in.outputs.sections_m = {10.0};
  const PassageResult r = run_interaction_passage(s, t, in, false);
  REQUIRE(r.wheels.size() == t.wheels().size());
  for (std::size_t k = 0; k < r.vehicles.size(); ++k) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t j = 0; j < t.wheels().size(); ++j)
      if (t.wheels()[j].vehicle == static_cast<int>(k)) {
        lo = std::min(lo, r.wheels[j].min_contact_force_N);
        hi = std::max(hi, r.wheels[j].max_contact_force_N);
        CHECK(r.wheels[j].min_contact_force_N > 0.5 * t.wheels()[j].static_load_N);
      }
    CHECK(lo == r.vehicles[k].min_contact_force_N);
    CHECK(hi == r.vehicles[k].max_contact_force_N);
  }
}

TEST_CASE(
    "No coupled passage gives a result from a grown response: every (scheme, dt, mesh) either is refused, "
    "diverges as a status, or matches the converged reference",
    "[engine][interaction][energy][slow]") {
  // The grid of issue 16 on three AVE S103 cars at 300 km/h over the seed bridge: β = ¼, γ = ½, Newmark
  // γ = 0.505 and the default Bossak ρ∞ = 0.9 (and 0.8), dt ∈ {1, 0.5, 0.25} ms × rail elements
  // {0.3, 0.2, 0.1} m. The input check refuses
  // what it knows to be unstable or under-resolved; the energy guard stops what grows; whatever returns
  // a result must be within 1 % of the converged displacement (dt 0.06 ms, 0.1 m) and within 3 % in
  // deck acceleration.
  PassageInput base;
  base.bridge = test::simply_supported(36.0, 1.722e11, 15575, 0.3, 0.005);
  TrainInput ti = train_preset("AVE_S103");
  ti.vehicles.resize(3);
  const TrainModel t = TrainModel::build(ti);
  const double v = 300 / 3.6;
  // A scheme: γ (Newmark, β = (γ + ½)²/4) or, negative, −ρ∞ of Bossak.
  auto run = [&](double h, double dt, double scheme, bool check) -> std::optional<SectionExtremes> {
    std::optional<TrackInput> track = track_preset("zhai2004");
    track->approach_m = 24;
    track->after_m = 36.5;
    track->rail_elements_per_sleeper = static_cast<int>(std::lround(track->sleeper_spacing_m / h));
    const StructureModel s = StructureModel::build(base.bridge, track);
    InteractionInput in;
    in.speed_m_per_s = v;
    in.solver = {dt, 0.25 * (scheme + 0.5) * (scheme + 0.5), scheme, 0.3};
    if (scheme < 0) set_bossak(in.solver, -scheme);
    in.outputs.sections_m = {18.0};
    if (check) {
      try {
        check_interaction_scheme(in.solver, h, v, "/solver");
      } catch (const InputError&) {
        return std::nullopt;
      }
    }
    try {
      return run_interaction_passage(s, t, in, false).sections[0];
    } catch (const DivergenceError&) {
      return std::nullopt;
    }
  };
  const auto ref = run(0.1, 0.1 * 0.1 / v, 0.505, false);
  REQUIRE(ref);
  // The same converged solution from the second-order scheme: the references agree.
  const auto ref_bossak = run(0.1, 0.1 * 0.1 / v, -0.9, false);
  REQUIRE(ref_bossak);
  CHECK(ref_bossak->max_abs_displacement_m == Approx(ref->max_abs_displacement_m).epsilon(1e-3));
  CHECK(ref_bossak->max_abs_acceleration_ms2 == Approx(ref->max_abs_acceleration_ms2).epsilon(3e-3));
  int results = 0, bossak_results = 0;
  for (const double scheme : {0.5, 0.505, -0.9, -0.8})
    for (const double dt : {1e-3, 5e-4, 2.5e-4})
      for (const double h : {0.3, 0.2, 0.1}) {
        const auto r = run(h, dt, scheme, true);
        if (!r) continue;
        ++results;
        if (scheme < 0) ++bossak_results;
        INFO("scheme " << scheme << ", dt " << dt << ", h " << h);
        CHECK(r->max_abs_displacement_m == Approx(ref->max_abs_displacement_m).epsilon(0.01));
        CHECK(r->max_abs_acceleration_ms2 == Approx(ref->max_abs_acceleration_ms2).epsilon(0.03));
      }
  CHECK(results >= 6);  // the resolved points of both dissipative schemes run
  CHECK(bossak_results >= 4);
}

TEST_CASE("Started on the track, the bridge response does not depend on the approach (24 m against 200 m)",
          "[engine][interaction][slow]") {
  // Issue 16 item 5: AVE S103 (193 m) standing on the rail at t = 0 with its leading wheel 24 m or 200 m
  // before the seed bridge; no wheel enters during the passage. Mid-span displacement and deck
  // acceleration agree within 1 %, and no passage creates energy beyond rounding.
  const TrainModel t = TrainModel::build(train_preset("AVE_S103"));
  const double v = 300 / 3.6;
  std::vector<SectionExtremes> out;
  for (const double approach : {24.0, 200.0}) {
    TrackInput track = track_preset("zhai2004");
    track.approach_m = approach;
    track.after_m = 36.5;
    track.approach_m = on_track_approach_m(track, t.length_m());
    const StructureModel s = StructureModel::build(test::simply_supported(36.0, 1.722e11, 15575, 0.6, 0.005), track);
    InteractionInput in;
    in.speed_m_per_s = v;
    in.solver = {0.2 * 0.2 / v, 0.2525, 0.505, 0.5};
    in.outputs.sections_m = {18.0};
    in.start_x_m = on_track_start_x_m(s, t);
    CHECK(in.start_x_m == Approx(-approach));
    const PassageResult r = run_interaction_passage(s, t, in, false);
    CHECK(r.energy.max_created_J < 1e-3 * r.energy.scale_J);
    out.push_back(r.sections[0]);
  }
  CHECK(out[0].max_abs_displacement_m == Approx(out[1].max_abs_displacement_m).epsilon(0.01));
  CHECK(out[0].max_abs_acceleration_ms2 == Approx(out[1].max_abs_acceleration_ms2).epsilon(0.01));
}
