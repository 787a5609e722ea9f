#pragma once
// The fast modal moving-force solver for HSLM / real-train envelopes on the bare bridge.
//
// Modes: the lowest modes of the bare-bridge FE model (engine StructureModel::build(bridge, nullopt):
// any spans, any supports), M-normalised, kept up to the cut-off max(30 Hz, 1.5·n₀, n₃) of EN 1990
// A2.4.4.2.1(4)P [M] — this truncation is the code's frequency limit for deck acceleration.
// Each mode k obeys  q̈ₖ + 2ζₖωₖ q̇ₖ + ωₖ² qₖ = fₖ(t),  fₖ(t) = Σ_axles (−Pⱼ)·φₖ(xⱼ(t))  (w positive up),
// integrated EXACTLY for fₖ piecewise-linear between the samples of a uniform time grid
// (Nigam & Jennings 1969, "Calculation of response spectra from strong-motion earthquake records",
// BSSA 59(2)): the recurrence coefficients are the closed-form free + forced response of the damped
// oscillator to a linear ramp, evaluated once per mode.
// Displacement and moment use the static correction (mode-acceleration method) by default:
//   y(t) = y_static,FE(t) + Σₖ yₖ (qₖ − fₖ/ωₖ²),
// with y_static,FE from exact FE influence lines (K⁻¹ of the same model), so they converge with few
// modes; acceleration is Σₖ φₖ q̈ₖ over the kept modes only.
// Time: t = 0 when the leading axle is at the bridge's left end (x = 0), as in run_moving_force_passage.
// A deck with torsion (issue 40, BridgeInput::has_torsion): the basis holds its bending and its torsional
// modes (uncoupled on the bare deck) up to the cut-off; the loads stand on the loaded track's line at
// e = BeamMesh::eccentricity_m, fₖ = Σ (−Pⱼ)(φₖ,w(xⱼ) + e·φₖ,θ(xⱼ)) (a force P and a torque P·e, as the FE
// solvers load it), and displacement and acceleration are read there too, w + e·θ (the static correction's
// influence lines K⁻¹ of that functional); moments, shear and reactions stay the bending ones.

#include <Eigen/Dense>
#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/model_input.hpp"
#include "engine/structure.hpp"

