// The modal solver on a deck with torsion (issue 40): its basis keeps the torsional modes beside the bending
// ones (n0 and n3 the bending modes'), the loads stand on the loaded track's line at e (a force and a torque
// P·e) and the deck is read there, w + e·θ. Against the closed-form frequencies, the FE moving-force solver
// on the same bare deck (which loads and reads it so, engine/passage.cpp) and the deck's own bending read on
// its axis (the bare deck's bending and twist are uncoupled, so the planar deck's modal run is its axis).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "eurocode/filter.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/trains.hpp"

using namespace viaduct;
using namespace viaduct::eurocode;

namespace {
// The double-track 25 m deck of examples/double_track_torsion.json: n0 = (π/2L²)·√(EI/μ) = 4 Hz in bending,
// n_T = (1/2L)·√(GJ/I_p) = 6 Hz in torsion, tracks at ±2.35 m, track 1 loaded.
constexpr double L = 25.0, EI = 3.8e10, mu = 15000.0, GJ = 1.35e10, Ip = 1.5e5, e = 2.35;

BridgeInput torsion_deck(bool torsion, double zeta = 0.01, double element_m = 0.5) {
  BridgeInput b;
  b.spans_m = {L};
  b.EI_Nm2 = {EI};
  b.mass_kg_per_m = {mu};
  b.damping_ratio = zeta;
  b.element_m = element_m;
  b.rayleigh_mode_i = 1, b.rayleigh_mode_j = 3;
  if (torsion) {
    b.GJ_Nm2 = {GJ};
    b.torsional_inertia_kgm2_per_m = {Ip};
    b.track_eccentricity_m = {-e, e};
    b.loaded_track = 1;
  }
  return b;
}

std::vector<double> history_column(const PassageResult& r, const std::string& prefix) {
  const auto& cols = r.history.columns;
  std::size_t c = 0;
  while (c < cols.size() && cols[c].rfind(prefix, 0) != 0) ++c;
  REQUIRE(c < cols.size());
  std::vector<double> out;
  for (std::size_t row = 0; row < r.history.n_rows(); ++row) out.push_back(r.history.values[row * cols.size() + c]);
  return out;
}
}  // namespace

TEST_CASE("Modal basis of a deck with torsion keeps bending and torsional modes to the cut-off", "[eurocode][modal][torsion]") {
  const StructureModel m = StructureModel::build(torsion_deck(true, 0.0), std::nullopt);
  ModalBasisOptions bo;
  const ModalBasis b = build_modal_basis(m, bo);
  const double n0 = M_PI / (2 * L * L) * std::sqrt(EI / mu), nT = std::sqrt(GJ / Ip) / (2 * L);
  // n0 and n3 are the bending modes' (the first mode here is bending; see below for a deck twisting first).
  CHECK(b.n0_hz == Approx(n0).epsilon(1e-3));
  CHECK(b.n3_hz == Approx(9 * n0).epsilon(2e-3));
  CHECK(b.n3_torsion_hz == Approx(3 * nT).epsilon(2e-3));
  CHECK(b.cutoff_hz == Approx(acceleration_cutoff_hz(b.n0_hz, std::max(b.n3_hz, b.n3_torsion_hz))));
  REQUIRE(b.torsional.size() == static_cast<std::size_t>(b.n_modes()));
  // Every mode of either kind below the cut-off: bending n²·n0 (n = 1, 2, 3) and torsional k·n_T, the linear
  // twist elements of h = 0.5 m reading k·n_T high by about (kπh/L)²/12 (consistent mass).
  int bending = 0, torsional = 0;
  for (int k = 0; k < b.n_modes(); ++k) {
    const double f = b.frequencies_hz[static_cast<std::size_t>(k)];
    if (b.torsional[static_cast<std::size_t>(k)]) {
      ++torsional;
      CHECK(f == Approx(torsional * nT).epsilon(std::pow(torsional * M_PI * 0.5 / L, 2) / 12 + 1e-4));
    } else {
      ++bending;
      CHECK(f == Approx(bending * bending * n0).epsilon(3e-3));
    }
  }
  CHECK(bending == 3);
  CHECK(torsional >= 5);  // 6 n_T = 36 Hz lies at the cut-off 9 n0 = 36 Hz: its FE mode (36.2 Hz) just above
  // As many as the model has below the cut-off, counted on its own eigenpairs.
  const ModalResult all = compute_modes(m.stiffness(), m.mass(), 40);
  CHECK(std::count_if(all.frequencies_hz.begin(), all.frequencies_hz.end(), [&](double f) { return f <= b.cutoff_hz; }) ==
        b.n_modes());
  CHECK(b.n_torsional_modes() == torsional);

  // A deck twisting below its bending (GJ / 9: n_T = 2 Hz < n0): n0 stays the bending mode's.
  BridgeInput soft = torsion_deck(true, 0.0);
  soft.GJ_Nm2 = {GJ / 9};
  const StructureModel ms = StructureModel::build(soft, std::nullopt);
  const ModalBasis bs = build_modal_basis(ms, bo);
  REQUIRE(bs.torsional.front() == 1);
  CHECK(bs.frequencies_hz.front() == Approx(nT / 3).epsilon(3e-3));
  CHECK(bs.n0_hz == Approx(n0).epsilon(1e-3));
  CHECK(bs.n3_hz == Approx(9 * n0).epsilon(2e-3));
  // n_modes keeps the n lowest of either kind.
  ModalBasisOptions five;
  five.n_modes = 5;
  const ModalBasis b5 = build_modal_basis(ms, five);
  CHECK(b5.n_modes() == 5);
  CHECK(b5.n0_hz == Approx(n0).epsilon(1e-3));
}

