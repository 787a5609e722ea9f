// Viaducts (issue 39): decks of their own under one continuous track, and the static load effects a
// design check reads from a state (end rotations, θ₁ + θ₂ at a joint, the deck-end step, shear, reactions
// with uplift) against simply supported and continuous beam statics.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "input/json_input.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

constexpr double L = 25.0, EI = 1.0e11, mu = 15000.0, gap = 0.1, h = 0.5;

// n simply supported decks of one 25 m span each, joint gap 0.1 m.
BridgeInput chain(int n) {
  BridgeInput b = test::simply_supported(L, EI, mu, h);
  b.spans_m.assign(n, L);
  b.EI_Nm2.assign(n, EI);
  b.mass_kg_per_m.assign(n, mu);
  b.deck_spans.assign(n, 1);
  b.joint_gap_m = gap;
  return b;
}

double deck_start(int d) { return d * (L + gap); }

// A uniform load q (N/m, downward) over [x0, x0 + L] as nodal loads q·h (q·h/2 at the ends).
std::vector<DeckLoad> uniform_on_deck(double x0, double q) {
  std::vector<DeckLoad> loads;
  const int n = static_cast<int>(std::lround(L / h));
  for (int i = 0; i <= n; ++i) loads.push_back({x0 + i * h, (i == 0 || i == n ? 0.5 : 1.0) * q * h});
  return loads;
}

Eigen::VectorXd solve(const StructureModel& m, const std::vector<DeckLoad>& loads) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
  for (const DeckLoad& p : loads) add_axle_loads(m, {{0.0, p.load_N}}, p.x_m, f);
  return static_displacement(m, f);
}

double w_at(const StructureModel& m, const Eigen::VectorXd& u, double x) {
  return beam_field_at(m.bridge_beam(), x, BeamField::displacement).evaluate(u);
}

}  // namespace

TEST_CASE("A viaduct's decks are beams of their own on the x axis of the line", "[engine][viaduct]") {
  const StructureModel m = StructureModel::build(chain(3), std::nullopt);
  REQUIRE(m.n_decks() == 3);
  CHECK(m.decks()[1].x_begin_m == Approx(25.1));
  CHECK(m.decks()[2].x_end_m == Approx(75.2));
  CHECK(m.bridge_input().length_m() == Approx(75.2));
  CHECK(m.bridge_beam().x_end() == Approx(75.2));
  CHECK(m.deck_at(25.05) == -1);  // in the gap
  CHECK(m.deck_at(25.1) == 1);
  // Default supports: both ends of every deck.
  const std::vector<BridgeSupport> s = supports_of(m.bridge_input());
  REQUIRE(s.size() == 6);
  CHECK(s[2].x_m == Approx(25.1));
  CHECK(s[3].x_m == Approx(50.1));
}

TEST_CASE("One deck given as a viaduct of one is the bridge of before, bit for bit", "[engine][viaduct]") {
  BridgeInput plain = test::simply_supported(L, EI, mu, h, 0.02);
  BridgeInput one = plain;
  one.deck_spans = {1};
  one.joint_gap_m = 0.3;  // no joint: unused
  const StructureModel a = StructureModel::build(plain, std::nullopt), b = StructureModel::build(one, std::nullopt);
  REQUIRE(a.n_dofs() == b.n_dofs());
  CHECK((Eigen::MatrixXd(a.stiffness()) - Eigen::MatrixXd(b.stiffness())).norm() == 0.0);
  CHECK((Eigen::MatrixXd(a.damping()) - Eigen::MatrixXd(b.damping())).norm() == 0.0);
  CHECK(a.rayleigh().alpha_per_s == b.rayleigh().alpha_per_s);
}

TEST_CASE("End rotations and θ1 + θ2 between two decks under a uniform load are qL³/24EI each", "[engine][viaduct][static]") {
  const StructureModel m = StructureModel::build(chain(3), std::nullopt);
  const double q = 80e3;  // LM71's distributed load, N/m
  std::vector<DeckLoad> loads = uniform_on_deck(deck_start(0), q);
  const std::vector<DeckLoad> second = uniform_on_deck(deck_start(1), q);
  loads.insert(loads.end(), second.begin(), second.end());
  const Eigen::VectorXd u = solve(m, loads);
  // The nodal loads (q·h at every node) stand for the uniform load: their end rotation and deflection are
  // the uniform load's within (h/L)² ≈ 4e-4.
  const double theta = q * L * L * L / (24 * EI);
  const std::vector<DeckEnds> ends = m.deck_ends(u);
  CHECK(ends[0].theta_begin_rad == Approx(-theta).epsilon(1e-3));  // the abutment: the deck dips towards the span
  CHECK(ends[0].theta_end_rad == Approx(theta).epsilon(1e-3));
  CHECK(ends[1].theta_begin_rad == Approx(-theta).epsilon(1e-3));
  CHECK(std::abs(ends[2].theta_begin_rad) < 1e-15);  // unloaded, and no continuity to carry deck 2's bending over
  const std::vector<JointState> joints = m.joint_states(u);
  REQUIRE(joints.size() == 2);
  CHECK(joints[0].rotation_rad == Approx(2 * theta).epsilon(1e-3));  // θ1 + θ2 = qL³/12EI
  CHECK(joints[1].rotation_rad == Approx(theta).epsilon(1e-3));      // deck 3 unloaded
  CHECK(std::abs(joints[0].step_m) < 1e-15);                         // rigid bearings at the deck ends
  // Mid-span deflection 5qL⁴/384EI on each loaded deck, nothing on the third.
  CHECK(w_at(m, u, deck_start(1) + L / 2) == Approx(-5 * q * std::pow(L, 4) / (384 * EI)).epsilon(1e-3));
  CHECK(w_at(m, u, deck_start(2) + L / 2) == 0.0);
  // Each loaded deck's bearings take qL/2, the unloaded deck's none: the load does not cross a joint.
  const std::vector<double> r = m.support_reactions(u, loads);
  REQUIRE(r.size() == 6);
  for (int k = 0; k < 4; ++k) CHECK(r[k] == Approx(q * L / 2).epsilon(1e-9));
  CHECK(std::abs(r[4]) < 1e-6);
  CHECK(std::abs(r[5]) < 1e-6);
}