namespace viaduct::eurocode {

// EN 1990 A2.4.4.2.1(4)P [M]: modes up to the greatest of 30 Hz, 1.5·n₀ and n₃.
double acceleration_cutoff_hz(double n0_hz, double n3_hz);

// A deck's mode is torsional when more than half of its M-norm lies in the deck's twist mass
// (StructureModel::deck_twist_mass; as engine bridge_dominated_modes and campaigns' n_T tell them apart).
bool is_torsional_mode(const StructureModel& model, const Eigen::VectorXd& phi);

enum class ModalDamping {
  uniform,            // the same ζ for every mode (EN 1991-2 Table 6.6 + Δζ practice)
  rayleigh_of_model,  // ζₖ = α/(2ωₖ) + βωₖ/2 with the model's Rayleigh fit (as the FE solver sees it)
};

struct ModalBasisOptions {
  // default: acceleration_cutoff_hz(n₀, n₃) of the model; on a deck with torsion (issue 40)
  // acceleration_cutoff_hz(n₀, max(n₃, n₃,T)), n₃,T its third torsional mode (the campaign's cut-off)
  std::optional<double> cutoff_hz;
  std::optional<int> n_modes;  // keep exactly the n lowest modes instead of a cut-off
  ModalDamping damping = ModalDamping::uniform;
  double damping_ratio = 0.0;  // for ModalDamping::uniform, fraction of critical, 0 <= ζ < 1
  // A viaduct's uniform ζ per deck (issue 39, build_deck_modal_basis), one per deck; empty: damping_ratio on
  // every deck.
  std::vector<double> deck_damping_ratios;
};

// Immutable once built; shared read-only by all threads of an envelope.
struct ModalBasis {
  std::vector<double> frequencies_hz;  // kept modes, ascending
  std::vector<double> omega_rad_s;
  std::vector<double> damping_ratios;
  double n0_hz = 0.0, n3_hz = 0.0;  // first and third bending frequencies of the model
  double cutoff_hz = 0.0;           // the cut-off applied (0 when n_modes was given)
  // A deck with torsion (issue 40): per kept mode 1 where it is torsional (is_torsional_mode), and the third
  // torsional frequency of the model (0 with fewer than three, or on a planar deck, where `torsional` is empty).
  std::vector<char> torsional;
  double n3_torsion_hz = 0.0;
  int n_torsional_modes() const { return static_cast<int>(std::count(torsional.begin(), torsional.end(), 1)); }
  int n_modes() const { return static_cast<int>(frequencies_hz.size()); }
  Eigen::MatrixXd shapes;  // n_dofs × n_modes, φᵀMφ = 1
  // The bridge beam (copied from the model) and the model it came from, for influence lines.
  BeamMesh beam;
  const StructureModel* model = nullptr;  // not owned; must outlive the basis
};

// Throws std::invalid_argument for a model with a track (the modal solver is for the bare bridge) or bad
// options; std::runtime_error if the eigensolver fails.
ModalBasis build_modal_basis(const StructureModel& bare_bridge, const ModalBasisOptions& options);

// The modal basis of a viaduct's bare decks (issue 39): the modal solver runs each deck alone, the usual
// design practice — each deck's modes as the single-deck bridge it is (engine deck_alone), kept by `options`
// deck by deck (its own EN cut-off max(30 Hz, 1.5 n0, n3), its own cutoff_hz, or its own n_modes lowest),
// placed on the chain's DOFs, ascending. The bare decks share no DOF, so a passage over the chain is each
// deck's passage alone (at the time step of the highest mode kept, the time grid starting at the first
// deck); its static correction reads the chain's K, block by block each deck's. n0_hz is the lowest deck's
// n0, n3_hz and cutoff_hz the highest deck's. One deck: build_modal_basis.
ModalBasis build_deck_modal_basis(const StructureModel& bare_bridge, const ModalBasisOptions& options);

enum class LoadDistribution {
  point_axles,
  // EN 1991-2 §6.4.6.4(4) / 6.3.6.1 Figure 6.4 [M, unverified]: each axle spread by the rails over three
  // sleepers as ¼, ½, ¼ of the load at −a, 0, +a (a = sleeper spacing).
  sleeper_spread,
};

struct ModalRunOptions {
  std::vector<double> sections_m;  // deck sections for peaks (x from the left end), at least one
  double dt_s = 0.0;               // 0: 1/(steps_per_period · highest kept frequency)
  double steps_per_period = 20.0;
  double free_vibration_s = 0.0;  // after the last axle leaves the bridge
  LoadDistribution distribution = LoadDistribution::point_axles;
  double sleeper_spacing_m = 0.6;
  bool static_correction = true;  // mode-acceleration correction of displacement and moment
  bool keep_history = false;
  // Issue 39 item 3: max |V| at every section and the reaction at every support (the static correction's
  // influence lines plus the modal series of the rest, as w and M); off, neither is computed.
  bool shear = false;
  bool reactions = false;
  // A deck with torsion (issue 40): further lines y across the deck (m from its axis: the other tracks, the
  // edges) whose vertical acceleration w + y·θ each section also records, in this order
  // (ModalSectionPeaks::line_acceleration_ms2). Refused on a planar deck.
  std::vector<double> lines_m;
};

struct ModalSectionPeaks {
  double x_m = 0.0;
  double max_abs_displacement_m = 0.0;
  double min_displacement_m = 0.0;  // most downward
  double max_abs_acceleration_ms2 = 0.0;
  double max_abs_moment_Nm = 0.0;
  double max_moment_Nm = 0.0;  // sagging positive
  double min_moment_Nm = 0.0;
  // ModalRunOptions::shear: max |V|, over a support the greater of its two sides, elsewhere V(x⁺) (the two
  // differ only while a load stands exactly on the section).
  double max_abs_shear_N = 0.0;
  // ModalRunOptions::lines_m: max |w + y·θ| (acceleration, m/s²) on each line, over the kept modes.
  std::vector<double> line_acceleration_ms2;
};

// A support's vertical force on the deck (N, upward positive; min < 0 is the live load's uplift).
struct ModalSupportPeaks {
  double x_m = 0.0;
  double max_reaction_N = 0.0;
  double min_reaction_N = 0.0;
};

struct ModalHistory {  // one row per step; per section in sections_m order
  std::vector<double> t_s;
  std::vector<std::vector<double>> displacement_m, acceleration_ms2, moment_Nm;
};

struct ModalPassageResult {
  double speed_m_per_s = 0.0;
  double dt_s = 0.0;
  int steps = 0;
  std::vector<ModalSectionPeaks> sections;
  std::vector<ModalSupportPeaks> supports;  // ModalRunOptions::reactions only, supports_of order
  ModalHistory history;                     // empty unless keep_history
};

// One passage of `axles` (offsets >= 0 behind the leading axle) at constant speed.
ModalPassageResult run_modal_passage(const ModalBasis& basis, const std::vector<Axle>& axles, double speed_m_per_s,
                                     const ModalRunOptions& options);

// The passages' run-invariant part for one basis and one set of options — the field tables, the static
// correction's influence lines (a factorisation of K), the shear and reaction probes, the section
// coefficients — built once and shared, read-only from any thread, by every passage run with it. A
// campaign's modal group holds one (issue 41: built again for every passage, it was a tenth of a modal
// campaign's time). Refers to the basis, which must outlive it. Throws as run_modal_passage would.
class ModalPassagePlan {
 public:
  ModalPassagePlan(const ModalBasis& basis, const ModalRunOptions& options);
  ~ModalPassagePlan();
  ModalPassagePlan(const ModalPassagePlan&) = delete;
  ModalPassagePlan& operator=(const ModalPassagePlan&) = delete;
  // run_modal_passage(basis, axles, v, options with keep_history) bit for bit.
  ModalPassageResult run(const std::vector<Axle>& axles, double speed_m_per_s, bool keep_history) const;
  const ModalRunOptions& options() const { return options_; }

