#pragma once
// A campaign (docs/campaign.md, docs/campaign.schema.json): one JSON document, "schema":
// "viaduct-campaign/1", that describes every passage of a study — bridge, track, train groups, speeds,
// irregularities, solver, outputs and the Eurocode checks. This header holds the plain spec structs, the
// one parser (strict: unknown keys are errors, every error an InputError with the JSON pointer, the value
// found and what was expected), the normalised form (every default filled in) and its hash.
//
// The `bridge`, `track`, `solver` sections and the trains (`train`, `axles`) are read by the MODEL.json
// parsers of model_file/model_json.hpp, so one passage and one campaign read alike.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/file/uncertain.hpp"
#include "engine/model_input.hpp"
#include "engine/lateral.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/modal_solver.hpp"
#include "psd/bands.hpp"
#include "psd/defects.hpp"
#include "psd/realisation.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::campaigns {

inline constexpr const char* campaign_schema = "viaduct-campaign/1";
// Speeds per group at most (a speed range is built in memory before the case count is known).
inline constexpr std::size_t max_speeds = 100000;

// How a train group is solved.
enum class GroupSolver {
  moving_forces,  // FE model (track + bridge as given), the train's static axle loads as moving forces
  interaction,    // FE model, multibody vehicles coupled to the structure (seed §2.5, Eq. 4)
  modal,          // bare-bridge modal moving-force solver (eurocode/modal_solver.hpp), HSLM practice
};
const char* to_string(GroupSolver s);

// One train of a group: its axles (moving forces, modal) or its multibody description (interaction).
struct TrainEntry {
  std::string name;                     // unique within the group: part of the case key
  std::vector<Axle> axles;              // moving forces / modal
  std::optional<TrainInput> multibody;  // interaction (also set for moving forces from a multibody train)
  nlohmann::json spec;                  // the entry as normalised (a library name or the inline object)
};

// Options of the bare-bridge modal solver (eurocode/modal_solver.hpp) for a modal group.
struct ModalSpec {
  double damping_ratio = 0.0;  // uniform modal ζ; default the bridge's damping_ratio
  // A viaduct whose decks give their own ratios (issue 39) and a group that names none: each deck's, one
  // per deck (ModalBasisOptions::deck_damping_ratios); empty: damping_ratio on every deck.
  std::vector<double> deck_damping_ratios;
  std::optional<double> cutoff_hz;  // default EN 1990 A2.4.4.2.1(4)P max(30 Hz, 1.5 n0, n3)
  std::optional<int> n_modes;
  eurocode::LoadDistribution distribution = eurocode::LoadDistribution::point_axles;
  double steps_per_period = 20.0;
  double free_vibration_s = 0.0;
  std::string below_en_cutoff;  // why its modes stop short of the EN cut-off ("" when they do not)
};

// A mass or stiffness bound of the bridge (EN 1991-2 6.4.6.3.1–.3 [M]: the maximum deck acceleration
// needs the lower mass estimate, the lowest resonant speed the upper one — ballast density, +30 % ballast
// depth — and stiffness bounds). Variant 0 is the campaign's bridge as given ("nominal").
struct BridgeVariant {
  std::string name = "nominal";      // part of the group name "<group>@<name>" (and so of case keys)
  double mass_factor = 1.0;          // × the deck's mass_kg_per_m (structure and what the deck mass holds)
  double ballast_mass_factor = 1.0;  // × the track's ballast mass (per sleeper), in the FE track and the modal mass
  double EI_factor = 1.0;            // × the deck's EI
  std::string source;                // why these factors (standard clause, survey, judgement)
  // An uncertain run (campaigns/file/uncertain.hpp): its own bridge and track, as its campaign parsed them
  // (the factors above are then 1).
  int run = -1;  // index into Campaign::uncertain.runs; -1 for the nominal bridge and the bounds
  bool overrides = false;
  BridgeInput bridge;
  std::optional<TrackInput> track;
};