TEST_CASE("Modal solver on a deck with torsion matches the FE moving-force solver under the loaded track",
          "[eurocode][modal][torsion]") {
  // HSLM-A1 (D = 18 m) at 195 km/h: the second-order torsional resonance n_T·D/2 = 194 km/h.
  const StructureModel m = StructureModel::build(torsion_deck(true), std::nullopt);
  const auto axles = hslm_a_axles(1);
  const double v = 195.0 / 3.6, dt = 5e-4;
  PassageInput in;
  in.bridge = m.bridge_input();
  in.axles = axles;
  in.speed_m_per_s = v;
  in.solver.dt_s = dt;
  in.solver.free_vibration_s = 0.5;
  in.outputs.sections_m = {L / 2, L / 4};
  const PassageResult fe = run_moving_force_passage(m, in, true);

  ModalBasisOptions bo;
  bo.damping = ModalDamping::rayleigh_of_model;  // the FE model's α, β on every mode, bending and twist alike
  ModalRunOptions o;
  o.sections_m = in.outputs.sections_m;
  o.dt_s = dt;
  o.free_vibration_s = 0.5;
  o.keep_history = true;
  o.lines_m = {e, -e, 0.0};  // the loaded track itself, the other track, the axis
  const ModalBasis b = build_modal_basis(m, bo);
  REQUIRE(b.n_torsional_modes() >= 3);
  const ModalPassageResult md = run_modal_passage(b, axles, v, o);
  CHECK(md.steps == fe.steps);
  // The FE history holds every mode of the model; the modal solver keeps those to 150 Hz; both band-limited
  // at the cut-off with the same zero-phase filter (as the campaign reads the FE groups).
  ModalBasisOptions bo150 = bo;
  bo150.cutoff_hz = 150.0;
  const ModalBasis b150 = build_modal_basis(m, bo150);
  const ModalPassageResult ma = run_modal_passage(b150, axles, v, o);
  const BandLimit lp{b.cutoff_hz, 1.0 / dt};
  for (std::size_t s = 0; s < 2; ++s) {
    const std::string x = s == 0 ? "12.5" : "6.25";
    INFO("x = " << x);
    CHECK(md.sections[s].max_abs_displacement_m == Approx(fe.sections[s].max_abs_displacement_m).epsilon(0.01));
    const double a_fe = max_abs(band_limited(history_column(fe, "a_ms2@x=" + x), lp));
    const double a_md = max_abs(band_limited(ma.history.acceleration_ms2[s], lp));
    INFO("FE " << a_fe << ", modal to 150 Hz " << a_md << ", modal to the cut-off " << md.sections[s].max_abs_acceleration_ms2);
    CHECK(a_md == Approx(a_fe).epsilon(0.01));
    // The campaign's modal reading (the modes to the cut-off, unfiltered) within 2 % of the FE's at mid-span;
    // at L/4 the sixth torsional mode (36.2 Hz, sin(6π/4) = −1 there) lies just above the cut-off (36.0 Hz):
    // the truncation drops it, the zero-phase filter passes part of it.
    if (s == 0) CHECK(md.sections[s].max_abs_acceleration_ms2 == Approx(a_fe).epsilon(0.02));
    // The lines: on the loaded track the section's own reading.
    REQUIRE(md.sections[s].line_acceleration_ms2.size() == 3);
    CHECK(md.sections[s].line_acceleration_ms2[0] == Approx(md.sections[s].max_abs_acceleration_ms2).epsilon(1e-12));
  }
  CHECK(md.sections[0].max_abs_acceleration_ms2 > 2.5);  // the torsional resonance (about 3 m/s²)

  // The axis of the deck with torsion is the planar deck's (uncoupled on the bare deck; the same bending modes
  // to the same cut-off, 9 n0 = 36 Hz > 3 n_T): the loaded track reads far more, the torsion governs.
  const StructureModel flat = StructureModel::build(torsion_deck(false), std::nullopt);
  ModalRunOptions of = o;
  of.lines_m.clear();
  const ModalBasis bf = build_modal_basis(flat, bo);
  CHECK(bf.cutoff_hz == Approx(b.cutoff_hz).epsilon(1e-9));
  const ModalPassageResult mf = run_modal_passage(bf, axles, v, of);
  CHECK(md.sections[0].line_acceleration_ms2[2] == Approx(mf.sections[0].max_abs_acceleration_ms2).epsilon(1e-6));
  CHECK(mf.sections[0].max_abs_acceleration_ms2 < 0.6 * md.sections[0].max_abs_acceleration_ms2);
  // By symmetry the other track (−e) reads the axis less the twist: the FE's other line, w + y·φ.
  const std::vector<double> a_loaded = history_column(fe, "a_ms2@x=12.5"), phi = history_column(fe, "twist_a_rad_s2@x=12.5");
  std::vector<double> a_other(a_loaded.size());
  for (std::size_t r = 0; r < a_loaded.size(); ++r) a_other[r] = a_loaded[r] - 2 * e * phi[r];
  const double other_fe = max_abs(band_limited(a_other, lp));
  CHECK(md.sections[0].line_acceleration_ms2[1] == Approx(other_fe).epsilon(0.02));
  // Lines need a deck with torsion.
  of.lines_m = {1.0};
  CHECK_THROWS_AS(run_modal_passage(bf, axles, v, of), std::invalid_argument);
}

