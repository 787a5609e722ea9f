#pragma once
// Plain input structs of one passage (MODEL.json): SI units throughout, the unit in each name.
// Parsing and validation live in model_json.hpp; these structs carry no invariants of their own.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "engine/newmark_recurrence.hpp"
#include "engine/vehicle.hpp"

namespace viaduct {

// A support stiffness: "rigid" (constrained), "free" (absent) or an elastic value.
struct SupportStiffness {
  enum class Kind { rigid, free, elastic };
  Kind kind = Kind::free;
  double value = 0.0;  // N/m (vertical) or N·m/rad (rotational) when elastic

  static SupportStiffness rigid() { return {Kind::rigid, 0.0}; }
  static SupportStiffness free() { return {Kind::free, 0.0}; }
  static SupportStiffness elastic(double k) { return {Kind::elastic, k}; }
};

struct BridgeSupport {
  double x_m = 0.0;  // from the bridge's left end
  SupportStiffness vertical = SupportStiffness::rigid();
  SupportStiffness rotational = SupportStiffness::free();
};

// One piece of a span of variable cross-section (issue 39), from where the previous piece ends.
struct SpanSegment {
  double length_m = 0.0;
  double EI_Nm2 = 0.0;
  double mass_kg_per_m = 0.0;
};

// Euler–Bernoulli bridge beam over one or more continuous spans (seed §2.4, Figure 4).
struct BridgeInput {
  std::vector<double> spans_m;
  std::vector<double> EI_Nm2;         // one per span
  std::vector<double> mass_kg_per_m;  // one per span
  // A variable cross-section along a span (issue 39): segments[s], when not empty, span s's pieces from
  // its left end, their lengths adding up to spans_m[s]; the mesh has a node at every piece's end and each
  // element its piece's EI and mass. EI_Nm2[s] and mass_kg_per_m[s] then hold the span's length-weighted
  // means (what span-level rules read: n0 estimates, mass checks, Table 6.6). Empty: every span uniform.
  std::vector<std::vector<SpanSegment>> segments;
  double damping_ratio = 0.0;  // Rayleigh damping fitted to this ratio ...
  int rayleigh_mode_i = 1;     // ... at these two bridge-dominated modes (1-based)
  int rayleigh_mode_j = 2;
  std::vector<BridgeSupport> supports;  // default: rigid vertical, free rotation at every span end
  double element_m = 0.5;
  // What mass_kg_per_m holds (issue 38: the track's mass was counted twice): true, ballast and track
  // with the structure; false, the structure alone (a track model adds its own). Unset: not stated.
  // settle_track_mass (model_file/model_json.hpp) turns a stated `true` beside a track model into the
  // structure's mass, so that the engine always sees the structure alone under a modelled track.
  std::optional<bool> mass_includes_track;
  // A viaduct (issue 39): the spans above, in order along the line, form consecutive decks of
  // deck_spans[d] spans each (their sum the number of spans), each deck a beam of its own (no continuity
  // of displacement or rotation across a joint), joint_gap_m between one deck's end and the next one's
  // start. x (supports, sections) is measured along the line from the first deck's start. Empty: one deck,
  // every span continuous (the single-deck bridge of before).
  std::vector<int> deck_spans;
  double joint_gap_m = 0.0;
  // A viaduct's damping per deck (issue 39): deck_damping_ratio[d] the ratio deck d's own Rayleigh fit
  // (C_B = Σ α_d M_Bd + β_d K_Bd, each deck fitted alone) is made for, one per deck. Empty: every deck
  // damping_ratio (a single deck always reads damping_ratio).
  std::vector<double> deck_damping_ratio;
  double damping_ratio_of_deck(int d) const {
    return deck_damping_ratio.empty() ? damping_ratio : deck_damping_ratio.at(static_cast<std::size_t>(d));
  }
  // The largest ratio any deck is damped at (0: an undamped bridge).
  double largest_damping_ratio() const {
    return deck_damping_ratio.empty() ? damping_ratio : *std::max_element(deck_damping_ratio.begin(), deck_damping_ratio.end());
  }
  // Torsion and several tracks (issue 40). GJ_Nm2 (Saint-Venant torsional stiffness) and
  // torsional_inertia_kgm2_per_m (the deck's mass polar moment about its axis per metre), one per span,
  // both or neither: given, the deck beam gains a twist DOF φ per node (linear), restrained at every support
  // (fork supports). track_eccentricity_m: each track's axis from the deck's axis (y, m, positive where
  // φ > 0 lifts the deck); loaded_track: the one track the model carries (EN 1991-2 6.4.6: one track loaded
  // at a time): its layers and loads stand on the deck at e, where the deck's vertical displacement is
  // w + e·φ. Empty GJ_Nm2: the planar deck of before (no twist DOF, every result bit for bit as before).
  std::vector<double> GJ_Nm2;
  std::vector<double> torsional_inertia_kgm2_per_m;
  std::vector<double> track_eccentricity_m;
  int loaded_track = 0;
  bool has_torsion() const { return !GJ_Nm2.empty(); }
  double loaded_eccentricity_m() const {
    return track_eccentricity_m.empty() ? 0.0 : track_eccentricity_m.at(static_cast<std::size_t>(loaded_track));
  }