struct TrainGroup {
  std::string name;       // unique in the campaign: part of the case key ("<group>@<variant>" for a bound)
  std::string base_name;  // the name in the campaign file (without "@<variant>")
  int variant = 0;        // index into Campaign::variants
  int source_index = 0;   // its index in the campaign file's "trains" (JSON pointers /trains/<i>)
  GroupSolver solver = GroupSolver::moving_forces;
  std::vector<TrainEntry> trains;
  std::vector<double> speeds_m_per_s;  // resolved, ascending
  // The real trains' maximum permitted speed ("permitted_speed_kmh"): their speeds need reach only
  // 1.2 × min(it, line speed) (EN 1991-2 6.4.6.2(1)); never with HSLM trains (1.2 × the line speed).
  std::optional<double> permitted_speed_m_per_s;
  int loaded_track = 0;  // a deck with tracks (issue 40): the one its cases load ("<group>@track<k>" of 2 or more)
  ModalSpec modal;       // modal groups only
  int run = -1;          // an uncertain run's group (index into Campaign::uncertain.runs); -1 nominal or a bound
  int realisation = -1;  // "irregularities": "join": the one rail realisation the run's cases see; -1 all
  // Interaction groups run every band set of `irregularities`; the others run the smooth rail only
  // (a moving force does not feel the rail's irregularity; the modal solver has no rail).
  bool uses_irregularities() const { return solver == GroupSolver::interaction; }
};

// One band set of the study: the smooth rail, or the random profile synthesised in these bands.
struct BandSet {
  std::string name;  // "smooth", "D1", "D1+D2", "3-25m"…: part of the case key
  bool smooth = true;
  std::vector<psd::Band> bands;
};

struct IrregularitySpec {
  std::vector<BandSet> band_sets;  // the smooth set first when requested
  std::string psd_name;            // preset name or "table"
  psd::Spectrum spectrum;
  psd::Scaling scaling = psd::Scaling::none;
  double sigma_m = 0.0;  // target σ in D1 (scaling != none)
  int realisations = 1;  // per random band set
  std::uint64_t seed = 0;
  double dx_m = 0.05;
  std::vector<psd::Defect> defects;  // x on the bridge axis (0 = bridge's left end)
  bool has_random() const;
};

// Which per-case statistic over realisations the checks hold against the limits.
struct Statistic {
  enum class Kind { mean, max, percentile, mean_plus_k_std };
  Kind kind = Kind::percentile;
  double value = 95.0;  // the percentile, or k
  std::string name = "p95";
};

// "mean", "max", "pNN", "mean+Kstd" (checks.statistic); InputError at ptr otherwise.
Statistic parse_statistic(const std::string& s, const std::string& ptr);

struct CheckSpec {
  eurocode::TrackForm deck = eurocode::TrackForm::ballasted;
  std::optional<double> line_speed_m_per_s;
  eurocode::ComfortLevel comfort = eurocode::ComfortLevel::very_good;
  Statistic statistic;
  std::vector<double> percentiles = {50.0, 95.0};  // reported in summary.json
  double determinant_length_m = 0.0;               // LΦ for Eq. 6.15 (modal groups); default the longest span
  eurocode::TrackMaintenance maintenance = eurocode::TrackMaintenance::standard;  // Φ3: EN 1991-2 6.4.5.2(3)
  double lm71_alpha = 1.0;
  bool heavy_traffic = false;  // a line for heavy rail traffic: SW/2 among the static load models (EN 1991-2 6.3.3(3)P)
  // A deck with torsion (issue 40): the track's own twist without traffic (transition curves), for the total
  // twist tT of EN 1990 A2.4.4.2.2.
  std::optional<double> track_twist_mm_per_3m;
  eurocode::DesignLimits limits = eurocode::DesignLimits::recommended();  // "limits": annex / project values
  // EN 1990 A2.4.4.2.4's lateral actions (issue 40, checks.lateral_actions): nosing, wind, centrifugal, each
  // with its value and source (no default); they load the lateral beam of bridge.EI_lateral_Nm2.
  std::vector<LateralAction> lateral_actions;
};

struct OutputSpec {
  std::vector<double> sections_m;            // deck sections (default: default_sections_m)
  std::optional<std::vector<int>> vehicles;  // nullopt: all vehicles of an interaction train
  std::vector<int> wheels = {0};
  bool keep_histories = false;          // store each FE case's history in results.sqlite
  double acceleration_cutoff_hz = 0.0;  // 0: EN 1990 A2.4.4.2.1(4)P max(30 Hz, 1.5 n0, n3) of the bare bridge
};

