// Issue 39: a chain of three simply supported 25 m decks under HSLM-A moving forces, each deck's
// mid-span response against the same deck analysed alone (a bare viaduct: the decks share nothing, so
// each must read as its own single-span bridge, only later in time).
#include <catch2/catch.hpp>
#include <cmath>

#include "engine/model_checks.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/limits.hpp"
#include "eurocode/trains.hpp"

using namespace viaduct;

TEST_CASE("Three simply supported decks under HSLM-A1 read as each deck alone, within 1 %", "[eurocode][viaduct]") {
  constexpr double L = 25.0, gap = 0.1, mu = 15000.0, zeta = 0.02;
  const std::vector<double> EI{4.0e10, 5.5e10, 4.0e10};  // deck 2 stiffer: its own Rayleigh fit and response
  BridgeInput chain;
  chain.spans_m.assign(3, L);
  chain.EI_Nm2 = EI;
  chain.mass_kg_per_m.assign(3, mu);
  chain.deck_spans = {1, 1, 1};
  chain.joint_gap_m = gap;
  chain.damping_ratio = zeta;
  chain.element_m = 0.5;
  // Near resonance of decks 1 and 3: n0 = π/(2L²)·√(EI/μ) = 4.10 Hz, v = n0·D = 4.10 × 18 m.
  const double n0 = M_PI / (2 * L * L) * std::sqrt(EI[0] / mu);
  const double v = n0 * 18.0;
  PassageInput in;
  in.bridge = chain;
  in.axles = eurocode::hslm_a_axles(1);
  in.speed_m_per_s = v;
  in.solver.dt_s = fe_step_s(bare_deck_cutoff_hz(chain));
  in.solver.free_vibration_s = 0.5;
  for (int d = 0; d < 3; ++d) in.outputs.sections_m.push_back(d * (L + gap) + L / 2);
  const StructureModel viaduct = StructureModel::build(chain, std::nullopt);
  REQUIRE(viaduct.deck_rayleigh().size() == 3);
  const PassageResult r = run_moving_force_passage(viaduct, in, false);

  for (int d = 0; d < 3; ++d) {
    PassageInput one = in;
    one.bridge = deck_alone(chain, d);
    one.outputs.sections_m = {L / 2};
    // The chain's deck d keeps vibrating while the train crosses the decks after it.
    one.solver.free_vibration_s = in.solver.free_vibration_s + (2 - d) * (L + gap) / v;
    const StructureModel alone = StructureModel::build(one.bridge, std::nullopt);
    const PassageResult ra = run_moving_force_passage(alone, one, false);
    INFO("deck " << d + 1 << ": in the chain " << r.sections[d].max_abs_acceleration_ms2 << " m/s², "
                 << r.sections[d].max_abs_displacement_m << " m; alone " << ra.sections[0].max_abs_acceleration_ms2 << " m/s², "
                 << ra.sections[0].max_abs_displacement_m << " m");
    CHECK(viaduct.deck_rayleigh()[d].alpha_per_s == Approx(alone.rayleigh().alpha_per_s).epsilon(1e-12));
    CHECK(r.sections[d].max_abs_acceleration_ms2 == Approx(ra.sections[0].max_abs_acceleration_ms2).epsilon(0.01));
    CHECK(r.sections[d].max_abs_displacement_m == Approx(ra.sections[0].max_abs_displacement_m).epsilon(0.01));
    CHECK(r.sections[d].max_bending_moment_Nm == Approx(ra.sections[0].max_bending_moment_Nm).epsilon(0.01));
  }
  // The resonant decks answer far above the static: the check is not between two zeros.
  CHECK(r.sections[0].max_abs_acceleration_ms2 > 2.0);
  CHECK(r.sections[0].max_abs_acceleration_ms2 > 1.5 * r.sections[1].max_abs_acceleration_ms2);
}

