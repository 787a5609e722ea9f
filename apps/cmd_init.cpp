// `viaduct init -o CAMPAIGN.json --spans L1,L2,… [--continuity continuous|simply_supported [--joint-gap M]]
//  --mass KG_PER_M (--EI NM2 | --n0 HZ)
//  --bridge-type TYPE --line-speed KMH [--deck ballasted|direct_fastening] [--name NAME] [--force]`: a starter
// campaign for the EN 1991-2 §6.4.6 dynamic check of one bridge under the ten HSLM-A trains, with the line
// speed and a comfort group (ICE 2 with interaction), every check it needs to pass (docs/tutorial.md). Every value
// it chooses is explained in the campaign's description and on stdout; the file is parsed back before it
// is written (a starter that `viaduct run` refuses is never written). Exit 0 written, 2 bad options.
// `viaduct init --line bridges.csv -o LINE.json --line-speed KMH`: the same, shared, over a CSV of bridges
// (docs/campaign.md, "A whole line").
#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/line.hpp"
#include "campaigns/store/store.hpp"
#include "commands.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/modal_solver.hpp"

namespace {

using json = nlohmann::json;
namespace eu = viaduct::eurocode;

struct InitOptions {
  std::string output, name, bridge_type, deck = "ballasted", continuity;
  std::vector<double> spans_m;
  double mass_kg_per_m = 0, EI_Nm2 = 0, n0_hz = 0, line_speed_kmh = 0;
  double joint_gap_m = 0.1;  // --continuity simply_supported: the joint at every pier (issue 39)
  // A deck with torsion and several tracks (issue 40): bridge.GJ_Nm2, torsional_inertia_kgm2_per_m,
  // deck_width_m and the tracks' eccentricities.
  double GJ_Nm2 = 0, torsional_inertia_kgm2_per_m = 0, deck_width_m = 0;
  std::vector<double> tracks_m;
  // The deck's lateral bending stiffness (issue 40): bridge.EI_lateral_Nm2, for EN 1990 A2.4.4.2.4's checks.
  double EI_lateral_Nm2 = 0;
  bool force = false;
  std::string line_csv;  // --line: a starter line campaign over the bridges of this CSV
};

eu::BridgeType bridge_type_of(const std::string& s) {
  for (auto t : {eu::BridgeType::steel_or_composite, eu::BridgeType::prestressed_concrete,
                 eu::BridgeType::filler_beam_or_reinforced_concrete})
    if (s == eu::to_string(t)) return t;
  throw viaduct::InputError("--bridge-type", "found \"" + s +
                                                 "\", expected steel_or_composite, prestressed_concrete or "
                                                 "filler_beam_or_reinforced_concrete (EN 1991-2 Table 6.6)");
}

// The largest round element of at most 1 m and L/20 that divides every span into whole elements.
double common_element_m(const std::vector<double>& spans) {
  const double shortest = *std::min_element(spans.begin(), spans.end());
  for (double h : {1.0, 0.75, 0.6, 0.5, 0.4, 0.3, 0.25, 0.2, 0.15, 0.125, 0.1, 0.05, 0.025}) {
    if (h > std::min(1.0, shortest / 20.0) + 1e-12) continue;
    bool whole = true;
    for (double L : spans) whole = whole && std::abs(L / h - std::round(L / h)) < 1e-9 * (L / h);
    if (whole) return h;
  }
  throw viaduct::InputError("--spans",
                            "found spans without a common element of 1, 0.75, 0.6, 0.5, … or 0.025 m, expected "
                            "spans that are whole multiples of one (e.g. 20 and 22.5 m share 0.5 m)");
}

// The deck's first bending frequency as the campaign computes it (the modes of the FE beam over every
// span, campaigns/file/campaign.cpp bridge_frequencies): for a chain of spans the single-span formula is wrong.
// Also the number of its modes up to the EN cut-off max(30 Hz, 1.5 n0, n3) (EN 1990 A2.4.4.2.1(4)P).
struct DeckModes {
  double n0_hz = 0;
  int kept = 0;
};

DeckModes deck_modes(const InitOptions& o, double EI, double element, std::vector<double> spans = {}) {
  if (spans.empty()) spans = o.spans_m;
  json b = {{"spans_m", spans}, {"EI_Nm2", EI}, {"mass_kg_per_m", o.mass_kg_per_m}, {"element_m", element}};
  if (spans.size() > 1) b["continuity"] = "continuous";  // init refuses several spans without it
  eu::ModalBasisOptions bo;
  bo.damping_ratio = 0.0;
  const eu::ModalBasis m =
      eu::build_modal_basis(viaduct::StructureModel::build(viaduct::parse_bridge(b, "/bridge"), std::nullopt), bo);
  return {m.n0_hz, m.n_modes()};
}

// The lowest natural frequency of a train's vehicles (as engine/simulate.cpp's approach warning finds it).
double slowest_vehicle_mode_hz(const std::string& train) {
  const viaduct::TrainModel t = viaduct::TrainModel::build(viaduct::train_preset(train));
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(t.stiffness()), Eigen::MatrixXd(t.mass()));
  return std::sqrt(std::max(0.0, es.eigenvalues()[0])) / (2 * M_PI);
}