struct Campaign {
  std::string name, description;
  BridgeInput bridge;
  std::optional<TrackInput> track;
  SolverSettings solver;
  std::optional<SolverSettings> interaction_solver;  // default: solver with the engine's interaction Newmark
  // Issue 38: a solver section without dt_s ("auto") steps 1/(120 f_cut) of the stiffest variant's bare deck
  // (engine/model_checks.hpp fe_step_s; solver.dt_s holds it); an automatic interaction step is, per case
  // speed v, min(interaction_solver.dt_s, interaction_step_m / v) (case_solver), interaction_step_m from the
  // rail element and the shortest rail wavelength (shortest_wavelength_m, 0 on a smooth rail).
  double interaction_step_m = 0.0;
  double shortest_wavelength_m = 0.0;
  OutputSpec outputs;
  std::vector<TrainGroup> groups;
  IrregularitySpec irregularities;
  CheckSpec checks;
  // The largest max_line_speed_kmh of a {"eurocode": …} speed range (top level or a group's): the
  // speed_range check's line speed when checks.line_speed_kmh is absent (EN 1991-2 6.4.6.2(1)).
  std::optional<double> speeds_line_speed_m_per_s;
  int max_cases = 2000;
  bool start_on_track = false;   // "start": "on_track": interaction trains stand on the rail at t = 0
  bool speed_refinement = true;  // search the peaks between the speeds analysed (campaigns/procedure/guards.hpp)
  bool convergence = true;  // rerun the verdicts' governing cases with dt/2 and a finer mesh (campaigns/procedure/guards.hpp)
  // Bridge variants (mass and stiffness bounds, "bounds"): [0] is the bridge as given; every group runs
  // on every variant, as a group of its own named "<group>@<variant>" (docs/eurocode.md).
  std::vector<BridgeVariant> variants = {BridgeVariant{}};
  std::vector<double> variant_n0_hz, variant_n3_hz;  // per variant, with the track's mass
  // A deck with torsion (issue 40), per variant: its third torsional frequency (the third mode with most of its
  // energy in the deck's twist), 0 without torsion; with n3 in the cut-off (en_acceleration_cutoff_hz).
  std::vector<double> variant_n3_torsion_hz;
  std::vector<double> deck_n0_hz;  // a viaduct (issue 39): each deck's own n0 alone, with the track's mass
  // ... and each bridge variant's (the mass and stiffness bounds on a viaduct), [v][d]; [0] is deck_n0_hz.
  std::vector<std::vector<double>> variant_deck_n0_hz;
  std::vector<int> variant_en_modes;  // per variant: its modes up to the EN 1990 A2.4.4.2.1(4)P cut-off
  // Uncertain parameters (issue 23): their runs are variants (and groups "<group>@<run>") after the bounds.
  UncertainSpec uncertain;
  // Derived: the frequencies of the bridge as every group sees it (the deck's mass plus the track's
  // mass on it, see modal_bridge), used by Eurocode speed ranges and the filter cut-off; and the bare deck's.
  double n0_hz = 0.0, n3_hz = 0.0;
  double bare_n0_hz = 0.0;
  double track_mass_on_deck_kg_per_m = 0.0;
  // The bridge's design data beyond its mechanics (issue 38). Its EN 1991-2 Table 6.6 row (unset: the
  // row that allows the most, filler beam / reinforced concrete, bounds ζ); the source of a damping above
  // Table 6.6 + Δζ, without which the deck acceleration cannot pass; the mass per span as given, and
  // whether it held ballast and track (bridge.mass_kg_per_m is then the structure's alone).
  std::optional<eurocode::BridgeType> bridge_type;
  std::string damping_source;
  // A viaduct's deck's own Table 6.6 row and damping source (issue 39: bridge.decks[d].bridge_type,
  // .damping_source), one per deck, each the bridge's where the deck gives none; empty on one deck. Read
  // them through bridge_type_of_deck and damping_source_of_deck.
  std::vector<std::optional<eurocode::BridgeType>> deck_bridge_type;
  std::vector<std::string> deck_damping_source;
  std::vector<double> mass_given_kg_per_m;
  bool mass_given_includes_track = false;
  // A deck with torsion (issue 40, campaigns/file/tracks.hpp): its width (its edges at ±width/2) and the
  // rails' gauge s (the twist over 3 m is s·Δφ); 0 on a planar deck.
  double deck_width_m = 0.0;
  double gauge_m = 1.435;

  nlohmann::json normalised;  // every default filled in; re-parses to the same campaign
  std::string hash;           // of normalised (see campaign_hash)
};

// The bridge of the modal (HSLM) groups: the deck with the track's mass as superimposed mass, so that
// the modal groups analyse the same mass as the FE and interaction groups, whose track model carries it
// as its own DOFs (EN 1991-2 6.4.6.3.2: the mass includes ballast and track). Counted once either way.
// A deck with torsion (issue 40): its bending alone (the twist DOFs dropped; the bare deck's bending and
// torsion are uncoupled), for n0, n3, the EN cut-off and the modal groups' bridge (modal_bridge drops them too).
BridgeInput modal_bridge(const BridgeInput& bridge, const std::optional<TrackInput>& track);
// EN 1990 A2.4.4.2.1(4)P's cut-off max(30 Hz, 1.5 n0, n3) of variant v. A deck with torsion (issue 40): n3
// the higher of its third bending and its third torsional frequency, so that three modes of each kind of
// the member's vertical motion under a track, w and e·φ, are kept (never below the planar deck's cut-off;
// docs/eurocode.md). A planar deck: acceleration_cutoff_hz(n0, n3) exactly.
double en_acceleration_cutoff_hz(const Campaign& c, int v);