  // The deck's lateral bending stiffness (issue 40), one per span: given, the lateral checks of EN 1990
  // A2.4.4.2.4 are made on a lateral beam of its own (engine/lateral.hpp); the vertical model never reads
  // it (a straight deck with its shear centre on its axis: lateral bending is decoupled). Empty: no lateral
  // checks, everything as before.
  std::vector<double> EI_lateral_Nm2;
  bool has_lateral() const { return !EI_lateral_Nm2.empty(); }

  int n_decks() const { return deck_spans.empty() ? 1 : static_cast<int>(deck_spans.size()); }
  double length_m() const {
    double l = 0.0;
    for (double s : spans_m) l += s;
    if (deck_spans.size() > 1) l += joint_gap_m * static_cast<double>(deck_spans.size() - 1);
    return l;
  }
};

// Three-layer ballasted track (seed §2.3, Figure 3) as the planar model sees it: the rail beam carries
// both rails; every other value is per sleeper (the whole sleeper, both rail seats).
struct TrackInput {
  std::string preset;               // the preset these values came from, for the record
  double rail_EI_Nm2 = 0.0;         // both rails
  double rail_mass_kg_per_m = 0.0;  // both rails
  double sleeper_spacing_m = 0.6;
  double sleeper_mass_kg = 0.0;
  double pad_stiffness_N_per_m = 0.0;
  double pad_damping_Ns_per_m = 0.0;
  double ballast_mass_kg = 0.0;
  double ballast_stiffness_N_per_m = 0.0;
  double ballast_damping_Ns_per_m = 0.0;
  double subballast_stiffness_N_per_m = 0.0;
  double subballast_damping_Ns_per_m = 0.0;
  // Without ballast on the bridge the sleeper rests on the deck through a pad under the sleeper.
  bool ballast_on_bridge = true;
  double under_sleeper_pad_stiffness_N_per_m = 0.0;
  double under_sleeper_pad_damping_Ns_per_m = 0.0;
  // End transitions: over this length from each end of the rail the support stiffness of every layer
  // rises smoothly (cosine) to end_stiffening × its value, so that wheels enter and leave the model at
  // (almost) zero track deflection instead of dropping onto, or jumping off, a free rail end. 0 = none.
  // Negative: automatic, min(12 m, approach_m/2, after_m/2).
  double end_transition_m = -1.0;
  double end_stiffening = 10.0;
  double approach_m = 30.0;           // track before the bridge's left end
  double after_m = 30.0;              // track after the bridge's right end
  int rail_elements_per_sleeper = 3;  // rail element = sleeper_spacing_m / this
};

// One axle of a train running as a moving force.
struct Axle {
  double offset_m = 0.0;  // behind the leading axle (>= 0)
  double load_N = 0.0;    // downward static load (> 0)
};

// The time integrator's family (SolverSettings::family).
enum class TimeScheme { newmark, bossak, hht, generalised_alpha };
// Its name in the input and outputs: "newmark", "bossak", "hht", "generalised_alpha".
inline const char* scheme_name(TimeScheme s) {
  switch (s) {
    case TimeScheme::bossak: return "bossak";
    case TimeScheme::hht: return "hht";
    case TimeScheme::generalised_alpha: return "generalised_alpha";
    default: return "newmark";
  }
}

struct SolverSettings {
  double dt_s = 1e-3;
  // Interaction passages default to the Bossak scheme with ρ∞ = 0.9 instead (α_m = −1/19, γ = 0.5526,
  // β = 0.2770), and refuse undamped schemes: the trapezoidal rule creates energy through the moving
  // contact (the passage's energy balance, docs/interaction.md), and its unresolved wheel–rail modes grow
  // without bound at any dt and mesh.
  double newmark_beta = 0.25;     // average acceleration (trapezoidal rule): unconditionally stable,
  double newmark_gamma = 0.5;     // second order, no numerical damping
  double free_vibration_s = 0.0;  // after the last axle has left the model
  // Run an interaction passage whose step or scheme check_interaction_scheme refuses (the energy guard of
  // the passage still applies: a run that creates energy ends as diverged).
  bool force = false;
  // "scheme" (model_file/model_json.cpp parse_scheme): "newmark" (β, γ as given) or one of the generalised-α
  // family named by its high-frequency spectral radius ρ∞ (Chung & Hulbert 1993), which sets β, γ and the
  // α's (set_scheme, model_file/model_json.hpp):
  //   "bossak"  Wood–Bossak–Zienkiewicz: α_m = (ρ∞ − 1)/(ρ∞ + 1), α_f = 0;
  //   "hht"     Hilber–Hughes–Taylor: α_m = 0, α_f = (1 − ρ∞)/(1 + ρ∞);
  //   "generalised_alpha"  Chung–Hulbert: α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1);
  // each with γ = ½ − α_m + α_f, β = (1 − α_m + α_f)²/4: second order, unconditionally stable.
  TimeScheme family = TimeScheme::newmark;
  double rho_infinity = 1.0;
  // "dt_s" absent or "auto" in the input (issue 38): the step is chosen from the model — the highest mode
  // kept, the speed and the rail (engine/model_checks.hpp choose_step) — and dt_rule says how; dt_s then holds
  // the chosen step (a campaign's interaction step is per case speed: campaigns/file/campaign.hpp).
  bool dt_auto = false;
  std::string dt_rule;
  bool bossak() const { return family == TimeScheme::bossak; }
  // The inertia's α_m (engine/newmark_recurrence.hpp): 0 = Newmark and HHT; < 0 balances the inertia at
  // (1 − α_m) ü_{n+1} + α_m ü_n.
  double alpha_m() const {
    const double r = rho_infinity;
    return family == TimeScheme::bossak              ? (r - 1) / (r + 1)
           : family == TimeScheme::generalised_alpha ? (2 * r - 1) / (r + 1)
                                                     : 0.0;
  }
  // The stiffness, damping and load's α_f: 0 = Newmark and Bossak.
  double alpha_f() const {
    const double r = rho_infinity;
    return family == TimeScheme::hht ? (1 - r) / (1 + r) : family == TimeScheme::generalised_alpha ? r / (r + 1) : 0.0;
  }
  // The scheme these settings name: the one place β, γ and the α's become the integrator's constants
  // (engine/newmark.hpp). Throws std::invalid_argument for a scheme the recurrence refuses.
  NewmarkRecurrence scheme() const { return NewmarkRecurrence(dt_s, newmark_beta, newmark_gamma, alpha_m(), alpha_f()); }
};

struct OutputRequest {
  std::vector<double> sections_m;       // bridge sections, x from the bridge's left end
  std::vector<double> rail_sections_m;  // rail points (same x axis), track models only
  std::vector<int> vehicle_histories;   // vehicles (0-based, running order) whose accelerations to keep
  std::vector<int> wheel_histories;     // wheels (0-based, running order) whose contact forces to keep
  int history_every = 1;                // keep every n-th step in history.csv
  // Issue 39 item 3: the dynamic shear at every section (both sides at a node) and the reaction at every
  // support (engine DeckForceProbe); off, a passage computes neither.
  bool shear = false;
  bool reactions = false;
  // Their time histories too (columns V_left_N@x=…, V_right_N@x=…, R_N@support=k): off by default, a
  // campaign's FE history (kept at every step for the band limit) does not grow by them.
  bool force_histories = false;
};

// A rail irregularity sampled on a uniform grid (MODEL.json's /irregularity/csv, read strictly by
// model_file/model_json.hpp read_irregularity_csv): z_m[i] at x0_m + i·dx_m.
struct IrregularitySamples {
  double x0_m = 0.0, dx_m = 0.0;
  std::vector<double> z_m;
};

// Everything one passage needs: moving forces (`axles`, or a train's static axle loads) or the
// coupled vehicle–structure solution (`train` with interaction).
struct PassageInput {
  BridgeInput bridge;
  std::optional<TrackInput> track;   // nullopt: the bare bridge, loads directly on the deck
  std::vector<Axle> axles;           // moving forces; empty when a train is given
  std::optional<TrainInput> train;   // multibody train
  bool interaction = false;          // with a train: solve the coupled system (else its static axle loads)
  bool start_on_track = false;       // interaction: the whole train on the rail at t = 0 ("start": "on_track")
  std::string irregularity_csv;      // empty: smooth rail; else a CSV x_m,z_m (uniform grid), named in messages
  IrregularitySamples irregularity;  // its samples (interaction only: moving forces do not read the rail)
  double speed_m_per_s = 0.0;
  SolverSettings solver;
  OutputRequest outputs;
};

}  // namespace viaduct
