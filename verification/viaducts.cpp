// Viaducts (issue 39): simply supported decks under one continuous track. The engine's chain of decks
// against independent references: each deck of a bare chain under HSLM-A against Frýba's single-span series,
// θ₁ + θ₂ and the deck-end step at a joint against hand calculations (uniform load, LM71 by influence
// lines, elastic bearings), shear and reactions against statics, and the track's coupling of two decks
// against a dense static model of the chain written here (ported from tests/engine/test_viaduct.cpp and
// tests/eurocode/test_viaduct_hslm.cpp, where the same references guard the code).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

#include "engine/model_checks.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/trains.hpp"
#include "verification/groups.hpp"
#include "verification/reference.hpp"

namespace viaduct::verification {
namespace {

constexpr double L = 25.0, gap = 0.1, h = 0.5;
constexpr const char* group = "Viaducts";

// n simply supported decks of one 25 m span each, joint gap 0.1 m.
BridgeInput chain(int n, double ei, double mu) {
  BridgeInput b;
  b.spans_m.assign(n, L);
  b.EI_Nm2.assign(n, ei);
  b.mass_kg_per_m.assign(n, mu);
  b.deck_spans.assign(n, 1);
  b.joint_gap_m = gap;
  b.element_m = h;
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

CaseResult three_decks_hslm() {
  CaseResult r;
  r.purpose =
      "A chain of three bare simply supported 25 m decks (joint gap 0.1 m, no track, ζ = 2 %) crossed by "
      "HSLM-A1 as moving forces at its first resonance v = n₀·d (266 km/h): each deck answers as a single "
      "span on its own, the train reaching it L + gap later.";
  r.reference =
      "Each deck alone: Frýba's modal series of one simply supported span (25 symmetric modes, each in "
      "closed form, Rayleigh damping of the deck's own fit), superposed over the train's axles, each axle "
      "entering the deck at (offset + x_deck)/v; the peak |w| at every deck's mid-span and the worst "
      "difference over the passage.";
  r.source =
      "Frýba L. (1999), Vibration of Solids and Structures under Moving Loads, 3rd ed., §1.3; HSLM-A1: EN 1991-2 6.4.6.1.1 "
      "Table 6.3";
  constexpr double EI = 4.0e10, mu = 15000.0;
  BridgeInput b = chain(3, EI, mu);
  b.damping_ratio = 0.02;
  const double n1 = M_PI / (2 * L * L) * std::sqrt(EI / mu);
  PassageInput in;
  in.bridge = b;
  in.axles = eurocode::hslm_a_axles(1);
  in.speed_m_per_s = n1 * 18.0;  // HSLM-A1's coach length d = 18 m (EN 1991-2 Table 6.3)
  in.solver.dt_s = 1.0 / (n1 * 300);
  in.solver.free_vibration_s = 0.0;
  for (int d = 0; d < 3; ++d) in.outputs.sections_m.push_back(deck_start(d) + L / 2);
  const StructureModel m = StructureModel::build(b, std::nullopt);
  const PassageResult res = run_moving_force_passage(m, in);
  const auto& hist = res.history;
  const std::size_t nc = hist.columns.size();
  std::vector<std::size_t> iw;
  for (std::size_t c = 0; c < nc; ++c)
    if (hist.columns[c].rfind("w_m@", 0) == 0) iw.push_back(c);
  if (iw.size() != 3) throw std::runtime_error("expected three w_m@ columns in the passage history");
  const double v = in.speed_m_per_s;
  Plot p{"Mid-span deflection of each deck, HSLM-A1 at resonance", "t [s]", "w(L/2) [mm]"};
  std::vector<Curve> fe_curves, ref_curves;
  for (int d = 0; d < 3; ++d) {
    const RayleighFit& fit = m.deck_rayleigh()[d];
    Curve fe{"FE, deck " + std::to_string(d + 1)}, ref{"Frýba series, deck " + std::to_string(d + 1), true};
    double fe_peak = 0.0, ref_peak = 0.0, worst = 0.0;
    for (std::size_t row = 0; row < hist.n_rows(); ++row) {
      const double t = hist.values[row * nc];
      double w_ref = 0.0;
      for (const Axle& a : in.axles) {
        const double t_in = t - (a.offset_m + deck_start(d)) / v;
        if (t_in > 0) w_ref += reference::fryba_midspan_m(t_in, a.load_N, v, L, EI, mu, fit.alpha_per_s, fit.beta_s, 49);
      }
      const double w_fe = hist.values[row * nc + iw[d]];
      fe_peak = std::max(fe_peak, std::abs(w_fe));
      ref_peak = std::max(ref_peak, std::abs(w_ref));
      worst = std::max(worst, std::abs(w_fe - w_ref));
      if (row % 8 == 0) fe.x.push_back(t), fe.y.push_back(w_fe * 1e3), ref.x.push_back(t), ref.y.push_back(w_ref * 1e3);
    }
    const std::string deck = "deck " + std::to_string(d + 1);
    add_check(r, deck + ": peak |w(L/2)| [mm]", fe_peak * 1e3, ref_peak * 1e3, 0.01);
    add_check(r, deck + ": worst |FE − series| over the passage / series peak", worst / ref_peak, 0.0, 0.01, Criterion::absolute);
    fe_curves.push_back(fe), ref_curves.push_back(ref);
  }
  for (auto& c : fe_curves) p.curves.push_back(c);
  for (auto& c : ref_curves) p.curves.push_back(c);
  r.plots.push_back(p);
  return r;
}

// ---- LM71 by influence lines (EN 1991-2 6.3.2 Fig 6.2: four 250 kN axles 1.6 m apart, 80 kN/m beyond
// 0.8 m on either side, where adverse), the hand maximum over positions every 0.01 m ----
template <class IL, class Area>
double lm71_hand_max(IL il, Area area, double x_begin, double x_end) {
  double best = 0.0;
  for (double a = x_begin - 6.4; a <= x_end + 0.8; a += 0.01) {
    double e = 0.0;
    for (int k = 0; k < 4; ++k) e += 250e3 * il(a + 1.6 * k);  // EN 1991-2 Fig 6.2: Qvk = 250 kN
    e += 80e3 * (area(x_begin, x_end) - area(std::max(x_begin, a - 0.8), std::min(x_end, a + 5.6)));  // qvk = 80 kN/m
    best = std::max(best, e);
  }
  return best;
}

CaseResult joint_rotation_and_step() {
  CaseResult r;
  r.purpose =
      "The rotation between two decks θ₁ + θ₂ at a joint (EN 1990 A2.4.4.2.3) and the deck-end step (EN 1991-2 "
      "6.5.4.5.2) read from static states of a chain of 25 m decks (EI 1e11 N·m² under a uniform load; EI 4e10 "
      "N·m² under LM71, α = 1).";
  r.reference =
      "Simply supported beam statics: end rotation qL³/24EI per loaded deck, so θ₁ + θ₂ = qL³/12EI with two decks "
      "loaded; under LM71 the hand maximum over load positions of the influence line x(L² − x²)/(6EIL) of each "
      "deck's end rotation (the uniform load where adverse); on elastic bearings k the step is the loaded "
      "deck's bearing compression qL/2k, and under LM71 the maximum of its influence line x/(Lk) (straight over "
      "the gap, shared by both deck ends).";
  r.source =
      "Beam statics (e.g. Roark's Formulas for Stress and Strain, Table 8.1 case 2e); LM71: EN 1991-2 6.3.2 Fig 6.2; "
      "hand influence lines as tests/eurocode/test_viaduct_hslm.cpp";
  {
    constexpr double EI = 1.0e11;
    const StructureModel m = StructureModel::build(chain(3, EI, 15000.0), std::nullopt);
    const double q = 80e3;  // LM71's distributed load, N/m
    std::vector<DeckLoad> loads = uniform_on_deck(deck_start(0), q);
    const std::vector<DeckLoad> second = uniform_on_deck(deck_start(1), q);
    loads.insert(loads.end(), second.begin(), second.end());
    const Eigen::VectorXd u = solve(m, loads);
    const std::vector<JointState> j = m.joint_states(u);
    // Nodal loads q·h stand for the uniform load within (h/L)² ≈ 4e-4.
    add_check(r, "θ1 + θ2 [mrad], q = 80 kN/m on decks 1 and 2 (qL³/12EI)", j.at(0).rotation_rad * 1e3,
              q * L * L * L / (12 * EI) * 1e3, 1e-3);
    add_check(r, "θ1 + θ2 [mrad], joint 2, deck 3 unloaded (qL³/24EI)", j.at(1).rotation_rad * 1e3,
              q * L * L * L / (24 * EI) * 1e3, 1e-3);
    add_check(r, "step at joint 1, rigid bearings [mm]", j.at(0).step_m * 1e3, 0.0, 1e-9, Criterion::absolute);

    BridgeInput b = chain(2, EI, 15000.0);
    const double k = 1e9;  // N/m per bearing
    for (double x : {0.0, L, L + gap, 2 * L + gap})
      b.supports.push_back({x, SupportStiffness::elastic(k), SupportStiffness::free()});
    const StructureModel e = StructureModel::build(b, std::nullopt);
    const std::vector<JointState> je = e.joint_states(solve(e, uniform_on_deck(0.0, q)));
    add_check(r, "step [mm], q on deck 1, bearings k = 1e9 N/m (qL/2k)", je.at(0).step_m * 1e3, q * L / (2 * k) * 1e3, 1e-6);
  }
  {
    constexpr double EI = 4.0e10;
    BridgeInput b = chain(2, EI, 15000.0);
    const StructureModel rigid = StructureModel::build(b, std::nullopt);
    const std::vector<eurocode::DeckEndEffects> e = eurocode::lm71_deck_end_effects(rigid);
    if (e.size() != 3) throw std::runtime_error("expected two abutments and one joint");
    auto il = [&](double x) {
      if (x >= 0 && x <= L) return x * (L * L - x * x) / (6 * EI * L);
      const double s = x - (L + gap);
      if (s >= 0 && s <= L) return (L - s) * (L * L - (L - s) * (L - s)) / (6 * EI * L);
      return 0.0;  // the gap: both deck ends on rigid bearings
    };
    auto F1 = [&](double x) { return (L * L * x * x / 2 - x * x * x * x / 4) / (6 * EI * L); };  // ∫₀ˣ on deck 1
    auto area = [&](double x0, double x1) {
      if (x1 <= x0) return 0.0;
      const double a0 = std::clamp(x0, 0.0, L), a1 = std::clamp(x1, 0.0, L);
      double s = F1(a1) - F1(a0);
      const double b0 = std::clamp(x0 - (L + gap), 0.0, L), b1 = std::clamp(x1 - (L + gap), 0.0, L);
      s += F1(L - b0) - F1(L - b1);  // deck 2 is deck 1 mirrored
      return s;
    };
    const double hand = lm71_hand_max(il, area, 0.0, 2 * L + gap);
    add_check(r, "θ1 + θ2 under LM71 [mrad] (influence lines by hand)", e[1].rotation_rad * 1e3, hand * 1e3, 1e-4);
    // α = 1.33, a classification factor of EN 1991-2 6.3.2(3): the static state is linear in it.
    add_check(r, "θ1 + θ2 under LM71 × 1.33 [mrad]", eurocode::lm71_deck_end_effects(rigid, 1.33)[1].rotation_rad * 1e3,
              1.33 * hand * 1e3, 1e-4);

    const double k = 2e9;
    for (double x : {0.0, L, L + gap, 2 * L + gap})
      b.supports.push_back({x, SupportStiffness::elastic(k), SupportStiffness::free()});
    const std::vector<eurocode::DeckEndEffects> s = eurocode::lm71_deck_end_effects(StructureModel::build(b, std::nullopt));
    // The step w_begin(2) − w_end(1): the line x/(Lk) on deck 1, falling straight from 1/k to −1/k over the
    // gap; deck 2 (the other sign) is not adverse.
    auto il_step = [&](double x) {
      if (x >= 0 && x <= L) return x / (L * k);
      if (x > L && x < L + gap) return (1 - 2 * (x - L) / gap) / k;
      return 0.0;
    };
    auto area_step = [&](double x0, double x1) {
      const double a0 = std::clamp(x0, 0.0, L), a1 = std::clamp(x1, 0.0, L);
      double sum = a1 > a0 ? (a1 * a1 - a0 * a0) / (2 * L * k) : 0.0;
      const double g0 = std::clamp(x0, L, L + gap / 2), g1 = std::clamp(x1, L, L + gap / 2);  // the gap's positive half
      auto G = [&](double x) { return ((x - L) - (x - L) * (x - L) / gap) / k; };
      if (g1 > g0) sum += G(g1) - G(g0);
      return sum;
    };
    add_check(r, "deck-end step under LM71 [mm], bearings k = 2e9 N/m (influence line by hand)", s[1].displacement_m * 1e3,
              lm71_hand_max(il_step, area_step, 0.0, L + gap / 2) * 1e3, 1e-4);
  }
  r.note =
      "The uniform load is applied as nodal loads q·h (q·h/2 at the deck ends, h = 0.5 m): their end rotation is "
      "the uniform load's less (h/L)² ≈ 4e-4 — the 0.04 % of the qL³/12EI and qL³/24EI checks.";
  return r;
}

CaseResult reactions_and_shear() {
  CaseResult r;
  r.purpose =
      "Shear on either side of a point load and the bearing reactions of a simply supported 25 m deck; the "
      "uplift of the far end bearing of a two-span continuous deck loaded on one span.";
  r.reference =
      "Statics: R_A = P(L − a)/L, R_B = Pa/L, V = R_A left of the load and −Pa/L right of it; the three-moment "
      "equation for two equal spans: M_B = −Pa(L² − a²)/(4L²) over the pier, R_C = M_B/L < 0 (uplift), "
      "R_A = P(L − a)/L + M_B/L, R_B = Pa/L − 2M_B/L.";
  r.source = "Beam statics; Clapeyron's three-moment equation (e.g. Timoshenko & Young, Theory of Structures, §9.2)";
  constexpr double EI = 1.0e11, mu = 15000.0;
  const double P = 1e6;
  {
    BridgeInput b;
    b.spans_m = {L};
    b.EI_Nm2 = {EI};
    b.mass_kg_per_m = {mu};
    b.element_m = h;
    const StructureModel m = StructureModel::build(b, std::nullopt);
    const double a = 8.0;
    const std::vector<DeckLoad> loads{{a, P}};
    const Eigen::VectorXd u = solve(m, loads);
    add_check(r, "V [kN] at 3.3 m (left of the load)", m.bridge_shear(u, 3.3) / 1e3, P * (L - a) / L / 1e3, 1e-9);
    add_check(r, "V [kN] at 20.2 m (right of the load)", m.bridge_shear(u, 20.2) / 1e3, -P * a / L / 1e3, 1e-9);
    add_check(r, "jump of V under the load [kN] (= P)", (m.bridge_shear(u, a, true) - m.bridge_shear(u, a)) / 1e3, P / 1e3, 1e-9);
    const std::vector<double> rr = m.support_reactions(u, loads);
    add_check(r, "R_A [kN], P = 1 MN at 8 m", rr.at(0) / 1e3, P * (L - a) / L / 1e3, 1e-9);
    add_check(r, "R_B [kN]", rr.at(1) / 1e3, P * a / L / 1e3, 1e-9);
  }
  {
    BridgeInput b;
    b.spans_m = {L, L};
    b.EI_Nm2 = {EI, EI};
    b.mass_kg_per_m = {mu, mu};
    b.element_m = h;
    const StructureModel m = StructureModel::build(b, std::nullopt);
    const double a = 10.0;
    const std::vector<DeckLoad> loads{{a, P}};
    const Eigen::VectorXd u = solve(m, loads);
    const double MB = -P * a * (L * L - a * a) / (4 * L * L);
    const std::vector<double> rr = m.support_reactions(u, loads);
    add_check(r, "2 × 25 m continuous, P at 10 m: R_C [kN] (uplift)", rr.at(2) / 1e3, MB / L / 1e3, 1e-9);
    add_check(r, "2 × 25 m continuous: R_A [kN]", rr.at(0) / 1e3, (P * (L - a) / L + MB / L) / 1e3, 1e-9);
    add_check(r, "2 × 25 m continuous: R_B [kN] (pier)", rr.at(1) / 1e3, (P * a / L - 2 * MB / L) / 1e3, 1e-9);
    add_check(r, "2 × 25 m continuous: M_B [kN·m] over the pier", m.bridge_moment(u, L) / 1e3, MB / 1e3, 1e-9);
    add_check(r, "2 × 25 m continuous: jump of V over the pier [kN] (= R_B)",
              (m.bridge_shear(u, L) - m.bridge_shear(u, L, true)) / 1e3, rr.at(1) / 1e3, 1e-9);
  }
  return r;
}

// ---- An independent static model of two simply supported decks under a continuous rail (written apart
// from engine/structure.cpp): one dense stiffness matrix over the rail's and decks' (w, θ), each sleeper's
// pad, ballast and sub-ballast condensed into one spring in series from the rail node to the ground or the
// deck — to the deck's cubic at the sleeper's x on a deck, to the straight line between the two deck ends
// over the gap. Rigid bearings at the deck ends, rail clamped at both ends, no transitions. ----
struct ReferenceChain {
  double x0 = 0.0, rail_h = 0.0;
  int n_rail = 0, n_deck = 0;  // nodes of the rail, of one deck
  int rail_w(int i) const { return 2 * i; }
  int deck_dof(int d, int i, int k) const { return 2 * n_rail + 2 * (d * n_deck + i) + k; }
  double deck_x(int d, int i) const { return d * (L + gap) + i * h; }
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
      const int e = std::min(c.n_deck - 2, static_cast<int>((x - a) / h));
      const double xi = (x - c.deck_x(d, e)) / h;
      const double N[4] = {1 - 3 * xi * xi + 2 * xi * xi * xi, h * (xi - 2 * xi * xi + xi * xi * xi),
                           3 * xi * xi - 2 * xi * xi * xi, h * (xi * xi * xi - xi * xi)};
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

CaseResult track_coupling() {
  CaseResult r;
  r.purpose =
      "Two simply supported 25 m decks (EI 1e11 N·m², joint gap 0.1 m) under the continuous zhai2004 track, a "
      "200 kN static wheel load on the rail at 12.45 m (deck 1): the rail and ballast carry part of it over the "
      "joint, so the unloaded deck 2 moves too (it rises here, by a fraction of a micrometre: the rail lifts beyond "
      "the load); a sleeper stands over the gap.";
  r.reference =
      "An independent dense static FE of the same chain written in verification/viaducts.cpp: rail and deck "
      "Hermite beams, each sleeper's pad, ballast and sub-ballast as one spring in series to the deck's cubic "
      "(or, over the gap, to the straight line between the two deck ends, or to the ground), rigid bearings, "
      "rail clamped at its ends; solved by LDLᵀ.";
  r.source =
      "Euler–Bernoulli beam FE (e.g. Przemieniecki, Theory of Matrix Structural Analysis, §5); track data: Zhai et al. "
      "2004 (the zhai2004 preset); the model of tests/engine/test_viaduct.cpp";
  constexpr double EI = 1.0e11;
  TrackInput t = track_preset("zhai2004");
  t.end_transition_m = 0.0;
  t.approach_m = 10.35;  // a sleeper then falls at x = 25.05, over the joint gap [25, 25.1]
  t.after_m = 10.0;
  const StructureModel m = StructureModel::build(chain(2, EI, 15000.0), t);
  const double P = 2e5;
  ReferenceChain c;
  c.x0 = -t.approach_m;
  c.rail_h = t.sleeper_spacing_m / 3;
  const int gaps = static_cast<int>(std::ceil((t.approach_m + 2 * L + gap + t.after_m) / t.sleeper_spacing_m - 1e-9));
  c.n_rail = 3 * gaps + 1;
  c.n_deck = static_cast<int>(std::lround(L / h)) + 1;
  const int n = 2 * c.n_rail + 4 * c.n_deck;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e + 1 < c.n_rail; ++e) add_beam_element(K, {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3}, t.rail_EI_Nm2, c.rail_h);
  for (int d = 0; d < 2; ++d)
    for (int e = 0; e + 1 < c.n_deck; ++e)
      add_beam_element(K, {c.deck_dof(d, e, 0), c.deck_dof(d, e, 1), c.deck_dof(d, e + 1, 0), c.deck_dof(d, e + 1, 1)}, EI, h);
  const double k_series =
      1.0 / (1.0 / t.pad_stiffness_N_per_m + 1.0 / t.ballast_stiffness_N_per_m + 1.0 / t.subballast_stiffness_N_per_m);
  bool one_in_gap = false;
  for (int i = 0; i < c.n_rail; i += 3) {
    const double x = c.x0 + i * c.rail_h;
    std::vector<std::pair<int, double>> terms{{c.rail_w(i), 1.0}};
    for (auto [dof, w] : below(c, x)) terms.push_back({dof, -w});
    one_in_gap = one_in_gap || (x > L && x < L + gap);
    for (auto [p, wp] : terms)
      for (auto [q, wq] : terms) K(p, q) += k_series * wp * wq;
  }
  if (!one_in_gap) throw std::runtime_error("the reference has no sleeper over the gap");
  std::vector<int> fixed{0, 1, 2 * (c.n_rail - 1), 2 * (c.n_rail - 1) + 1};
  for (int d = 0; d < 2; ++d) fixed.push_back(c.deck_dof(d, 0, 0)), fixed.push_back(c.deck_dof(d, c.n_deck - 1, 0));
  for (int dof : fixed) {
    K.row(dof).setZero();
    K.col(dof).setZero();
    K(dof, dof) = 1.0;
  }
  const int load_node = static_cast<int>(std::lround((12.45 - c.x0) / c.rail_h));  // a rail node on deck 1
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  f[c.rail_w(load_node)] = -P;
  const Eigen::VectorXd ref = K.ldlt().solve(f);

  Eigen::VectorXd fe = Eigen::VectorXd::Zero(m.n_dofs());
  add_axle_loads(m, {{0.0, P}}, c.x0 + load_node * c.rail_h, fe);
  const Eigen::VectorXd u = static_displacement(m, fe);
  const int mid = (c.n_deck - 1) / 2;
  const std::vector<DeckEnds> ends = m.deck_ends(u);
  for (int d = 0; d < 2; ++d) {
    const std::string deck = "deck " + std::to_string(d + 1);
    add_check(r, deck + ": w(L/2) [mm]", w_at(m, u, deck_start(d) + L / 2) * 1e3, ref[c.deck_dof(d, mid, 0)] * 1e3, 1e-6);
    add_check(r, deck + ": θ at its first end [mrad]", ends[d].theta_begin_rad * 1e3, ref[c.deck_dof(d, 0, 1)] * 1e3, 1e-6);
  }
  const int over_gap = static_cast<int>(std::lround((25.05 - c.x0) / c.rail_h));
  add_check(r, "rail w over the gap, x = 25.05 m [mm]",
            beam_field_at(m.rail_beam(), 25.05, BeamField::displacement).evaluate(u) * 1e3, ref[c.rail_w(over_gap)] * 1e3, 1e-6);
  r.note = "Deck 2 carries none of the load but deflects " + std::to_string(ref[c.deck_dof(1, mid, 0)] * 1e3) +
           " mm (up positive) in the reference: the coupling is in both models.";
  return r;
}

}  // namespace

std::vector<VerificationCase> viaduct_cases() {
  return {
      {"viaduct.three_decks_hslm", "Three bare 25 m decks under HSLM-A1 at resonance", group, false, three_decks_hslm},
      {"viaduct.joint_rotation_and_step", "θ1 + θ2 and the deck-end step at a joint", group, false, joint_rotation_and_step},
      {"viaduct.reactions_and_shear", "Support reactions, uplift and shear", group, false, reactions_and_shear},
      {"viaduct.track_coupling", "Two decks coupled by the track vs a dense FE", group, false, track_coupling},
  };
}

}  // namespace viaduct::verification