TEST_CASE("The deck-end step at a joint on elastic bearings is the bearing's compression qL/2k", "[engine][viaduct][static]") {
  BridgeInput b = chain(2);
  const double k = 1e9;  // N/m per bearing
  for (double x : {0.0, L, L + gap, 2 * L + gap})
    b.supports.push_back({x, SupportStiffness::elastic(k), SupportStiffness::free()});
  const StructureModel m = StructureModel::build(b, std::nullopt);
  const double q = 80e3;
  const std::vector<DeckLoad> loads = uniform_on_deck(0.0, q);
  const Eigen::VectorXd u = solve(m, loads);
  const std::vector<JointState> j = m.joint_states(u);
  REQUIRE(j.size() == 1);
  CHECK(j[0].step_m == Approx(q * L / (2 * k)).epsilon(1e-9));  // deck 2's end stands 1 mm above deck 1's
  CHECK(j[0].rotation_rad == Approx(q * L * L * L / (24 * EI)).epsilon(1e-3));
  CHECK(m.deck_ends(u)[0].w_begin_m == Approx(-q * L / (2 * k)).epsilon(1e-9));
  const std::vector<double> r = m.support_reactions(u, loads);
  CHECK(r[0] == Approx(q * L / 2).epsilon(1e-9));
  CHECK(r[1] == Approx(q * L / 2).epsilon(1e-9));
  CHECK(std::abs(r[2]) < 1e-6);
}

TEST_CASE("Shear and reactions under a point load are the statics of a simply supported deck", "[engine][static]") {
  const StructureModel m = StructureModel::build(test::simply_supported(L, EI, mu, h), std::nullopt);
  const double P = 1e6, a = 8.0;
  const std::vector<DeckLoad> loads{{a, P}};
  const Eigen::VectorXd u = solve(m, loads);
  CHECK(m.bridge_shear(u, 3.3) == Approx(P * (L - a) / L).epsilon(1e-9));
  CHECK(m.bridge_shear(u, a, true) == Approx(P * (L - a) / L).epsilon(1e-9));
  CHECK(m.bridge_shear(u, a) == Approx(-P * a / L).epsilon(1e-9));  // the jump under the load is P
  CHECK(m.bridge_shear(u, 20.2) == Approx(-P * a / L).epsilon(1e-9));
  const std::vector<double> r = m.support_reactions(u, loads);
  CHECK(r[0] == Approx(P * (L - a) / L).epsilon(1e-9));
  CHECK(r[1] == Approx(P * a / L).epsilon(1e-9));
  // A load straight over a bearing goes into it alone.
  const std::vector<DeckLoad> over{{0.0, P}};
  const std::vector<double> r0 = m.support_reactions(solve(m, over), over);
  CHECK(r0[0] == Approx(P).epsilon(1e-12));
  CHECK(std::abs(r0[1]) < 1e-6);
}

TEST_CASE("A load on one span of a continuous deck lifts the far end bearing: uplift is a negative reaction",
          "[engine][static]") {
  BridgeInput b = test::simply_supported(L, EI, mu, h);
  b.spans_m = {L, L};
  b.EI_Nm2 = {EI, EI};
  b.mass_kg_per_m = {mu, mu};
  const StructureModel m = StructureModel::build(b, std::nullopt);
  const double P = 1e6, a = 10.0;
  const std::vector<DeckLoad> loads{{a, P}};
  const Eigen::VectorXd u = solve(m, loads);
  // Three-moment equation: M_B = −P a (L² − a²)/(4L²) over the pier; R_C = M_B/L < 0.
  const double MB = -P * a * (L * L - a * a) / (4 * L * L);
  const std::vector<double> r = m.support_reactions(u, loads);
  REQUIRE(r.size() == 3);
  CHECK(r[2] == Approx(MB / L).epsilon(1e-9));
  CHECK(r[2] < 0);
  CHECK(r[0] == Approx(P * (L - a) / L + MB / L).epsilon(1e-9));
  CHECK(r[1] == Approx(P * a / L - 2 * MB / L).epsilon(1e-9));
  CHECK(m.bridge_moment(u, L) == Approx(MB).epsilon(1e-9));
  // The jump of the shear over the pier is its reaction.
  CHECK(m.bridge_shear(u, L) - m.bridge_shear(u, L, true) == Approx(r[1]).epsilon(1e-9));
}

