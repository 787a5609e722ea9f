// Viaducts (issue 39): decks of their own under one continuous track, and the static load effects a
// design check reads from a state (end rotations, θ₁ + θ₂ at a joint, the deck-end step, shear, reactions
// with uplift) against simply supported and continuous beam statics.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/coupled_passage.hpp"
#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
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

namespace {
// Mid-span deflection of a simply supported beam while a constant force P crosses it at v (t from its
// entry, 0 ≤ t ≤ L/v): the modal series of Frýba (1999) §1.3, each mode solved in closed form (as
// tests/engine/test_moving_force.cpp), with Rayleigh's ζₙ = α/(2ωₙ) + βωₙ/2.
double fryba_midspan(double t, double P, double v, double span, double ei, double m, double alpha_r, double beta_r) {
  double w = 0.0;
  for (int n = 1; n <= 199; n += 2) {
    const double s = std::sin(n * M_PI / 2);
    const double wn = std::pow(n * M_PI / span, 2) * std::sqrt(ei / m);
    const double z = alpha_r / (2 * wn) + beta_r * wn / 2;
    if (z >= 0.99) continue;
    const double W = n * M_PI * v / span, F = 2 * P / (m * span);
    const double D = std::pow(wn * wn - W * W, 2) + std::pow(2 * z * wn * W, 2);
    const double qp = F * ((wn * wn - W * W) * std::sin(W * t) - 2 * z * wn * W * std::cos(W * t)) / D;
    const double qp0 = -F * 2 * z * wn * W / D, dqp0 = F * (wn * wn - W * W) * W / D;
    const double wd = wn * std::sqrt(1 - z * z);
    const double A = -qp0, B = (z * wn * A - dqp0) / wd;
    w -= s * (qp + std::exp(-z * wn * t) * (A * std::cos(wd * t) + B * std::sin(wd * t)));
  }
  return w;
}
}  // namespace

TEST_CASE("A force crossing three bare decks follows Frýba's single-span series on each deck in turn",
          "[engine][viaduct][moving_force]") {
  BridgeInput b = chain(3);
  b.damping_ratio = 0.02;
  const double P = 2e5, n1 = M_PI / (2 * L * L) * std::sqrt(EI / mu), v = 0.3 * 2 * n1 * L;  // α = v/(2 n1 L) = 0.3
  PassageInput in;
  in.bridge = b;
  in.axles = {{0.0, P}};
  in.speed_m_per_s = v;
  in.solver.dt_s = 1.0 / (n1 * 2000);
  for (int d = 0; d < 3; ++d) in.outputs.sections_m.push_back(deck_start(d) + L / 2);
  const StructureModel m = StructureModel::build(b, std::nullopt);
  const PassageResult r = run_moving_force_passage(m, in);
  const auto& hist = r.history;
  const std::size_t nc = hist.columns.size();
  for (int d = 0; d < 3; ++d) {
    const RayleighFit& fit = m.deck_rayleigh()[d];
    double fe_peak = 0.0, ref_peak = 0.0, worst = 0.0;
    for (std::size_t row = 0; row < hist.n_rows(); ++row) {
      const double t = hist.values[row * nc] - deck_start(d) / v;  // since the force entered deck d
      if (t < 0 || t > L / v) continue;
      const double w_fe = hist.values[row * nc + 1 + 4 * d];
      const double w_ref = fryba_midspan(t, P, v, L, EI, mu, fit.alpha_per_s, fit.beta_s);
      fe_peak = std::max(fe_peak, std::abs(w_fe));
      ref_peak = std::max(ref_peak, std::abs(w_ref));
      worst = std::max(worst, std::abs(w_fe - w_ref));
    }
    INFO("deck " << d + 1 << ": FE " << fe_peak << " m, series " << ref_peak << " m, worst difference " << worst << " m");
    CHECK(fe_peak == Approx(ref_peak).epsilon(0.01));
    CHECK(worst < 0.01 * ref_peak);
  }
}

TEST_CASE("Interaction on a viaduct without a track is refused: the wheels would run over the joints", "[engine][viaduct]") {
  const StructureModel m = StructureModel::build(chain(2), std::nullopt);
  const TrainModel t = TrainModel::build({"t", "", {test::sprung_mass(20000, 2000, 2e6, 0.0)}});
  InteractionInput in;
  in.speed_m_per_s = 50;
  in.solver.dt_s = 1e-4;
  CHECK_THROWS_WITH(run_interaction_passage(m, t, in, false), Catch::Contains("needs a track"));
}