TEST_CASE("The deck-end displacement of EN 1991-2 6.5.4.5.2 is checked only against a limit given with its source",
          "[eurocode][viaduct]") {
  using namespace viaduct::eurocode;
  // No default: the clause's values are unconfirmed in the stored sources.
  const Verdict none = check_deck_end_displacement(1.5e-3, DeckEnd::between_decks);
  CHECK(none.status == CheckStatus::not_checked);
  CHECK(none.value == Approx(1.5e-3));
  CHECK(none.limit_unverified);
  CHECK(none.note.find("limits.deck_end_displacement_m") != std::string::npos);
  DesignLimits l = DesignLimits::recommended();
  l.deck_end_displacement_m = Limit{2e-3, "project rule P-7 (line speed above 160 km/h)", false, true};
  CHECK(check_deck_end_displacement(-1.5e-3, DeckEnd::between_decks, {}, l).status == CheckStatus::pass);
  CHECK(check_deck_end_displacement(2.5e-3, DeckEnd::abutment, {}, l).status == CheckStatus::fail);
  CHECK(check_deck_end_displacement(2.5e-3, DeckEnd::abutment, {}, l).limit_source ==
        "project rule P-7 (line speed above 160 km/h)");
  const PlausibleRange r = plausible_range("deck_end_displacement_m");
  CHECK(r.lo <= 2e-3);
  CHECK(r.hi >= 3e-3);
  CHECK(r.hi < 1.0);  // 2 typed for 2 mm is refused
  // The limit without a value has no place in summary.json.
  CHECK_FALSE(to_json(DesignLimits::recommended()).contains("deck_end_displacement_m"));
}

TEST_CASE("theta1 + theta2 of two decks under LM71's 80 kN/m is qL³/12EI, checked against 10e-3 rad", "[eurocode][viaduct]") {
  using namespace viaduct::eurocode;
  BridgeInput b;
  b.spans_m = {25.0, 25.0};
  b.EI_Nm2 = {4.0e10, 4.0e10};
  b.mass_kg_per_m = {15000.0, 15000.0};
  b.deck_spans = {1, 1};
  b.joint_gap_m = 0.1;
  b.element_m = 0.5;
  const StructureModel m = StructureModel::build(b, std::nullopt);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
  const double q = 80e3;
  const BeamMesh& deck = m.bridge_beam();
  for (int e = 0; e < deck.n_elements(); ++e) {
    if (deck.is_joint(e)) continue;
    const double mid = 0.5 * (deck.node_x[e] + deck.node_x[e + 1]);
    add_axle_loads(m, {{0.0, q * (deck.node_x[e + 1] - deck.node_x[e])}}, mid, f);
  }
  const Eigen::VectorXd u = static_displacement(m, f);
  const double theta12 = m.joint_states(u).at(0).rotation_rad;
  // Element-midpoint loads stand for the uniform load within (h/L)² of its end rotation.
  CHECK(theta12 == Approx(q * std::pow(25.0, 3) / (12 * 4.0e10)).epsilon(1e-3));  // 2.6e-3 rad
  const Verdict v = check_end_rotation(theta12, DeckEnd::between_decks);
  CHECK(v.id == "end_rotation_between_decks");
  CHECK(v.status == CheckStatus::pass);
  CHECK(v.utilisation == Approx(theta12 / 10e-3));
}

namespace {
// LM71 (4 × 250 kN at 1.6 m, 80 kN/m beyond 0.8 m of the outer forces) over an influence line that is
// nowhere negative: the group's first force at a, scanned in steps of 1 cm, the uniform load everywhere
// but [a − 0.8, a + 5.6]. il(x) the line, area(x0, x1) its integral (closed form).
template <class IL, class Area>
double lm71_hand_max(IL il, Area area, double x_begin, double x_end) {
  double best = 0.0;
  for (double a = x_begin - 6.4; a <= x_end + 0.8; a += 0.01) {
    double e = 0.0;
    for (int k = 0; k < 4; ++k) e += 250e3 * il(a + 1.6 * k);
    e += 80e3 * (area(x_begin, x_end) - area(std::max(x_begin, a - 0.8), std::min(x_end, a + 5.6)));
    best = std::max(best, e);
  }
  return best;
}
}  // namespace