// Deck d's Table 6.6 row and damping source (issue 39): its own on a viaduct where it gives them, else the bridge's.
std::optional<eurocode::BridgeType> bridge_type_of_deck(const Campaign& c, int d);
const std::string& damping_source_of_deck(const Campaign& c, int d);
BridgeInput bending_deck(const BridgeInput& bridge);
// A viaduct's spans along the line (issue 39): the x of each span's start (the joint gaps counted), and the
// deck (0-based) a section x lies on (0 on one deck).
std::vector<double> span_starts_m(const BridgeInput& b);
int deck_of(const BridgeInput& b, double x_m);
// The default deck sections (issue 39 item 3), per deck: every span's quarter points and mid-span, and every
// support strictly inside the deck (a continuous deck's piers: the hogging moment, the shear and reaction
// there), sorted along x. A deck's end supports are not sections (M = 0 there; its reactions are read
// per support).
std::vector<double> default_sections_m(const BridgeInput& b);

// The least free vibration a case runs after its last axle leaves the model: one period of the lowest
// bending mode of its bridge variant (with the track's mass). After the train has left, each mode decays,
// so a section's free-vibration maximum comes within half a period: on six single spans (10–45 m,
// n0 2.2–8 Hz, ζ 0.5–2 %, HSLM-A, 144–420 km/h) half a period read every cell as 10 periods did, and none
// read up to 27 % low (HSLM-A3 at 184 km/h on 30 m). free_vibration_s adds more, never less.
double free_vibration_floor_s(const Campaign& c, int variant);

// The solver settings of a case of group g at speed v: the campaign's solver, or for an interaction group the
// interaction solver with its step chosen for the speed where it is automatic (dt_rule says how).
SolverSettings case_solver(const Campaign& c, const TrainGroup& g, double speed_m_per_s);

// Bounds were given (variants beyond the nominal bridge that are not uncertain runs).
inline bool has_bounds(const Campaign& c) { return c.variants.size() > 1 && !c.uncertain.enabled(); }

// The bridge and track of variant v (factors applied), as the FE and interaction groups model them.
BridgeInput variant_bridge(const Campaign& c, int v);
std::optional<TrackInput> variant_track(const Campaign& c, int v);
// A deck with torsion (issue 40): its tracks (one on the axis when none is listed), and variant v's bridge
// with track k loaded (the structure's polar moment less track k's m·e² where the given one held the track).
int n_tracks(const Campaign& c);
std::vector<double> track_eccentricities_m(const Campaign& c);
BridgeInput track_bridge(const Campaign& c, int v, int k);
// The modal groups' deck with torsion and track k loaded (issue 40): track_bridge(c, v, k) with the track's
// mass as superimposed mass (as modal_bridge) and its polar moment m·e_k² about the deck's axis (the FE
// model's track layers at e_k carry both; the lumped deck leaves out their coupling m·e_k of w and φ, as a
// planar deck's modal groups leave out the track's own DOFs). A planar deck: modal_bridge.
BridgeInput modal_track_bridge(const Campaign& c, int v, int k);

// Parses and validates a campaign. base_dir resolves relative file names (train libraries).
// Throws InputError naming the JSON pointer.
Campaign parse_campaign(const nlohmann::json& root, const std::string& base_dir = "");
// read_json_file + parse_campaign with base_dir the file's folder.
Campaign read_campaign_file(const std::string& path);

// 64-bit FNV-1a of the normalised campaign's canonical dump (keys sorted), as 16 hex digits. An
// identity check for "same campaign in this folder", not a cryptographic hash.
std::string campaign_hash(const nlohmann::json& normalised);

// The keys the parser accepts in the sections it reads itself, by schema path ("/trains/*" is each
// group, "/speeds" …). Used by reject_unknown_keys and by the test that keeps docs/campaign.schema.json
// in step with the parser.
const std::map<std::string, std::vector<std::string>>& campaign_keys();

// The resolved name of a train group's band: used in case keys and reports.
std::string band_set_name(const std::vector<psd::Band>& bands);

}  // namespace viaduct::campaigns