// The interaction train of the comfort group (EN 1990 A2.4.4.3): a library multibody train with passenger
// coaches; the indices of its passenger vehicles are recorded (outputs.vehicles).
constexpr const char* comfort_train = "ICE2";

std::vector<int> passenger_vehicles(const std::string& train) {
  std::vector<int> out;
  const viaduct::TrainInput t = viaduct::train_preset(train);
  for (std::size_t i = 0; i < t.vehicles.size(); ++i)
    if (t.vehicles[i].role == viaduct::VehicleRole::passenger) out.push_back(static_cast<int>(i));
  return out;
}

// Long on purpose: the starter campaign written key by key in the order the file reads, each choice beside
// the reason it records in `why` — split, the file's order and its reasons would live in different places.
json starter(const InitOptions& o, std::vector<std::string>& why) {
  using viaduct::format_number;
  if (o.spans_m.empty())
    throw viaduct::InputError("--spans", "found no span, expected the span lengths in m, e.g. --spans 20,20");
  for (double L : o.spans_m)
    if (!(L >= 0.5 && L <= 1000))
      throw viaduct::InputError("--spans", "found " + format_number(L) + " m, expected spans of 0.5 to 1000 m");
  // EN 1991-2 Table 6.4: a simply supported span under 7 m is checked with HSLM-B (Fig. 6.13), which the
  // library does not hold; an HSLM-A starter could never pass (campaigns refuse the deck acceleration's pass).
  if (o.spans_m.size() == 1 && o.spans_m[0] < 7.0)
    throw viaduct::InputError(
        "--spans", "found a single span of " + format_number(o.spans_m[0]) +
                       " m, expected at least 7 m: EN 1991-2 Table 6.4 checks a simply supported span under 7 m with "
                       "HSLM-B (Fig. 6.13: N point forces of 170 kN at a spacing d from L), which the library does not "
                       "hold and `viaduct init` does not write; give HSLM-B as a custom train {\"name\", \"axles\"} "
                       "with its source in a campaign of your own (docs/tutorial.md)");
  // Several spans are one continuous deck or a viaduct of simply supported decks (issue 39: a continuous
  // 2 × 25 m deck passed at 3.07 m/s² where each real 25 m deck fails at 5.69): never guessed.
  if (o.spans_m.size() > 1 && o.continuity != "continuous" && o.continuity != "simply_supported")
    throw viaduct::InputError("--continuity",
                              (o.continuity.empty() ? std::string("missing") : "found \"" + o.continuity + "\"") + " with " +
                                  std::to_string(o.spans_m.size()) +
                                  " spans, expected --continuity continuous (one deck continuous over its piers) or "
                                  "--continuity simply_supported (a viaduct: a simply supported deck per span, a joint of "
                                  "--joint-gap m, default 0.1, at every pier)");
  const bool viaduct_of_decks = o.spans_m.size() > 1 && o.continuity == "simply_supported";
  if (!(o.joint_gap_m >= viaduct::min_joint_gap_m && o.joint_gap_m <= viaduct::max_joint_gap_m))
    throw viaduct::InputError("--joint-gap", "found " + format_number(o.joint_gap_m) + " m, expected a joint gap of " +
                                                 format_number(viaduct::min_joint_gap_m) + " to " +
                                                 format_number(viaduct::max_joint_gap_m) + " m");
  if (o.spans_m.size() == 1 && !o.continuity.empty())
    throw viaduct::InputError("--continuity",
                              "found \"" + o.continuity + "\" with one span, expected it only with several spans");
  // Below 1 000 kg/m no railway deck carries a track (rails, sleepers and ballast alone weigh about 1.4 t/m,
  // the Zhai 2004 track): a mass in t/m typed as kg/m (20 for 20 000) is refused, not run at n0 ≈ 30× too high.
  if (!(o.mass_kg_per_m >= 1000 && o.mass_kg_per_m <= 1e6))
    throw viaduct::InputError("--mass", "found " + format_number(o.mass_kg_per_m) +
                                            ", expected the deck's mass per metre in kg/m (not t/m), 1 000 to 1e6 kg/m");
  if ((o.EI_Nm2 > 0) == (o.n0_hz > 0)) throw viaduct::InputError("--EI", "expected exactly one of --EI (N·m²) and --n0 (Hz)");
  if (!(o.line_speed_kmh >= 40 && o.line_speed_kmh <= 500))
    throw viaduct::InputError("--line-speed",
                              "found " + format_number(o.line_speed_kmh) + ", expected the line speed, 40 to 500 km/h");
  // The campaign's words (checks.deck); the older "ballastless" and the plain "slab_track" are accepted too.
  const bool ballasted = o.deck == "ballasted";
  if (!ballasted && o.deck != "direct_fastening" && o.deck != "ballastless" && o.deck != "slab_track")
    throw viaduct::InputError("--deck", "found \"" + o.deck + "\", expected ballasted or direct_fastening (slab track)");
  const eu::BridgeType type = bridge_type_of(o.bridge_type);
  const double longest = *std::max_element(o.spans_m.begin(), o.spans_m.end());
  const double element = common_element_m(o.spans_m);
  double EI = o.EI_Nm2;
  if (o.n0_hz > 0) {
    // A simply supported span's first bending frequency n0 = (π / 2L²) √(EI/m), solved for EI; a chain of
    // spans then scaled to the modes of the actual deck: n0 ∝ √EI for a uniform EI and mass.
    EI = o.mass_kg_per_m * std::pow(2.0 * o.n0_hz * longest * longest / M_PI, 2);
    if (viaduct_of_decks) {
      why.push_back("EI_Nm2 = " + format_number(EI) + " from n0 = " + format_number(o.n0_hz) + " Hz of the longest deck, a " +
                    "simply supported " + format_number(longest) + " m span (n0 = π/(2L²)·√(EI/m)), every deck alike");
    } else if (o.spans_m.size() > 1) {
      for (int k = 0; k < 2; ++k) EI *= std::pow(o.n0_hz / deck_modes(o, EI, element).n0_hz, 2);
      why.push_back("EI_Nm2 = " + format_number(EI) +
                    " so that the continuous deck's first bending mode (its FE modes) is n0 = " +
                    format_number(std::round(deck_modes(o, EI, element).n0_hz * 1e4) / 1e4) + " Hz");
    } else {
      why.push_back("EI_Nm2 = " + format_number(EI) + " from n0 = " + format_number(o.n0_hz) + " Hz as a simply supported " +
                    format_number(longest) + " m span (n0 = π/(2L²)·√(EI/m))");
    }
  }
  const double zeta = eu::table_6_6_damping_ratio(type, longest);
  const double dzeta = eu::additional_damping_ratio(longest);
  why.push_back("damping_ratio = " + format_number(zeta) + ": EN 1991-2 Table 6.6 lower bound for " + o.bridge_type +
                " at L = " + format_number(longest) + " m, for every group" +
                (viaduct_of_decks ? std::string(" (a shorter deck its own at its span)") : std::string()) +
                (dzeta > 0 ? "; Eq. (6.13)'s Δζ = " + format_number(dzeta) + " (L < 30 m) is not added, the conservative choice"
                           : "; Δζ = 0 for L ≥ 30 m (Eq. 6.13)"));
  why.push_back("element_m = " + format_number(element) + ": divides every span, at most 1 m and L/20");
  why.push_back(o.GJ_Nm2 != 0 ? "trains: the ten HSLM-A (EN 1991-2 6.4.6.1.1) as moving forces on the FE model (a deck with "
                                "torsion: why below)"
                              : "trains: the ten HSLM-A (EN 1991-2 6.4.6.1.1) on the modal solver, modes up to max(30 Hz, "
                                "1.5 n0, n3)");
  const double v_max = 1.2 * o.line_speed_kmh;
  // The comfort group: the step rule of interaction (docs/interaction.md: ν = v·dt/h ≤ 0.2 at the fastest
  // speed, h the rail element) gives its dt, rounded down to 0.01 ms.
  const json track = ballasted ? json{{"preset", "zhai2004"}} : json{{"preset", "zhai2004"}, {"ballast_on_bridge", false}};
  const std::optional<viaduct::TrackInput> t = viaduct::parse_track(track, "/track");
  const double rail_element_m = t->sleeper_spacing_m / t->rail_elements_per_sleeper;
  const double dt = std::floor(0.2 * rail_element_m / (v_max / 3.6) * 1e5) / 1e5;
  const std::vector<int> coaches = passenger_vehicles(comfort_train);
  // The approach holds one period of the slowest vehicle mode at the fastest speed (the entry transient
  // decays before the bridge; engine/simulate.cpp warns otherwise), in whole 10 m.
  const double approach_m = std::max(30.0, 10.0 * std::ceil(v_max / 3.6 / slowest_vehicle_mode_hz(comfort_train) / 10.0));
  json track_json = track;
  track_json["approach_m"] = approach_m;
  // Real trains' speeds every 5 km/h from the line speed to 1.2 × it (EN 1991-2 6.4.6.2(1); finer steps near
  // resonances are the run's speed refinement).
  std::vector<double> comfort_kmh;
  for (double v = o.line_speed_kmh; v < v_max - 1e-9; v += 5.0) comfort_kmh.push_back(v);
  comfort_kmh.push_back(v_max);
  // The FE models' Rayleigh damping fitted at mode 1 and the highest deck mode up to the cut-off: no kept
  // mode is damped above ζ (the default fit at modes 1 and 2 damps a third kept mode up to 2 × ζ, which
  // leaves the FE deck acceleration incomplete).
  int kept = viaduct_of_decks ? 0 : deck_modes(o, EI, element).kept;
  for (std::size_t d = 0; viaduct_of_decks && d < o.spans_m.size(); ++d)  // each deck's own modes (its own fit)
    kept = std::max(kept, deck_modes(o, EI, element, {o.spans_m[d]}).kept);
  why.push_back(std::string("comfort: ") + comfort_train + " as multibody vehicles (interaction, on the Zhai 2004 track model" +
                (ballasted ? "" : " without ballast on the deck") + ") every 5 km/h from the line speed to 1.2 × it, its " +
                std::to_string(coaches.size()) +
                " passenger coaches recorded (EN 1990 A2.4.4.3, Table A2.9 'very good'), "
                "smooth rail; interaction dt = " +
                format_number(dt * 1e3) + " ms (5 steps per rail element at " + format_number(v_max) + " km/h), approach " +
                format_number(approach_m) + " m (one period of its slowest vehicle mode at " + format_number(v_max) + " km/h)");
  if (kept > 2)
    why.push_back("rayleigh_modes = [1, " + std::to_string(kept) +
                  "]: the FE damping fitted at mode 1 and the highest mode up to "
                  "the cut-off, no kept mode damped above ζ");
  why.push_back("speeds: EN 1991-2 6.4.6.2, from 40 m/s to 1.2 × " + format_number(o.line_speed_kmh) +
                " km/h, refined around every resonance v = n0·D/i");
  why.push_back("checks: deck acceleration " + std::string(ballasted ? "3.5" : "5") + " m/s² (" +
                (ballasted ? "ballasted" : "direct_fastening") +
                ", EN 1990 A2.4.4.2.1(4)P), Eq. (6.15) dynamic factor, L/600 under LM71, end rotation, passenger comfort, "
                "line speed " +
                format_number(o.line_speed_kmh) +
                (viaduct_of_decks ? std::string(" km/h; each deck's determinant length its own span")
                                  : std::string(" km/h; determinant length = the longest span (check EN 1991-2 "
                                                "Table 6.2 for continuous decks)")));
  if (viaduct_of_decks)
    why.push_back("a viaduct of " + std::to_string(o.spans_m.size()) + " simply supported decks, joints of " +
                  format_number(o.joint_gap_m) +
                  " m at the piers (docs/campaign.md, \"Viaducts\"): the modal group runs each deck alone, the "
                  "comfort group the whole chain under the continuous track; per joint θ1 + θ2, and the deck-end step, "
                  "which needs limits.deck_end_displacement_m with its source (EN 1991-2 6.5.4.5.2 has no confirmed "
                  "value): without it, and with the interaction group's dynamic factors not formed per deck, the run "
                  "is at best incomplete");
  why.push_back(
      std::string("mass: the deck's mass including ballast and track (\"mass_includes_track\": true: the track model's own "
                  "mass is taken off the deck's, never counted twice); for the mass bounds of 6.4.6.3.2 add ") +
      (ballasted ? "\"bounds\": {\"preset\": \"en1991-2\"} (the track's ballast + 30 %)"
                 : "\"bounds\": {\"variants\": [{\"name\", \"mass_factor\", \"source\"}]} (no ballast on the deck)"));
  std::string description = "Starter campaign written by `viaduct init`: EN 1991-2 §6.4.6 dynamic check under HSLM-A. ";
  for (const auto& w : why) description += w + ". ";
  const std::string name =
      o.name.empty() ? "bridge: " + format_number(longest) + " m, HSLM-A, " + format_number(o.line_speed_kmh) + " km/h line"
                     : o.name;
  json bridge = {{"spans_m", o.spans_m},
                 {"EI_Nm2", EI},
                 {"mass_kg_per_m", o.mass_kg_per_m},
                 {"mass_includes_track", true},
                 {"bridge_type", o.bridge_type},
                 {"damping_ratio", zeta},
                 {"element_m", element}};
  if (o.spans_m.size() > 1) bridge["continuity"] = "continuous";
  if (viaduct_of_decks) {  // a deck per span (docs/campaign.md, "Viaducts")
    json decks = json::array();
    for (double L : o.spans_m) {
      decks.push_back({{"spans_m", {L}}, {"EI_Nm2", EI}, {"mass_kg_per_m", o.mass_kg_per_m}});
      // A shorter deck's own Table 6.6 lower bound, above the longest's (issue 39: damping per deck).
      if (const double own = std::round(eu::table_6_6_damping_ratio(type, L) * 1e6) / 1e6; own != zeta)
        decks.back()["damping_ratio"] = own;
    }
    for (const char* key : {"spans_m", "EI_Nm2", "mass_kg_per_m", "continuity"}) bridge.erase(key);
    bridge["decks"] = decks;
    bridge["joint_gap_m"] = o.joint_gap_m;
  }
  if (kept > 2) bridge["rayleigh_modes"] = {1, kept};
  // A deck with torsion (issue 40): its keys as the campaign reads them (each deck's GJ and I_p on a viaduct),
  // and the HSLM group on the FE model, as moving forces, each track loaded in turn. A modal group runs there
  // too now (the torsional modes kept, the loads on the loaded track's line), and under this init's track
  // model it reads the deck acceleration higher (conservative; its lumped deck neither spreads the axle loads
  // through rail and ballast nor damps them in the track's layers) and about 20 times faster. The FE group
  // stays the default because it is the complete one: its cases record the dynamic twist under HSLM
  // (deck_twist_dynamic, EN 1990 A2.4.4.2.2 "from the dynamic analysis"), which a modal group does not, so
  // that with a modal HSLM group the twist at a torsional resonance would rest on the comfort train alone;
  // and its Rayleigh fit's damping of each torsional mode is guarded (an over-damped one is warned and the
  // deck acceleration cannot pass). Measured on this init's 25 m example deck (1 m elements, zhai2004) with
  // HSLM-A1 at 195 km/h, its torsional resonance: FE 1.95 m/s² and 0.53 mm/3m in 9.2 s of CPU for both
  // tracks, modal 2.35 m/s² and no dynamic twist in 0.46 s. The printed reason says how to add the modal reading.
  const bool torsion = o.GJ_Nm2 != 0;
  if (!torsion && (o.torsional_inertia_kgm2_per_m != 0 || o.deck_width_m != 0 || !o.tracks_m.empty()))
    throw viaduct::InputError("--GJ", "missing, expected --GJ (N·m²) with --torsional-inertia, --deck-width and --tracks");
  if (torsion && o.torsional_inertia_kgm2_per_m == 0)
    throw viaduct::InputError("--torsional-inertia", "missing beside --GJ, expected the deck's mass polar moment, kg·m²/m");
  if (torsion && o.deck_width_m == 0)
    throw viaduct::InputError("--deck-width", "missing beside --GJ, expected the deck's width, m");
  if (torsion) {
    for (json* d : viaduct_of_decks ? std::vector<json*>{} : std::vector<json*>{&bridge})
      (*d)["GJ_Nm2"] = o.GJ_Nm2, (*d)["torsional_inertia_kgm2_per_m"] = o.torsional_inertia_kgm2_per_m;
    if (viaduct_of_decks)
      for (json& d : bridge["decks"]) d["GJ_Nm2"] = o.GJ_Nm2, d["torsional_inertia_kgm2_per_m"] = o.torsional_inertia_kgm2_per_m;
    bridge["deck_width_m"] = o.deck_width_m;
    if (!o.tracks_m.empty()) {
      bridge["tracks"] = json::array();
      for (double e : o.tracks_m) bridge["tracks"].push_back({{"eccentricity_m", e}});
    }
    why.push_back("a deck with torsion (GJ = " + format_number(o.GJ_Nm2) +
                  " N·m², I_p = " + format_number(o.torsional_inertia_kgm2_per_m) + " kg·m²/m, " +
                  std::to_string(std::max<std::size_t>(1, o.tracks_m.size())) +
                  " track(s), each loaded in turn): HSLM-A as moving forces on the FE model, whose cases record the dynamic "
                  "twist under HSLM (a modal group does not), the deck twist static and dynamic (docs/campaign.md, "
                  "\"Torsion and several tracks\"); slower than the modal solver, and under the track model it reads the "
                  "deck acceleration lower than a modal group (whose lumped deck neither spreads nor damps the loads in the "
                  "track): add {\"name\": \"hslm_modal\", \"solver\": \"modal\", \"trains\": [\"HSLM-A\"]} to "
                  "trains for that conservative reading beside it");
  }
  // The deck's lateral bending stiffness (issue 40): on the bridge, or on every deck of a viaduct.
  if (o.EI_lateral_Nm2 < 0 || !std::isfinite(o.EI_lateral_Nm2))
    throw viaduct::InputError(
        "--EI-lateral", "found " + format_number(o.EI_lateral_Nm2) + ", expected the deck's lateral bending stiffness > 0, N·m²");
  if (o.EI_lateral_Nm2 != 0) {
    if (viaduct_of_decks)
      for (json& d : bridge["decks"]) d["EI_lateral_Nm2"] = o.EI_lateral_Nm2;
    else bridge["EI_lateral_Nm2"] = o.EI_lateral_Nm2;
    why.push_back("the deck's lateral bending stiffness EI_lateral = " + format_number(o.EI_lateral_Nm2) +
                  " N·m²: the first lateral frequency checked (EN 1990 A2.4.4.2.4(3)) once limits.lateral_frequency_hz is "
                  "given with its source");
  }
  const std::string hslm_solver = torsion ? "moving_forces" : "modal";
  json checks = {{"deck", ballasted ? "ballasted" : "direct_fastening"},
                 {"line_speed_kmh", o.line_speed_kmh},
                 {"comfort", "very_good"},
                 {"statistic", "max"},
                 {"determinant_length_m", longest}};
  if (viaduct_of_decks) checks.erase("determinant_length_m");  // each deck's L_Φ is its own span
  return {{"schema", viaduct::campaigns::campaign_schema},
          {"name", name},
          {"description", description},
          {"bridge", bridge},
          {"track", track_json},
          {"interaction_solver", {{"dt_s", dt}}},
          {"outputs", {{"vehicles", coaches}}},
          {"trains",
           json::array(
               {{{"name", "hslm"}, {"solver", hslm_solver}, {"trains", {"HSLM-A"}}},
                {{"name", "comfort"}, {"interaction", true}, {"trains", {comfort_train}}, {"speeds", {{"kmh", comfort_kmh}}}}})},
          {"speeds", {{"eurocode", {{"max_line_speed_kmh", o.line_speed_kmh}}}}},
          {"checks", checks},
          {"max_cases", 20000}};
}