TEST_CASE("A viaduct of decks with torsion: each deck's bending and torsional modes on the chain", "[eurocode][modal][torsion]") {
  // Two equal decks with a 0.1 m joint: the basis holds each deck's modes (build_deck_modal_basis), twist DOFs
  // placed on the chain's, and a passage reads deck 1 as the deck alone (the bare decks share no DOF).
  BridgeInput chain = torsion_deck(true);
  chain.spans_m = {L, L};
  chain.EI_Nm2 = {EI, EI};
  chain.mass_kg_per_m = {mu, mu};
  chain.GJ_Nm2 = {GJ, GJ};
  chain.torsional_inertia_kgm2_per_m = {Ip, Ip};
  chain.deck_spans = {1, 1};
  chain.joint_gap_m = 0.1;
  const StructureModel mc = StructureModel::build(chain, std::nullopt);
  const StructureModel m1 = StructureModel::build(torsion_deck(true), std::nullopt);
  ModalBasisOptions bo;
  bo.damping_ratio = 0.01;
  const ModalBasis bc = build_deck_modal_basis(mc, bo), b1 = build_modal_basis(m1, bo);
  CHECK(bc.n_modes() == 2 * b1.n_modes());
  CHECK(bc.n_torsional_modes() == 2 * b1.n_torsional_modes());
  CHECK(bc.n3_torsion_hz == Approx(b1.n3_torsion_hz).epsilon(1e-9));
  ModalRunOptions o;
  o.sections_m = {L / 2};
  o.lines_m = {-e};
  const auto axles = hslm_a_axles(1);
  const ModalPassageResult rc = run_modal_passage(bc, axles, 195 / 3.6, o), r1 = run_modal_passage(b1, axles, 195 / 3.6, o);
  CHECK(rc.dt_s == Approx(r1.dt_s).epsilon(1e-9));
  CHECK(rc.sections[0].max_abs_acceleration_ms2 == Approx(r1.sections[0].max_abs_acceleration_ms2).epsilon(1e-6));
  CHECK(rc.sections[0].line_acceleration_ms2[0] == Approx(r1.sections[0].line_acceleration_ms2[0]).epsilon(1e-6));
  CHECK(rc.sections[0].max_abs_displacement_m == Approx(r1.sections[0].max_abs_displacement_m).epsilon(1e-6));
  CHECK(r1.sections[0].max_abs_acceleration_ms2 > 2.0);  // the torsional resonance
}