TEST_CASE("LM71 at a joint: theta1 + theta2 and the deck-end step against simply supported influence lines",
          "[eurocode][viaduct]") {
  constexpr double L = 25.0, gap = 0.1, EI = 4.0e10;
  BridgeInput b;
  b.spans_m = {L, L};
  b.EI_Nm2 = {EI, EI};
  b.mass_kg_per_m = {15000.0, 15000.0};
  b.deck_spans = {1, 1};
  b.joint_gap_m = gap;
  b.element_m = 0.5;
  const StructureModel rigid = StructureModel::build(b, std::nullopt);
  const std::vector<eurocode::DeckEndEffects> e = eurocode::lm71_deck_end_effects(rigid);
  REQUIRE(e.size() == 3);  // two abutments and the joint
  CHECK(e[0].abutment);
  CHECK(e[1].left_deck == 0);
  CHECK(e[2].abutment);
  // θ₁ + θ₂ for a unit load at x: on deck 1 x(L² − x²)/(6EIL), on deck 2 (b from its far end) b(L² − b²)/(6EIL).
  auto il = [&](double x) {
    if (x >= 0 && x <= L) return x * (L * L - x * x) / (6 * EI * L);
    const double s = x - (L + gap);
    if (s >= 0 && s <= L) return (L - s) * (L * L - (L - s) * (L - s)) / (6 * EI * L);
    return 0.0;  // the gap: both deck ends on rigid bearings
  };
  auto F1 = [&](double x) { return (L * L * x * x / 2 - x * x * x * x / 4) / (6 * EI * L); };  // ∫₀ˣ on deck 1
  auto area = [&](double x0, double x1) {
    if (x1 <= x0) return 0.0;
    double s = 0.0;
    const double a0 = std::clamp(x0, 0.0, L), a1 = std::clamp(x1, 0.0, L);
    s += F1(a1) - F1(a0);
    const double b0 = std::clamp(x0 - (L + gap), 0.0, L), b1 = std::clamp(x1 - (L + gap), 0.0, L);
    s += F1(L - b0) - F1(L - b1);  // deck 2 is deck 1 mirrored
    return s;
  };
  const double hand = lm71_hand_max(il, area, 0.0, 2 * L + gap);
  INFO("theta1 + theta2: FE " << e[1].rotation_rad << " rad, hand " << hand << " rad");
  CHECK(e[1].rotation_rad == Approx(hand).epsilon(1e-5));
  CHECK(e[1].rotation_rad > 80e3 * std::pow(L, 3) / (12 * EI));  // more than the uniform load alone
  CHECK(e[1].displacement_m < 1e-12);                            // rigid bearings
  // The abutment reads as the deck alone (the modal solver's basis of one deck).
  const StructureModel one = StructureModel::build(deck_alone(b, 0), std::nullopt);
  eurocode::ModalBasisOptions bo;
  bo.n_modes = 2;
  const eurocode::ModalBasis basis = eurocode::build_modal_basis(one, bo);
  CHECK(e[0].rotation_rad == Approx(eurocode::lm71_static_rotation_rad(basis, 0.0)).epsilon(1e-9));

  // Elastic bearings k at the deck ends: the step w_begin(2) − w_end(1) has the line x/(Lk) on deck 1 (and
  // its mirror image, of the other sign, on deck 2): the adverse part is one deck.
  const double k = 2e9;
  for (double x : {0.0, L, L + gap, 2 * L + gap})
    b.supports.push_back({x, SupportStiffness::elastic(k), SupportStiffness::free()});
  const StructureModel elastic = StructureModel::build(b, std::nullopt);
  const std::vector<eurocode::DeckEndEffects> s = eurocode::lm71_deck_end_effects(elastic);
  // Over the gap a load is shared by the two deck ends: the line falls straight from 1/k to −1/k.
  auto il_step = [&](double x) {
    if (x >= 0 && x <= L) return x / (L * k);
    if (x > L && x < L + gap) return (1 - 2 * (x - L) / gap) / k;
    return 0.0;  // deck 2 (the other sign) is not adverse
  };
  auto area_step = [&](double x0, double x1) {
    const double a0 = std::clamp(x0, 0.0, L), a1 = std::clamp(x1, 0.0, L);
    double s = a1 > a0 ? (a1 * a1 - a0 * a0) / (2 * L * k) : 0.0;
    const double g0 = std::clamp(x0, L, L + gap / 2), g1 = std::clamp(x1, L, L + gap / 2);  // the gap's positive half
    auto G = [&](double x) { return ((x - L) - (x - L) * (x - L) / gap) / k; };
    if (g1 > g0) s += G(g1) - G(g0);
    return s;
  };
  const double hand_step = lm71_hand_max(il_step, area_step, 0.0, L + gap / 2);
  INFO("step: FE " << s[1].displacement_m << " m, hand " << hand_step << " m");
  CHECK(s[1].displacement_m == Approx(hand_step).epsilon(1e-5));  // ≈ 0.75 mm
}