TEST_CASE("The track couples two decks: a load on deck 1 moves deck 2 a little, less than a continuous deck",
          "[engine][viaduct][track]") {
  TrackInput t = track_preset("zhai2004");
  t.approach_m = 20.0;
  t.after_m = 20.0;
  const double P = 2e5;
  auto deck2_over_deck1 = [&](const BridgeInput& b, const std::optional<TrackInput>& track) {
    const StructureModel m = StructureModel::build(b, track);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
    add_axle_loads(m, {{0.0, P}}, L / 2, f);
    const Eigen::VectorXd u = static_displacement(m, f);
    return std::pair<double, double>{w_at(m, u, L / 2), w_at(m, u, deck_start(1) + L / 2)};
  };
  const auto bare = deck2_over_deck1(chain(2), std::nullopt);
  CHECK(bare.second == 0.0);  // no track: nothing crosses the joint
  const auto tracked = deck2_over_deck1(chain(2), t);
  BridgeInput continuous = chain(2);
  continuous.deck_spans.clear();  // one deck of two spans (its span 2 starts at 25 m: compare at its middle)
  const auto cont = [&] {
    const StructureModel m = StructureModel::build(continuous, t);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
    add_axle_loads(m, {{0.0, P}}, L / 2, f);
    const Eigen::VectorXd u = static_displacement(m, f);
    return std::pair<double, double>{w_at(m, u, L / 2), w_at(m, u, 1.5 * L)};
  }();
  INFO("deck 1 " << tracked.first << " m, deck 2 " << tracked.second << " m; continuous span 2 " << cont.second << " m");
  CHECK(tracked.first < 0);
  CHECK(std::abs(tracked.second) > 1e-4 * std::abs(tracked.first));  // the rail and ballast carry some over
  CHECK(std::abs(tracked.second) < std::abs(cont.second));           // less than continuity would
}

TEST_CASE("A viaduct refuses a joint it cannot model, a deck without supports and a section in a gap", "[engine][viaduct]") {
  BridgeInput b = chain(2);
  b.joint_gap_m = 0.0;
  CHECK_THROWS_WITH(StructureModel::build(b, std::nullopt),
                    Catch::Contains("/bridge/joint_gap_m") && Catch::Contains("at least"));
  b.joint_gap_m = -0.1;
  CHECK_THROWS_WITH(StructureModel::build(b, std::nullopt), Catch::Contains("/bridge/joint_gap_m"));
  // Wider than the sleeper spacing: more than one sleeper would hang over the gap.
  b.joint_gap_m = 0.7;
  CHECK_NOTHROW(StructureModel::build(b, std::nullopt));
  CHECK_THROWS_WITH(StructureModel::build(b, track_preset("zhai2004")),
                    Catch::Contains("/bridge/joint_gap_m") && Catch::Contains("sleeper spacing"));
  // Supports on deck 1 only: deck 2 would fall.
  b = chain(2);
  b.supports = {{0.0, SupportStiffness::rigid(), SupportStiffness::free()},
                {L, SupportStiffness::rigid(), SupportStiffness::free()}};
  CHECK_THROWS_WITH(StructureModel::build(b, std::nullopt), Catch::Contains("/bridge/decks/1/supports"));
  // Deck spans that do not add up.
  b = chain(2);
  b.deck_spans = {1, 2};
  CHECK_THROWS_WITH(StructureModel::build(b, std::nullopt), Catch::Contains("/bridge/decks"));
  // A section in the gap.
  PassageInput in;
  in.bridge = chain(2);
  in.axles = {{0.0, 1e5}};
  in.speed_m_per_s = 50;
  in.solver.dt_s = 1e-3;
  in.outputs.sections_m = {25.05};
  const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
  CHECK_THROWS_WITH(run_moving_force_passage(m, in), Catch::Contains("joint gap"));
}

TEST_CASE("A sleeper over a joint rests on both deck ends, shared by distance", "[engine][viaduct][track]") {
  BridgeInput b = chain(2);
  b.joint_gap_m = 0.3;
  const StructureModel m = StructureModel::build(b, track_preset("zhai2004"));
  const BeamMesh& deck = m.bridge_beam();
  const DofCombination c = beam_field_at(deck, 25.1, BeamField::displacement);
  CHECK(c.weight[0] == Approx(2.0 / 3));
  CHECK(c.weight[2] == Approx(1.0 / 3));
  CHECK(c.weight[1] == 0.0);
  CHECK(c.weight[3] == 0.0);
  CHECK(beam_field_at(deck, 25.1, BeamField::curvature).weight[0] == 0.0);
}
