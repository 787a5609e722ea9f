// Static deflections against beam theory; cubic Hermite elements are exact at the nodes for nodal loads.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

TEST_CASE("Simply supported beam: mid-span deflection under a central load is PL³/(48EI)", "[engine][static]") {
  const double L = 36.0, EI = 1.722e11, P = 1e6;
  const StructureModel m = StructureModel::build(test::simply_supported(L, EI, 15575, 0.6), std::nullopt);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
  add_axle_loads(m, {{0.0, P}}, L / 2, f);
  const Eigen::VectorXd u = static_displacement(m, f);
  const double w = beam_field_at(m.bridge_beam(), L / 2, BeamField::displacement).evaluate(u);
  CHECK(w == Approx(-P * L * L * L / (48 * EI)).epsilon(1e-9));
  // Bending moment under the load: PL/4 (sagging positive); the two elements' end curvatures average.
  CHECK(m.bridge_moment(u, L / 2) == Approx(P * L / 4).epsilon(1e-9));
  // At a quarter point: M = P·x/2 exactly (linear in x, represented exactly by cubic elements).
  CHECK(m.bridge_moment(u, L / 4) == Approx(P * L / 8).epsilon(1e-9));
}

TEST_CASE("Fixed-fixed beam: central deflection PL³/(192EI) and an off-node load through shape functions", "[engine][static]") {
  const double L = 10.0, EI = 2e9, P = 5e4;
  BridgeInput b = test::simply_supported(L, EI, 5000, 0.5);
  b.supports = {{0.0, SupportStiffness::rigid(), SupportStiffness::rigid()},
                {L, SupportStiffness::rigid(), SupportStiffness::rigid()}};
  const StructureModel m = StructureModel::build(b, std::nullopt);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
  add_axle_loads(m, {{0.0, P}}, L / 2, f);
  Eigen::VectorXd u = static_displacement(m, f);
  CHECK(beam_field_at(m.bridge_beam(), L / 2, BeamField::displacement).evaluate(u) ==
        Approx(-P * L * L * L / (192 * EI)).epsilon(1e-9));
  // A load between nodes (a = 2.3 m from the left end) gives the exact nodal deflection of the consistent
  // load vector; at the middle: w(L/2) = P a² (3L − 4a)/(48 EI) for a ≤ L/2 (fixed-fixed, Roark).
  const double a = 2.3;
  f.setZero();
  add_axle_loads(m, {{0.0, P}}, a, f);
  u = static_displacement(m, f);
  CHECK(beam_field_at(m.bridge_beam(), L / 2, BeamField::displacement).evaluate(u) ==
        Approx(-P * a * a * (3 * L - 4 * a) / (48 * EI)).epsilon(1e-9));
}

TEST_CASE("Rail on densely spaced sleepers deflects as a Winkler beam (Zimmermann)", "[engine][static][track]") {
  // Winkler beam on a foundation of modulus k (N/m²): w₀ = Pβ/(2k), β = (k/(4EI))^¼ (Zimmermann).
  // Each sleeper's pad, ballast and sub-ballast act in series; spread over the spacing they give k.
  TrackInput t = track_preset("zhai2004");
  const double spacing = 0.1, scale = spacing / 0.6;  // six times denser, same stiffness per metre
  t.sleeper_spacing_m = spacing;
  t.rail_elements_per_sleeper = 1;
  t.sleeper_mass_kg *= scale;
  t.ballast_mass_kg *= scale;
  t.pad_stiffness_N_per_m *= scale;
  t.ballast_stiffness_N_per_m *= scale;
  t.subballast_stiffness_N_per_m *= scale;
  t.approach_m = 40.0;
  t.after_m = 10.0;
  const StructureModel m = StructureModel::build(test::simply_supported(10.0, 1e10, 1e4, 0.5), t);
  const double P = 1e5, x = -20.0;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
  add_axle_loads(m, {{0.0, P}}, x, f);
  const Eigen::VectorXd u = static_displacement(m, f);
  const double k_sleeper =
      1.0 / (1.0 / t.pad_stiffness_N_per_m + 1.0 / t.ballast_stiffness_N_per_m + 1.0 / t.subballast_stiffness_N_per_m);
  const double k = k_sleeper / spacing;
  const double beta = std::pow(k / (4 * t.rail_EI_Nm2), 0.25);
  const double w0 = P * beta / (2 * k);
  CHECK(beam_field_at(m.rail_beam(), x, BeamField::displacement).evaluate(u) == Approx(-w0).epsilon(0.01));
  // The whole load reaches the ground: Σ sub-ballast forces = P (equilibrium).
  double reaction = 0.0;
  for (const auto& s : m.sleepers()) reaction += -t.subballast_stiffness_N_per_m * u[s.ballast_dof] * (s.on_bridge ? 0 : 1);
  CHECK(reaction == Approx(P).epsilon(1e-6));
}