TEST_CASE("Under a track the decks of a viaduct answer a little differently than each deck alone", "[eurocode][viaduct][track]") {
  // The track's coupling of the decks (the effect the FE and interaction groups show): the middle of three
  // 25 m decks near resonance under HSLM-A1 as moving forces, in the chain and alone under the same track.
  constexpr double L = 25.0, EI = 4.0e10, mu = 15000.0;
  BridgeInput chain;
  chain.spans_m.assign(3, L);
  chain.EI_Nm2.assign(3, EI);
  chain.mass_kg_per_m.assign(3, mu);
  chain.deck_spans = {1, 1, 1};
  chain.joint_gap_m = 0.1;
  chain.damping_ratio = 0.02;
  chain.element_m = 0.5;
  TrackInput t = track_preset("zhai2004");
  const double v = M_PI / (2 * L * L) * std::sqrt(EI / mu) * 18.0;
  PassageInput in;
  in.bridge = chain;
  in.track = t;
  in.axles = eurocode::hslm_a_axles(1);
  in.speed_m_per_s = v;
  in.solver.dt_s = fe_step_s(bare_deck_cutoff_hz(chain));
  in.outputs.sections_m = {L + 0.1 + L / 2};
  const PassageResult r = run_moving_force_passage(StructureModel::build(chain, t), in, false);
  PassageInput one = in;
  one.bridge = deck_alone(chain, 1);
  one.outputs.sections_m = {L / 2};
  one.solver.free_vibration_s = (L + 0.1) / v;
  const PassageResult ra = run_moving_force_passage(StructureModel::build(one.bridge, t), one, false);
  const double chain_a = r.sections[0].max_abs_acceleration_ms2, alone_a = ra.sections[0].max_abs_acceleration_ms2;
  const double chain_w = r.sections[0].max_abs_displacement_m, alone_w = ra.sections[0].max_abs_displacement_m;
  INFO("middle deck: in the chain " << chain_a << " m/s², " << chain_w << " m; alone " << alone_a << " m/s², " << alone_w
                                    << " m");
  CHECK(std::abs(chain_a / alone_a - 1) > 1e-4);  // the neighbours are felt through the rail and ballast
  CHECK(std::abs(chain_a / alone_a - 1) < 0.2);   // but a deck stays mostly itself
  CHECK(std::abs(chain_w / alone_w - 1) < 0.1);
}

TEST_CASE("On a direct-fastening deck theta1 + theta2 is checked only against a limit the campaign gives",
          "[eurocode][viaduct]") {
  using namespace viaduct::eurocode;
  // EN 1990 A2.4.4.2.3 leaves the limit to the authority; the 10e-3 rad default is a ballasted-track rule.
  DesignLimits limits = DesignLimits::recommended();
  Verdict v = check_end_rotation(4e-3, DeckEnd::between_decks, {}, limits);
  REQUIRE(v.status == CheckStatus::pass);
  Verdict ballasted = v;
  end_rotation_for_track(ballasted, TrackForm::ballasted, DeckEnd::between_decks, limits);
  CHECK(ballasted.status == CheckStatus::pass);
  end_rotation_for_track(v, TrackForm::direct_fastening, DeckEnd::between_decks, limits);
  CHECK(v.status == CheckStatus::not_checked);
  CHECK(v.note.find("limits.end_rotation_between_decks_rad") != std::string::npos);
  // A given limit is checked, whatever the track: 4e-3 rad against 3e-3 fails.
  limits.end_rotation_between_decks_rad.value = 3e-3;
  limits.end_rotation_between_decks_rad.overridden = true;
  Verdict given = check_end_rotation(4e-3, DeckEnd::between_decks, {}, limits);
  end_rotation_for_track(given, TrackForm::direct_fastening, DeckEnd::between_decks, limits);
  CHECK(given.status == CheckStatus::fail);
}