 private:
  const ModalBasis& basis_;
  ModalRunOptions options_;
  std::shared_ptr<const void> tables_;  // the solver's own tables (modal_solver.cpp), type-erased
};

// Quasi-static response (FE influence lines, exact for the model) of the train moved across the bridge
// in steps of step_m: peaks at each section. The y_stat of φ'dyn (EN 1991-2 6.4.6.5).
struct StaticPeaks {
  double x_m = 0.0;
  double max_abs_displacement_m = 0.0;
  double max_abs_moment_Nm = 0.0;
  double max_abs_shear_N = 0.0;  // static_train_peaks only: the greater side (issue 39 item 3)
};
std::vector<StaticPeaks> static_train_peaks(const ModalBasis& basis, const std::vector<Axle>& axles,
                                            const std::vector<double>& sections_m, double step_m = 0.05,
                                            LoadDistribution distribution = LoadDistribution::point_axles,
                                            double sleeper_spacing_m = 0.6);

// The supports' reactions (supports_of order) under the train's static loads moved across in steps of
// step_m, as static_train_peaks: the R_stat of φ'dyn for the reactions (issue 39 item 3).
std::vector<ModalSupportPeaks> static_train_reactions(const ModalBasis& basis, const std::vector<Axle>& axles,
                                                      double step_m = 0.05,
                                                      LoadDistribution distribution = LoadDistribution::point_axles,
                                                      double sleeper_spacing_m = 0.6);

// Static peaks of Load Model 71 (EN 1991-2 6.3.2, Figure 6.2 [M, unverified: from memory]): four 250 kN
// point forces 1.6 m apart and 80 kN/m on both sides beyond 0.8 m from the outer forces, the uniform load
// applied only where it is adverse (on the same-sign parts of each influence line), all × α
// (classification factor, 6.3.2(3)). Exact FE influence lines, force group moved in steps of step_m.
std::vector<StaticPeaks> lm71_static_peaks(const ModalBasis& basis, const std::vector<double>& sections_m, double alpha = 1.0,
                                           double step_m = 0.05);
// Max |rotation| (rad) of the deck at x (e.g. an end support) under LM71 × α, static: for the end-rotation
// check of EN 1990 A2.4.4.2.3 (multiply by Φ as that clause requires).
double lm71_static_rotation_rad(const ModalBasis& basis, double x_m, double alpha = 1.0, double step_m = 0.05);

// A viaduct's deck ends under LM71 × α, static (issue 39), on the FE model itself (a bare viaduct, or
// one under its track: the loads then stand on the rail and the track's coupling of the decks is in it):
// at each abutment the max |θ| and |w| of the deck end (the embankment does not move), at each joint the max
// |θ₁ + θ₂| (JointState::rotation_rad) and the max |step| between the two deck ends, each over every
// position of the LM71 group with the uniform load where adverse (as lm71_static_peaks). Multiply by Φ for
// EN 1990 A2.4.4.2.3; the step is the deck-end displacement of EN 1991-2 6.5.4.5.2.
struct DeckEndEffects {
  int left_deck = -1;  // the joint after this deck (0-based); at the first abutment −1, at the last the last deck
  double x_m = 0.0;    // the (left) deck end
  bool abutment = false;
  double rotation_rad = 0.0;
  double displacement_m = 0.0;
};
std::vector<DeckEndEffects> lm71_deck_end_effects(const StructureModel& model, double alpha = 1.0, double step_m = 0.05);

// Deck sections every span/n_per_span inside each span (supports excluded): a default set for envelopes.
std::vector<double> deck_sections(const BridgeInput& bridge, int n_per_span);

// ---- Envelope over trains × speeds (OpenMP over cases; results in a fixed order) ----

struct EnvelopeTrain {
  std::string name;
  std::vector<Axle> axles;
};
std::vector<EnvelopeTrain> hslm_a_envelope_trains();  // HSLM-A1 … A10

struct EnvelopeOptions {
  std::vector<EnvelopeTrain> trains;
  std::vector<double> speeds_m_per_s;
  ModalRunOptions run;          // keep_history is ignored
  int n_threads = 0;            // 0: OpenMP default
  double static_step_m = 0.05;  // for y_stat
};

struct EnvelopeValue {
  double value = 0.0;
  int train = -1;  // index into EnvelopeOptions::trains
  double speed_m_per_s = 0.0;
};

struct SectionEnvelope {
  double x_m = 0.0;
  EnvelopeValue displacement_m;        // max |w|
  EnvelopeValue acceleration_ms2;      // max |a|
  EnvelopeValue moment_Nm;             // max |M|
  EnvelopeValue phi_dyn_displacement;  // max over cases of φ'dyn = max|y_dyn|/y_stat − 1 (from w)
  EnvelopeValue phi_dyn_moment;        // the same from bending moments
};

struct EnvelopeResult {
  std::vector<std::string> train_names;
  std::vector<double> speeds_m_per_s;
  std::vector<std::vector<ModalSectionPeaks>> cases;   // [train * n_speeds + speed][section]
  std::vector<char> present;                           // per case; empty: every case (see envelope_of_cases)
  std::vector<std::vector<StaticPeaks>> static_peaks;  // [train][section]
  // Issue 39 item 3, when the cases hold them (envelope_of_cases' support_cases): per case its supports'
  // reactions, per train their static ones (static_train_reactions).
  std::vector<std::vector<ModalSupportPeaks>> support_cases;    // [case][support]
  std::vector<std::vector<ModalSupportPeaks>> static_supports;  // [train][support]
  std::vector<SectionEnvelope> sections;
  int n_threads = 1;
  double wall_time_s = 0.0;
  bool has(int c) const { return present.empty() || present[static_cast<std::size_t>(c)]; }
  // A case without a result has no peaks to read: asking for them is a logic_error, never zeros.
  const ModalSectionPeaks& at(int train, int speed, int section) const {
    const std::size_t c = static_cast<std::size_t>(train) * speeds_m_per_s.size() + static_cast<std::size_t>(speed);
    if (!has(static_cast<int>(c))) throw std::logic_error("EnvelopeResult::at: a case without a result");
    return cases.at(c).at(static_cast<std::size_t>(section));
  }
};

// Deterministic: each case is computed independently and the reduction runs in case order (ties keep
// the first case), so any thread count gives bit-identical results.
EnvelopeResult run_modal_envelope(const ModalBasis& basis, const EnvelopeOptions& options);

// The envelope of cases already run (a campaign's stored modal cases: aggregation reads them, it does not
// solve them again): cases[train · n_speeds + speed][section] as run_modal_passage gave them for
// options.run.sections_m; present[c] == 0 marks a case that has no result (failed), left out of every
// reduction (empty: all present). Only the max |·| fields are read. The trains' static peaks are computed
// here (influence lines of the basis's model). run_modal_envelope is this over the cases it solves.
EnvelopeResult envelope_of_cases(const ModalBasis& basis, const EnvelopeOptions& options,
                                 std::vector<std::vector<ModalSectionPeaks>> cases, std::vector<char> present = {},
                                 std::vector<std::vector<ModalSupportPeaks>> support_cases = {});

// The per-section envelope (each value with its train and speed), the trains, speed count, threads and
// wall time; not the individual cases.
nlohmann::json to_json(const EnvelopeResult& r);

}  // namespace viaduct::eurocode