// `viaduct init --line bridges.csv`: the shared part of `starter` — HSLM-A on the modal solver over the
// EN 1991-2 6.4.6.2 speeds, the ICE 2 comfort group on the Zhai 2004 track, the checks — with the bridges of
// the CSV (docs/campaign.md, "A whole line"). The comfort speeds run from the lowest line speed of the line
// (--line-speed and every row's line_speed_kmh) to 1.2 × the highest, so that every bridge's speed range is
// covered; each bridge's data (EI or n0, damping, continuity, mass_includes_track) are its row's.
// torsion_rows: the rows whose deck has torsion (GJ_Nm2): their HSLM group runs as moving forces on the FE model,
// as `init` writes it for one such bridge — a modal group records no twist, so the dynamic twist under HSLM
// (EN 1990 A2.4.4.2.2(1)) would be missing and deck_twist_dynamic incomplete; the other rows' stays modal.
json line_starter(const InitOptions& o, const std::string& csv_ref, const std::vector<double>& row_speeds,
                  const std::vector<std::string>& torsion_rows, std::vector<std::string>& why) {
  using viaduct::format_number;
  if (!(o.line_speed_kmh >= 40 && o.line_speed_kmh <= 500))
    throw viaduct::InputError("--line-speed",
                              "found " + format_number(o.line_speed_kmh) + ", expected the line speed, 40 to 500 km/h");
  const bool ballasted = o.deck == "ballasted";
  if (!ballasted && o.deck != "direct_fastening" && o.deck != "ballastless" && o.deck != "slab_track")
    throw viaduct::InputError("--deck", "found \"" + o.deck + "\", expected ballasted or direct_fastening (slab track)");
  double v_low = o.line_speed_kmh, v_high = o.line_speed_kmh;
  for (double v : row_speeds) {
    v_low = std::min(v_low, v);
    v_high = std::max(v_high, v);
  }
  const double v_max = 1.2 * v_high;
  const json track = ballasted ? json{{"preset", "zhai2004"}} : json{{"preset", "zhai2004"}, {"ballast_on_bridge", false}};
  const std::optional<viaduct::TrackInput> t = viaduct::parse_track(track, "/track");
  const double rail_element_m = t->sleeper_spacing_m / t->rail_elements_per_sleeper;
  // ν = v·dt/h ≤ 0.2 at the fastest speed (docs/interaction.md), rounded down to 0.01 ms, as for one bridge.
  const double dt = std::floor(0.2 * rail_element_m / (v_max / 3.6) * 1e5) / 1e5;
  const std::vector<int> coaches = passenger_vehicles(comfort_train);
  const double approach_m = std::max(30.0, 10.0 * std::ceil(v_max / 3.6 / slowest_vehicle_mode_hz(comfort_train) / 10.0));
  json track_json = track;
  track_json["approach_m"] = approach_m;
  std::vector<double> comfort_kmh;
  for (double v = v_low; v < v_max - 1e-9; v += 5.0) comfort_kmh.push_back(v);
  comfort_kmh.push_back(v_max);
  why.push_back("bridges: the rows of " + csv_ref + ", each run as its own campaign into DIR/bridges/<name>/");
  const bool torsion = !torsion_rows.empty();
  if (torsion) {
    std::string names;
    for (const std::string& n : torsion_rows) names += (names.empty() ? "" : ", ") + n;
    why.push_back(
        "trains: the ten HSLM-A (EN 1991-2 6.4.6.1.1) on the modal solver, modes up to max(30 Hz, 1.5 n0, n3), "
        "on the bridges without torsion; as moving forces on the FE model on those with (\"for_bridges\"): " +
        names + (torsion_rows.size() == 1 ? " has" : " have") +
        " a deck with torsion, whose dynamic twist under HSLM (EN 1990 A2.4.4.2.2(1)) a modal group does not "
        "record (slower than the modal solver, and under the track model it reads the deck acceleration lower: "
        "add {\"name\": \"hslm_modal\", \"solver\": \"modal\", \"trains\": [\"HSLM-A\"], "
        "\"for_bridges\": \"with_torsion\"} to trains for that reading beside it)");
  } else {
    why.push_back("trains: the ten HSLM-A (EN 1991-2 6.4.6.1.1) on the modal solver, modes up to max(30 Hz, 1.5 n0, n3)");
  }
  why.push_back(std::string("comfort: ") + comfort_train + " as multibody vehicles (interaction, Zhai 2004 track" +
                (ballasted ? "" : " without ballast on the deck") + ") every 5 km/h from " + format_number(v_low) + " to 1.2 × " +
                format_number(v_high) + " km/h (the line's lowest and highest line speeds), its " +
                std::to_string(coaches.size()) + " passenger coaches recorded (EN 1990 A2.4.4.3); interaction dt = " +
                format_number(dt * 1e3) + " ms, approach " + format_number(approach_m) + " m");
  why.push_back("speeds: EN 1991-2 6.4.6.2, from 40 m/s to 1.2 × the line speed (" + format_number(o.line_speed_kmh) +
                " km/h, or a row's line_speed_kmh), refined around every resonance");
  why.push_back("the rows need mass_includes_track (with the track model) and, for several spans, continuity");
  json trains = json::array({{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A"}}}});
  if (torsion) {  // a line's groups for some bridges (campaigns/run/line.cpp keep_groups_for)
    trains[0]["for_bridges"] = "without_torsion";
    trains.push_back({{"name", "hslm"}, {"solver", "moving_forces"}, {"trains", {"HSLM-A"}}, {"for_bridges", "with_torsion"}});
  }
  trains.push_back({{"name", "comfort"}, {"interaction", true}, {"trains", {comfort_train}}, {"speeds", {{"kmh", comfort_kmh}}}});
  std::string description =
      "Starter line campaign written by `viaduct init --line`: EN 1991-2 §6.4.6 dynamic check of every "
      "bridge of the line under HSLM-A, with comfort. ";
  for (const auto& w : why) description += w + ". ";
  return {{"schema", viaduct::campaigns::campaign_schema},
          {"name", o.name.empty() ? "line: HSLM-A, " + format_number(o.line_speed_kmh) + " km/h" : o.name},
          {"description", description},
          {"bridges", {{"csv", csv_ref}}},
          {"track", track_json},
          {"interaction_solver", {{"dt_s", dt}}},
          {"outputs", {{"vehicles", coaches}}},
          {"trains", trains},
          {"speeds", {{"eurocode", {{"max_line_speed_kmh", o.line_speed_kmh}}}}},
          {"checks",
           {{"deck", ballasted ? "ballasted" : "direct_fastening"},
            {"line_speed_kmh", o.line_speed_kmh},
            {"comfort", "very_good"},
            {"statistic", "max"}}},
          {"max_cases", 20000}};
}

// --line: the CSV's rows read (their faults named at row and column), the line starter validated whole
// (every bridge's campaign, as `viaduct run` will) and only then written.
void write_line_starter(const InitOptions& o) {
  namespace vc = viaduct::campaigns;
  for (const auto& [given, flag] : std::vector<std::pair<bool, const char*>>{{!o.spans_m.empty(), "--spans"},
                                                                             {o.mass_kg_per_m != 0, "--mass"},
                                                                             {o.EI_Nm2 != 0, "--EI"},
                                                                             {o.n0_hz != 0, "--n0"},
                                                                             {!o.bridge_type.empty(), "--bridge-type"},
                                                                             {!o.continuity.empty(), "--continuity"}})
    if (given)
      throw viaduct::InputError(flag, std::string("found ") + flag + " with --line, expected each bridge's data in its row");
  const std::filesystem::path out_dir = std::filesystem::absolute(o.output).parent_path();
  std::error_code ec;
  std::filesystem::path ref = std::filesystem::relative(std::filesystem::absolute(o.line_csv), out_dir, ec);
  if (ec || ref.empty()) ref = std::filesystem::absolute(o.line_csv);
  // The rows' own line speeds, for the comfort group's speeds (the rows are read again, strictly, below).
  const json probe = {{"schema", vc::campaign_schema}, {"bridges", {{"csv", ref.string()}}}};
  std::vector<double> row_speeds;
  std::vector<std::string> torsion_rows;
  for (const vc::LineBridge& b : vc::line_bridges(probe, out_dir.string())) {
    if (b.columns.contains("line_speed_kmh")) row_speeds.push_back(b.columns["line_speed_kmh"].get<double>());
    if (b.campaign.at("bridge").contains("GJ_Nm2")) torsion_rows.push_back(b.name);  // a CSV row is one deck
  }
  std::vector<std::string> why;
  const json line = line_starter(o, ref.string(), row_speeds, torsion_rows, why);
  vc::RunOptions ro;
  ro.base_dir = out_dir.string();
  const std::vector<vc::LineBridge> bridges = vc::line_bridges(line, ro.base_dir);
  vc::validate_line(bridges, ro);
  vc::write_file_atomically(o.output, line.dump(1) + "\n");
  std::printf("viaduct init: wrote %s (a line of %zu bridges from %s)\n", o.output.c_str(), bridges.size(), ref.c_str());
  for (const auto& w : why) std::printf("  %s\n", w.c_str());
  std::printf("next: viaduct validate %s, then viaduct run %s -o DIR (docs/campaign.md, \"A whole line\")\n", o.output.c_str(),
              o.output.c_str());
}

}  // namespace

void add_init_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "init", "Write a starter campaign for one bridge: HSLM-A, the line speed, ICE 2 comfort (docs/tutorial.md)");
  static InitOptions o;
  cmd->add_option("-o,--output", o.output, "the campaign file to write")->required();
  cmd->add_option("--spans", o.spans_m, "span lengths in m, e.g. 20,20 (not with --line)")->delimiter(',');
  cmd->add_option("--mass", o.mass_kg_per_m, "deck mass per metre including ballast and track, kg/m (not t/m)");
  cmd->add_option("--EI", o.EI_Nm2, "bending stiffness, N·m² (or --n0)");
  cmd->add_option("--n0", o.n0_hz, "first bending frequency, Hz (or --EI)");
  cmd->add_option("--bridge-type", o.bridge_type,
                  "steel_or_composite, prestressed_concrete or filler_beam_or_reinforced_concrete (Table 6.6)");
  cmd->add_option("--line-speed", o.line_speed_kmh, "maximum line speed, km/h")->required();
  cmd->add_option("--deck", o.deck, "ballasted (3.5 m/s²) or direct_fastening (slab track, 5 m/s²; ballastless accepted)");
  cmd->add_option("--continuity", o.continuity,
                  "required with several spans: continuous (one deck over the piers) or simply_supported (a viaduct: a "
                  "deck per span, a joint at every pier)");
  cmd->add_option("--joint-gap", o.joint_gap_m, "with --continuity simply_supported: the joint gap at the piers, m (0.1)");
  cmd->add_option("--GJ", o.GJ_Nm2, "a deck with torsion (issue 40): its torsional stiffness GJ, N·m²");
  cmd->add_option("--torsional-inertia", o.torsional_inertia_kgm2_per_m,
                  "with --GJ: the deck's mass polar moment per metre (ballast and tracks included), kg·m²/m");
  cmd->add_option("--deck-width", o.deck_width_m, "with --GJ: the deck's width, m");
  cmd->add_option("--EI-lateral", o.EI_lateral_Nm2,
                  "the deck's lateral bending stiffness (issue 40: EN 1990 A2.4.4.2.4's lateral checks), N·m²");
  cmd->add_option("--tracks", o.tracks_m,
                  "with --GJ: the tracks' eccentricities, m, e.g. --tracks=-2.35,2.35 (default one on the axis)")
      ->delimiter(',');
  cmd->add_option("--name", o.name, "campaign name");
  cmd->add_flag("--force", o.force, "overwrite an existing file");
  cmd->add_option("--line", o.line_csv,
                  "a CSV of bridges (docs/campaign.md, \"A whole line\"): write a starter line campaign over them");
  cmd->callback([] {
    viaduct::cli::run_guarded([] {
      if (std::filesystem::exists(o.output) && !o.force)
        throw viaduct::InputError("-o", "found an existing " + o.output + ", expected a new file (or --force to overwrite it)");
      if (!o.line_csv.empty()) {
        write_line_starter(o);
        return 0;
      }
      std::vector<std::string> why;
      const json c = starter(o, why);
      // Parsed back as `viaduct run` will parse it: a starter is a valid campaign or it is not written.
      const viaduct::campaigns::Campaign parsed = viaduct::campaigns::parse_campaign(c);
      const std::size_t n = viaduct::campaigns::count_cases(parsed);
      viaduct::campaigns::write_file_atomically(o.output, c.dump(1) + "\n");
      std::printf("viaduct init: wrote %s (%zu cases, hash %s)\n", o.output.c_str(), n, parsed.hash.c_str());
      for (const auto& w : why) std::printf("  %s\n", w.c_str());
      std::printf("next: viaduct plan %s, then viaduct run %s -o DIR (docs/tutorial.md)\n", o.output.c_str(), o.output.c_str());
      return 0;
    });
  });
}