namespace {
// An independent static model of two simply supported decks under a continuous rail (written here
// apart from engine/structure.cpp): one dense stiffness matrix over the rail's and decks' (w, θ), each
// sleeper's pad, ballast and sub-ballast condensed into one spring in series from the rail node to the
// ground or the deck — to the deck's cubic at the sleeper's x on a deck, to the straight line between the
// two deck ends over the gap. Rigid bearings at the deck ends, rail clamped at both ends, no transitions.
struct ReferenceChain {
  double spacing, rail_h, x0, gap_, deck_h;
  int n_rail, n_deck;  // nodes of the rail, of one deck
  Eigen::MatrixXd K;
  Eigen::VectorXd f;
  int rail_w(int i) const { return 2 * i; }
  int deck_dof(int d, int i, int k) const { return 2 * n_rail + 2 * (d * n_deck + i) + k; }
  double deck_x(int d, int i) const { return d * (L + gap_) + i * deck_h; }
};

void add_beam_element(Eigen::MatrixXd& K, const std::array<int, 4>& dof, double ei, double len) {
  const double a = ei / (len * len * len);
  const double k[4][4] = {{12 * a, 6 * len * a, -12 * a, 6 * len * a},
                          {6 * len * a, 4 * len * len * a, -6 * len * a, 2 * len * len * a},
                          {-12 * a, -6 * len * a, 12 * a, -6 * len * a},
                          {6 * len * a, 2 * len * len * a, -6 * len * a, 4 * len * len * a}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) K(dof[r], dof[c]) += k[r][c];
}

// Where the sleeper at x rests: (dof, weight) pairs of the deck field, empty for the ground.
std::vector<std::pair<int, double>> below(const ReferenceChain& c, double x) {
  for (int d = 0; d < 2; ++d) {
    const double a = c.deck_x(d, 0), b = c.deck_x(d, c.n_deck - 1);
    if (x > a + 1e-9 && x < b - 1e-9) {
      const int e = std::min(c.n_deck - 2, static_cast<int>((x - a) / c.deck_h));
      const double xi = (x - c.deck_x(d, e)) / c.deck_h, hh = c.deck_h;
      const double N[4] = {1 - 3 * xi * xi + 2 * xi * xi * xi, hh * (xi - 2 * xi * xi + xi * xi * xi),
                           3 * xi * xi - 2 * xi * xi * xi, hh * (xi * xi * xi - xi * xi)};
      return {{c.deck_dof(d, e, 0), N[0]},
              {c.deck_dof(d, e, 1), N[1]},
              {c.deck_dof(d, e + 1, 0), N[2]},
              {c.deck_dof(d, e + 1, 1), N[3]}};
    }
  }
  const double end1 = c.deck_x(0, c.n_deck - 1), start2 = c.deck_x(1, 0);
  if (x >= end1 - 1e-9 && x <= start2 + 1e-9) {
    const double t = (x - end1) / (start2 - end1);
    return {{c.deck_dof(0, c.n_deck - 1, 0), 1 - t}, {c.deck_dof(1, 0, 0), t}};
  }
  return {};
}
}  // namespace

TEST_CASE("Two decks under a continuous track match an independent static model of the chain", "[engine][viaduct][track]") {
  TrackInput t = track_preset("zhai2004");
  t.end_transition_m = 0.0;
  t.approach_m = 10.35;  // a sleeper then falls at x = 25.05, over the joint gap [25, 25.1]
  t.after_m = 10.0;
  const StructureModel m = StructureModel::build(chain(2), t);
  const double P = 2e5;
  ReferenceChain c{t.sleeper_spacing_m, t.sleeper_spacing_m / 3, -t.approach_m, gap, h, 0, 0, {}, {}};
  const int gaps = static_cast<int>(std::ceil((t.approach_m + 2 * L + gap + t.after_m) / t.sleeper_spacing_m - 1e-9));
  c.n_rail = 3 * gaps + 1;
  c.n_deck = static_cast<int>(std::lround(L / h)) + 1;
  const int n = 2 * c.n_rail + 4 * c.n_deck;
  c.K = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e + 1 < c.n_rail; ++e) add_beam_element(c.K, {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3}, t.rail_EI_Nm2, c.rail_h);
  for (int d = 0; d < 2; ++d)
    for (int e = 0; e + 1 < c.n_deck; ++e)
      add_beam_element(c.K, {c.deck_dof(d, e, 0), c.deck_dof(d, e, 1), c.deck_dof(d, e + 1, 0), c.deck_dof(d, e + 1, 1)}, EI, h);
  const double k_series =
      1.0 / (1.0 / t.pad_stiffness_N_per_m + 1.0 / t.ballast_stiffness_N_per_m + 1.0 / t.subballast_stiffness_N_per_m);
  bool one_in_gap = false;
  for (int i = 0; i < c.n_rail; i += 3) {
    const double x = c.x0 + i * c.rail_h;
    std::vector<std::pair<int, double>> terms{{c.rail_w(i), 1.0}};
    for (auto [dof, w] : below(c, x)) terms.push_back({dof, -w});
    one_in_gap = one_in_gap || (x > L && x < L + gap);
    for (auto [r, wr] : terms)
      for (auto [s, ws] : terms) c.K(r, s) += k_series * wr * ws;
  }
  REQUIRE(one_in_gap);
  // Constraints: the rail's clamped ends, the decks' rigid bearings (w at both ends).
  std::vector<int> fixed{0, 1, 2 * (c.n_rail - 1), 2 * (c.n_rail - 1) + 1};
  for (int d = 0; d < 2; ++d) fixed.push_back(c.deck_dof(d, 0, 0)), fixed.push_back(c.deck_dof(d, c.n_deck - 1, 0));
  for (int dof : fixed) {
    c.K.row(dof).setZero();
    c.K.col(dof).setZero();
    c.K(dof, dof) = 1.0;
  }
  const int load_node = static_cast<int>(std::lround((12.45 - c.x0) / c.rail_h));  // a rail node on deck 1
  REQUIRE(c.x0 + load_node * c.rail_h == Approx(12.45));
  c.f = Eigen::VectorXd::Zero(n);
  c.f[c.rail_w(load_node)] = -P;
  const Eigen::VectorXd ref = c.K.ldlt().solve(c.f);

  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
  add_axle_loads(m, {{0.0, P}}, 12.45, f);
  const Eigen::VectorXd u = static_displacement(m, f);
  const int mid = (c.n_deck - 1) / 2;
  for (int d = 0; d < 2; ++d) {
    INFO("deck " << d + 1);
    CHECK(w_at(m, u, deck_start(d) + L / 2) == Approx(ref[c.deck_dof(d, mid, 0)]).epsilon(1e-8));
    CHECK(m.deck_ends(u)[d].theta_begin_rad == Approx(ref[c.deck_dof(d, 0, 1)]).epsilon(1e-8));
  }
  const int over_gap = static_cast<int>(std::lround((25.05 - c.x0) / c.rail_h));
  CHECK(beam_field_at(m.rail_beam(), 25.05, BeamField::displacement).evaluate(u) ==
        Approx(ref[c.rail_w(over_gap)]).epsilon(1e-8));
  CHECK(ref[c.deck_dof(1, mid, 0)] != 0.0);  // the reference couples the decks too
}

// Issue 39: each deck its own damping ratio. The chain's bare decks share no DOF, so each of its modes lies
// on one deck; its modal damping φᵀCφ / (2ω) (φᵀMφ = 1), read from the assembled C, is that deck's ratio at
// the two modes its own Rayleigh fit is made at (1 and 2).
TEST_CASE("Each deck of a viaduct damped at its own ratio: the chain's modes on deck d have its zeta at modes 1 and 2",
          "[engine][viaduct]") {
  BridgeInput b = chain(2);
  b.spans_m = {25.0, 20.0};  // unlike decks: no two modes of equal frequency
  b.damping_ratio = 0.01;
  b.deck_damping_ratio = {0.01, 0.03};
  const StructureModel m = StructureModel::build(b, std::nullopt);
  REQUIRE(m.deck_rayleigh().size() == 2);
  CHECK(m.deck_rayleigh()[0].target_ratio == 0.01);
  CHECK(m.deck_rayleigh()[1].target_ratio == 0.03);
  const ModalResult modes = compute_modes(m.stiffness(), m.mass(), 6);
  int seen[2] = {0, 0};
  for (int k = 0; k < 6; ++k) {
    const Eigen::VectorXd phi = modes.shapes.col(k);
    double on[2] = {0.0, 0.0};
    for (int d = 0; d < 2; ++d)
      for (int n = m.decks()[d].first_node; n <= m.decks()[d].last_node; ++n)
        if (const int dof = m.bridge_beam().w_dof[static_cast<std::size_t>(n)]; dof >= 0) on[d] += phi[dof] * phi[dof];
    const int d = on[1] > on[0] ? 1 : 0;
    REQUIRE(on[1 - d] < 1e-12 * on[d]);  // a mode of one deck
    if (++seen[d] > 2) continue;         // the fit's modes 1 and 2 of that deck
    const double zeta = phi.dot(m.damping() * phi) / (2 * 2 * M_PI * modes.frequencies_hz[static_cast<std::size_t>(k)]);
    INFO("mode " << k + 1 << " (" << modes.frequencies_hz[static_cast<std::size_t>(k)] << " Hz) on deck " << d + 1);
    CHECK(zeta == Approx(b.deck_damping_ratio[static_cast<std::size_t>(d)]).epsilon(1e-6));
  }
  CHECK(seen[0] >= 2);
  CHECK(seen[1] >= 2);
  // Equal ratios given per deck are the bridge's one ratio, bit for bit.
  BridgeInput same = b, one = b;
  same.deck_damping_ratio = {0.02, 0.02};
  one.deck_damping_ratio.clear();
  one.damping_ratio = 0.02;
  const StructureModel a = StructureModel::build(same, std::nullopt), c = StructureModel::build(one, std::nullopt);
  CHECK((Eigen::MatrixXd(a.damping()) - Eigen::MatrixXd(c.damping())).norm() == 0.0);
  // One ratio per deck or none.
  BridgeInput wrong = b;
  wrong.deck_damping_ratio = {0.01};
  CHECK_THROWS_WITH(StructureModel::build(wrong, std::nullopt), Catch::Contains("expected one per deck"));
}
