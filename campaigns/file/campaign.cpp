#include "campaigns/file/campaign.hpp"

#include "campaigns/file/campaign_sections.hpp"
#include "campaigns/file/tracks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "engine/coupled_passage.hpp"
#include "engine/modes.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"
#include "psd/irregularity_input.hpp"
#include "psd/errors.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;
using namespace detail;

Statistic parse_statistic(const std::string& s, const std::string& ptr) {
  Statistic st;
  st.name = s;
  // Upper fractiles only: a check's value is a characteristic one (EN 1990 4.1.2(1): a 95 % fractile), and
  // below the median a response is exceeded more often than not ("p0", the least realisation, passed a deck
  // whose five realisations reached 0.80 at 0.56 m/s²).
  const std::string expected = ", expected \"mean\", \"max\", \"pNN\" (50 <= NN <= 100) or \"mean+Kstd\"";
  if (s == "mean") {
    st.kind = Statistic::Kind::mean;
  } else if (s == "max") {
    st.kind = Statistic::Kind::max;
  } else if (s.size() > 1 && s[0] == 'p') {
    char* end = nullptr;
    const double p = std::strtod(s.c_str() + 1, &end);
    if (*end != '\0' || !(p >= 50.0 && p <= 100.0)) throw InputError(ptr, "found \"" + s + "\"" + expected);
    st.kind = Statistic::Kind::percentile;
    st.value = p;
  } else if (s.rfind("mean+", 0) == 0 && s.size() > 8 && s.substr(s.size() - 3) == "std") {
    char* end = nullptr;
    const std::string k = s.substr(5, s.size() - 8);
    const double kv = std::strtod(k.c_str(), &end);
    // Finite K only: "mean+infstd" gave an infinite statistic and a silently missing verdict (issue 18).
    if (k.empty() || *end != '\0' || !(kv >= 0.0 && kv <= 10.0))
      throw InputError(ptr, "found \"" + s + "\"" + expected + " with 0 <= K <= 10");
    st.kind = Statistic::Kind::mean_plus_k_std;
    st.value = kv;
  } else {
    throw InputError(ptr, "found \"" + s + "\"" + expected);
  }
  return st;
}

const char* to_string(GroupSolver s) {
  switch (s) {
    case GroupSolver::moving_forces: return "moving_forces";
    case GroupSolver::interaction: return "interaction";
    case GroupSolver::modal: return "modal";
  }
  return "?";
}

bool IrregularitySpec::has_random() const {
  for (const auto& b : band_sets)
    if (!b.smooth) return true;
  return false;
}

const std::map<std::string, std::vector<std::string>>& campaign_keys() {
  static const std::map<std::string, std::vector<std::string>> k = {
      {"",
       {"schema", "name", "description", "bridge", "track", "solver", "interaction_solver", "outputs", "trains", "speeds",
        "irregularities", "checks", "max_cases", "convergence", "speed_refinement", "start", "limits", "bounds", "uncertain"}},
      {"/uncertain",
       {"parameters", "samples", "design", "seed", "irregularities", "sensitivity", "correlation", "confidence", "characteristic",
        "bootstrap", "adaptive"}},
      {"/uncertain/adaptive", {"check", "estimate", "half_width", "initial_samples", "max_samples"}},
      {"/uncertain/parameters/*",
       {"pointer", "name", "distribution", "source", "lower", "upper", "mean", "std", "cov", "mu_ln", "sigma_ln", "min", "max"}},
      {"/bounds", {"preset", "ballast_kg_per_m", "variants"}},
      {"/bounds/variants/*", {"name", "mass_factor", "ballast_mass_factor", "EI_factor", "source"}},
      {"/trains/*", {"name", "solver", "interaction", "trains", "speeds", "modal", "permitted_speed_kmh"}},
      {"/trains/*/trains/*", {"name", "train", "axles"}},
      {"/trains/*/modal", {"damping_ratio", "cutoff_hz", "n_modes", "load_distribution", "steps_per_period", "free_vibration_s"}},
      {"/speeds", {"kmh", "from_kmh", "to_kmh", "step_kmh", "eurocode"}},
      {"/speeds/eurocode",
       {"max_line_speed_kmh", "min_kmh", "max_speed_factor", "step_kmh", "refine_step_kmh", "refine_halfwidth_kmh", "max_order"}},
      {"/irregularities",
       {"smooth", "psd", "bands", "sigma_mm", "quality", "scaling", "realisations", "seed", "dx_m", "defects"}},
      {"/irregularities/psd", {"table"}},
      {"/irregularities/bands/*", {"wavelength_m"}},    // a band set of one user band
      {"/irregularities/bands/*/*", {"wavelength_m"}},  // a user band inside a set
      {"/irregularities/quality", {"en13848_class", "speed_kmh"}},
      {"/irregularities/defects/*", {"type", "x_m", "length_m", "depth_mm"}},
      {"/outputs", {"sections_m", "vehicles", "wheels", "keep_histories", "acceleration_cutoff_hz"}},
      {"/checks",
       {"deck", "line_speed_kmh", "comfort", "statistic", "percentiles", "determinant_length_m", "maintenance", "lm71_alpha",
        "heavy_traffic", "track_twist_mm_per_3m", "lateral_actions"}},
      {"/checks/lateral_actions/*", {"name", "force_N", "line_load_N_per_m", "source"}},
  };
  static const std::map<std::string, std::vector<std::string>> with_limits = [] {
    auto m = k;
    std::vector<std::string> top = {"file"};
    for (const auto& [key, member] : eurocode::DesignLimits::keys()) {
      top.push_back(key);
      m["/limits/" + key] = {"value", "source"};
    }
    for (const auto& [key, member] : eurocode::DesignLimits::optional_keys()) {  // no default: outside keys()
      top.push_back(key);
      m["/limits/" + key] = {"value", "source"};
    }
    m["/limits"] = top;
    return m;
  }();
  return with_limits;
}

std::string band_set_name(const std::vector<psd::Band>& bands) {
  std::string s;
  for (const auto& b : bands) {
    if (!s.empty()) s += "+";
    if (b.name == "D1" || b.name == "D2" || b.name == "D3") s += b.name;
    else s += fmt(b.lambda_min_m) + "-" + fmt(b.lambda_max_m) + "m";
  }
  return s;
}

// Bumped whenever the same normalised campaign expands to other cases or other physics (speed grid,
// bridge mass of the modal groups …): a folder of an older expansion is then refused as "another
// campaign" instead of being resumed into a mixed or conflicting store.
constexpr const char* expansion_revision = "expansion/2 (issue 17: decimal speed grid, modal track mass, band limit)";

std::string campaign_hash(const json& normalised) {
  // nlohmann's object is a std::map: keys sorted, canonical.
  const std::string s = normalised.dump() + "\n" + expansion_revision;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64-bit offset basis
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ull;  // FNV prime
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

BridgeInput modal_bridge(const BridgeInput& bridge, const std::optional<TrackInput>& track) {
  BridgeInput b = bending_deck(bridge);
  for (double& m : b.mass_kg_per_m) m += track_mass_on_deck_kg_per_m(track);
  for (auto& span : b.segments)  // a span of segments (issue 39): the track's mass on each
    for (SpanSegment& s : span) s.mass_kg_per_m += track_mass_on_deck_kg_per_m(track);
  return b;
}

double en_acceleration_cutoff_hz(const Campaign& c, int v) {
  const std::size_t i = static_cast<std::size_t>(v);
  const double n3_t = i < c.variant_n3_torsion_hz.size() ? c.variant_n3_torsion_hz[i] : 0.0;
  return eurocode::acceleration_cutoff_hz(c.variant_n0_hz.at(i), std::max(c.variant_n3_hz.at(i), n3_t));
}

std::optional<eurocode::BridgeType> bridge_type_of_deck(const Campaign& c, int d) {
  return c.deck_bridge_type.empty() ? c.bridge_type : c.deck_bridge_type.at(static_cast<std::size_t>(d));
}

const std::string& damping_source_of_deck(const Campaign& c, int d) {
  return c.deck_damping_source.empty() ? c.damping_source : c.deck_damping_source.at(static_cast<std::size_t>(d));
}

BridgeInput variant_bridge(const Campaign& c, int v) {
  const BridgeVariant& bv = c.variants.at(static_cast<std::size_t>(v));
  if (bv.overrides) return bv.bridge;
  BridgeInput b = c.bridge;
  for (double& m : b.mass_kg_per_m) m *= bv.mass_factor;
  for (double& ei : b.EI_Nm2) ei *= bv.EI_factor;
  // A deck with torsion (issue 40): the mass polar moment with the mass, the same ratio (the mass bounds of
  // EN 1991-2 6.4.6.3.2 move the deck's mass, which carries its polar moment with it; GJ stays).
  for (double& ip : b.torsional_inertia_kgm2_per_m) ip *= bv.mass_factor;
  for (auto& span : b.segments)
    for (SpanSegment& s : span) s.mass_kg_per_m *= bv.mass_factor, s.EI_Nm2 *= bv.EI_factor;
  return b;
}

std::optional<TrackInput> variant_track(const Campaign& c, int v) {
  if (c.variants.at(static_cast<std::size_t>(v)).overrides) return c.variants[static_cast<std::size_t>(v)].track;
  std::optional<TrackInput> t = c.track;
  if (t) t->ballast_mass_kg *= c.variants.at(static_cast<std::size_t>(v)).ballast_mass_factor;
  return t;
}

namespace {
// Issue 18: what every case costs, from the inputs, before anything is built — the slowest speed of each
// group over the longest path (rail and train) in steps and recorded values, and a step that resolves
// the bridge's first mode (at least 4 steps per period of the highest n0 of any variant).
void check_campaign_extent(const Campaign& c, const json& root, const std::string& isec) {
  const double n0_max = *std::max_element(c.variant_n0_hz.begin(), c.variant_n0_hz.end());
  double cutoff_max = 0.0;  // the highest EN cut-off of any variant: the modal solver's top frequency
  for (std::size_t v = 0; v < c.variant_n0_hz.size(); ++v)
    cutoff_max = std::max(cutoff_max, en_acceleration_cutoff_hz(c, static_cast<int>(v)));
  const double rail = c.bridge.length_m() + (c.track ? c.track->approach_m + c.track->after_m : 0.0);
  for (const TrainGroup& g : c.groups) {
    if (g.speeds_m_per_s.empty() || g.variant != 0) continue;  // variants share the nominal geometry
    const std::string gp = "/trains/" + std::to_string(g.source_index);
    const std::string speeds_ptr =
        root.at("trains").at(static_cast<std::size_t>(g.source_index)).contains("speeds") ? gp + "/speeds" : "/speeds";
    double train_length = 0.0;
    for (const TrainEntry& t : g.trains) {
      for (const Axle& a : t.axles) train_length = std::max(train_length, a.offset_m);
      if (t.multibody) {
        try {
          train_length = std::max(train_length, TrainModel::build(*t.multibody).length_m());
        } catch (const std::invalid_argument& e) {
          throw InputError(gp + "/trains", std::string("found a train the vehicle model rejects: ") + e.what());
        }
      }
    }
    const double v_min = g.speeds_m_per_s.front();
    if (g.solver == GroupSolver::modal) {
      // Steps of the modal solver: steps_per_period per period of the highest mode kept.
      const double f_max = g.modal.cutoff_hz ? *g.modal.cutoff_hz : cutoff_max;
      const double steps =
          ((c.bridge.length_m() + train_length) / v_min + g.modal.free_vibration_s) * f_max * g.modal.steps_per_period;
      if (!(steps <= max_passage_steps))
        throw InputError(speeds_ptr, "found " + fmt(v_min * 3.6) + " km/h: about " + fmt(std::ceil(steps)) +
                                         " modal steps, expected at most " + fmt(max_passage_steps) + " (a higher speed)");
      continue;
    }
    const bool ia = g.solver == GroupSolver::interaction;
    const SolverSettings st = case_solver(c, g, v_min);
    const std::string dt_ptr = std::string("/") + (ia ? isec : std::string("solver")) + "/dt_s";
    const double sections = static_cast<double>(c.outputs.sections_m.size());
    double columns = 1.0 + 4.0 * sections;
    if (ia)
      columns +=
          3.0 * static_cast<double>(c.outputs.wheels.size()) + 2.0 * (c.outputs.vehicles ? c.outputs.vehicles->size() : 30.0);
    check_passage_extent(rail + train_length, v_min, st, columns, speeds_ptr, dt_ptr);
    check_step_resolves_bridge(st.dt_s, n0_max, dt_ptr);  // the stiffest variant's n0
  }
}
}  // namespace

// What identifies the cases of an uncertain study: its laws, design and every run's values (a digest, so
// that a change of the sampler can never resume into another sample's rows); not the estimators'
// settings (confidence, bootstrap, characteristic) nor the labels (name, source), which change only the
// summary, as "convergence" (a finished folder re-exports with new ones).
static json uncertain_hash_form(const json& norm, const UncertainSpec& u) {
  if (!u.enabled()) return norm;
  json h = norm;
  json& un = h["uncertain"];
  for (const char* k : {"confidence", "bootstrap", "characteristic"}) un.erase(k);
  // Adaptive: a stage's N is not the campaign's identity (every stage resumes the one before); the first
  // initial_samples runs' values are (a Sobol' design's prefix is every stage's).
  const std::size_t digest_runs = u.adaptive.enabled ? static_cast<std::size_t>(u.adaptive.initial_samples) : u.runs.size();
  if (u.adaptive.enabled) un.erase("samples");
  for (json& p : un["parameters"]) {
    p.erase("name");
    p.erase("source");
  }
  json values = json::array();
  for (std::size_t r = 0; r < std::min(digest_runs, u.runs.size()); ++r) values.push_back(u.runs[r].values);
  un["run_values_digest"] = campaign_hash(values);
  return h;
}

namespace {

// /schema, /name and /description.
void parse_identity(const JsonObject& o, const json& root, Campaign& c, json& norm) {
  const std::string schema = o.has("schema") ? o.string("schema") : std::string();
  if (schema != campaign_schema)
    throw InputError("/schema", "found " + (o.has("schema") ? describe_json(root.at("schema")) : std::string("nothing")) +
                                    ", expected \"" + campaign_schema + "\"");
  norm["schema"] = campaign_schema;
  c.name = o.string_or("name", "");
  c.description = o.string_or("description", "");
  // A 40 000-character name took 55 s to run (it is in every key and report line, issue 18).
  if (c.name.size() > max_name_chars)
    throw InputError(
        "/name", "found " + std::to_string(c.name.size()) + " characters, expected at most " + std::to_string(max_name_chars));
  if (c.description.size() > 100 * max_name_chars)
    throw InputError("/description", "found " + std::to_string(c.description.size()) + " characters, expected at most " +
                                         std::to_string(100 * max_name_chars));
  norm["name"] = c.name;
  norm["description"] = c.description;
}

// /bridge, /track, /solver and /interaction_solver; returns the section the interaction solver came
// from ("interaction_solver" if given, else "solver").
// The bridge's design keys that the engine does not read (its Table 6.6 row, a damping's source; the
// engine's parser only takes them as strings): read and checked here.
// The Table 6.6 row and the damping's source of a bridge or of one deck of a viaduct (issue 39).
void read_damping_design(const JsonObject& b, std::optional<eurocode::BridgeType>& type, std::string& source) {
  if (b.has("bridge_type")) {
    const std::string t = b.string("bridge_type");
    std::string names;
    std::optional<eurocode::BridgeType> found;
    for (auto row : {eurocode::BridgeType::steel_or_composite, eurocode::BridgeType::prestressed_concrete,
                     eurocode::BridgeType::filler_beam_or_reinforced_concrete}) {
      if (t == eurocode::to_string(row)) found = row;
      names += (names.empty() ? "\"" : ", \"") + std::string(eurocode::to_string(row)) + "\"";
    }
    type = found;
    if (!type)
      throw InputError(b.pointer("bridge_type"), "found \"" + t + "\", expected one of " + names + " (EN 1991-2 Table 6.6)");
  }
  if (b.has("damping_source")) {
    source = b.string("damping_source");
    if (source.empty())
      throw InputError(b.pointer("damping_source"),
                       "found \"\", expected the source of the damping (a measurement, the authority's value)");
  }
}

json bridge_design_data(const JsonObject& o, Campaign& c) {
  json bridge = o.at("bridge");
  if (!bridge.is_object()) return bridge;  // parse_bridge names what is wrong
  const JsonObject b(bridge, o.pointer("bridge"));
  read_damping_design(b, c.bridge_type, c.damping_source);
  // A viaduct's decks, each its own row and source or the bridge's (issue 39).
  if (b.has("decks") && b.at("decks").is_array() && b.at("decks").size() == 1 && b.at("decks")[0].is_object())
    read_damping_design(JsonObject(b.at("decks")[0], json_pointer_append(b.pointer("decks"), 0)), c.bridge_type,
                        c.damping_source);  // one deck: the bridge
  else if (b.has("decks") && b.at("decks").is_array())
    for (std::size_t d = 0; d < b.at("decks").size(); ++d) {
      if (!b.at("decks")[d].is_object()) break;  // parse_bridge names what is wrong
      std::optional<eurocode::BridgeType> type = c.bridge_type;
      // The bridge's source vouches for the bridge's ratio: a deck with a ratio of its own needs its own source.
      const json& deck = b.at("decks")[d];
      const json bridge_zeta = bridge.contains("damping_ratio") ? bridge["damping_ratio"] : json(0.0);
      const bool own_ratio = deck.contains("damping_ratio") && deck["damping_ratio"] != bridge_zeta;
      std::string source = own_ratio ? std::string() : c.damping_source;
      read_damping_design(JsonObject(deck, json_pointer_append(b.pointer("decks"), d)), type, source);
      c.deck_bridge_type.push_back(type);
      c.deck_damping_source.push_back(source);
    }
  return bridge;
}

const char* parse_model_and_solvers(const JsonObject& o, const json& root, Campaign& c, json& norm) {
  // A viaduct too (issue 39); a deck with torsion and tracks (issue 40, campaigns/file/tracks.hpp).
  c.bridge = parse_bridge(read_deck_tracks(bridge_design_data(o, c), o.pointer("bridge"), c), o.pointer("bridge"), true, true);
  c.track = o.has("track") ? parse_track(o.at("track"), o.pointer("track")) : std::nullopt;
  c.mass_given_kg_per_m = c.bridge.mass_kg_per_m;
  c.mass_given_includes_track = c.track && c.bridge.mass_includes_track.value_or(false);
  const BridgeInput given = c.bridge;
  (void)settle_track_mass(c.bridge, c.track, o.pointer("bridge"), true);
  norm["bridge"] = bridge_json(c.bridge);
  c.track_mass_on_deck_kg_per_m = track_mass_on_deck_kg_per_m(c.track);
  check_deck_tracks(c, given, norm["bridge"]);
  if (c.bridge_type) norm["bridge"]["bridge_type"] = eurocode::to_string(*c.bridge_type);
  if (!c.damping_source.empty()) norm["bridge"]["damping_source"] = c.damping_source;
  for (std::size_t d = 0; d < c.deck_bridge_type.size(); ++d) {  // a deck's own (issue 39): where it differs
    json& deck = norm["bridge"]["decks"][d];
    if (c.deck_bridge_type[d] != c.bridge_type) deck["bridge_type"] = eurocode::to_string(*c.deck_bridge_type[d]);
    if (c.deck_damping_source[d] != c.damping_source && !c.deck_damping_source[d].empty())
      deck["damping_source"] = c.deck_damping_source[d];
  }
  norm["track"] = track_json(c.track);
  // A section or dt_s left out is "auto" (issue 38): chosen once the bridge's frequencies are known.
  c.solver = parse_solver(o.has("solver") ? o.at("solver") : json::object(), "/solver");
  // As MODEL.json (model_file/model_json.cpp): interaction passages default to the Bossak scheme (ρ∞ = 0.9)
  // unless their solver section names them (SolverSettings explains the numerical dissipation). The
  // interaction solver is `interaction_solver` if given, else `solver`.
  const char* isec = o.has("interaction_solver") ? "interaction_solver" : "solver";
  SolverSettings is = parse_solver(o.has(isec) ? o.at(isec) : json::object(), std::string("/") + isec);
  if (!(o.has(isec) && names_scheme(root[isec]))) default_interaction_scheme(is);
  c.interaction_solver = is;
  norm["solver"] = solver_json(c.solver);
  norm["interaction_solver"] = solver_json(*c.interaction_solver);
  return isec;
}

// A band limit of the FE deck accelerations below EN 1990 A2.4.4.2.1(4)P's max(30 Hz, 1.5 n0, n3) removes
// response the check must keep (1 Hz turned a 9.8 m/s² fail into a 0.9 m/s² pass): refused; above it,
// more is kept, which is allowed. Every bridge variant's cut-off counts.
void check_acceleration_cutoff(const Campaign& c) {
  const double cut = c.outputs.acceleration_cutoff_hz;
  if (cut == 0.0) return;  // the EN cut-off of each variant
  double en = 0.0;
  for (std::size_t v = 0; v < c.variant_n0_hz.size(); ++v) en = std::max(en, en_acceleration_cutoff_hz(c, static_cast<int>(v)));
  if (cut < en)
    throw InputError("/outputs/acceleration_cutoff_hz",
                     "found " + format_number(cut) +
                         " Hz, expected 0 (the EN 1990 cut-off) or at least the cut-off max(30 Hz, "
                         "1.5 n0, n3) = " +
                         format_number(en) + " Hz of this bridge (EN 1990 A2.4.4.2.1(4)P): a lower one removes " +
                         "deck response the check must keep");
}

// A deck with torsion (issue 40): the third of the lowest modes with more than half their energy in the
// deck's twist (as lowest_torsional_mode, campaigns/cases/cases.hpp, picks n_T), of the FE model as track 0
// loads it; a viaduct's decks each alone and bare (their polar moment holds the track's), the highest. 0 on a
// planar deck, or where the model has fewer than three such modes.
double third_torsional_of_model(const StructureModel& m) {
  if (m.deck_twist_mass().rows() == 0) return 0.0;
  for (int n = 24;; n *= 2) {
    const int k_max = std::min(n, m.n_dofs() - 1);
    const ModalResult modes = compute_modes(m.stiffness(), m.mass(), k_max);
    int found = 0;
    for (int k = 0; k < k_max; ++k) {
      const Eigen::VectorXd phi = modes.shapes.col(k);
      if (phi.dot(m.deck_twist_mass() * phi) > 0.5 && ++found == 3) return modes.frequencies_hz[static_cast<std::size_t>(k)];
    }
    if (k_max == m.n_dofs() - 1) return 0.0;
  }
}

double third_torsional_hz(const Campaign& c, int v) {
  const BridgeInput b = track_bridge(c, v, 0);
  if (!b.has_torsion()) return 0.0;
  if (b.n_decks() == 1) return third_torsional_of_model(StructureModel::build(b, variant_track(c, v)));
  double f = 0.0;
  for (int d = 0; d < b.n_decks(); ++d)
    f = std::max(f, third_torsional_of_model(StructureModel::build(deck_alone(b, d), std::nullopt)));
  return f;
}

// n0 and n3 of each bridge variant with the track's mass (every group's bridge): Eurocode speed ranges
// (v = n0·D/i) and the acceleration cut-off; the bare deck's n0 for the record. The FE model of the
// bridge and track must build.
void bridge_frequencies(Campaign& c) {
  for (int v = 0; v < static_cast<int>(c.variants.size()); ++v) {
    try {
      eurocode::ModalBasisOptions bo;
      bo.damping_ratio = 0.0;
      const BridgeInput mb = modal_bridge(variant_bridge(c, v), variant_track(c, v));
      const eurocode::ModalBasis basis = eurocode::build_modal_basis(StructureModel::build(mb, std::nullopt), bo);
      double n0 = basis.n0_hz, n3 = basis.n3_hz;
      int en_modes = basis.n_modes();
      // A viaduct (issue 39): n0 and n3 are each deck's own, not the chain's (three equal decks share n0, and
      // the chain's third mode is the third deck's first: a cut-off of 1.5 n0 for 9 n0). The lowest n0 and the
      // highest n3 over the decks: the EN 1990 A2 cut-off max(30, 1.5 n0, n3) keeps every deck's modes.
      if (mb.n_decks() > 1) {
        n0 = std::numeric_limits<double>::infinity();
        n3 = 0.0;
        en_modes = 0;
        c.variant_deck_n0_hz.resize(static_cast<std::size_t>(v) + 1);
        for (int d = 0; d < mb.n_decks(); ++d) {
          const eurocode::ModalBasis one =
              eurocode::build_modal_basis(StructureModel::build(deck_alone(mb, d), std::nullopt), bo);
          n0 = std::min(n0, one.n0_hz);
          if (v == 0) c.deck_n0_hz.push_back(one.n0_hz);
          c.variant_deck_n0_hz[static_cast<std::size_t>(v)].push_back(one.n0_hz);
          n3 = std::max(n3, one.n3_hz);
          en_modes += one.n_modes();
        }
      }
      c.variant_n0_hz.push_back(n0);
      c.variant_n3_hz.push_back(n3);
      c.variant_n3_torsion_hz.push_back(third_torsional_hz(c, v));
      // A deck with torsion (issue 40): the modal groups keep its torsional modes too, each track loaded in turn.
      if (c.bridge.has_torsion())
        for (int k = 0; k < n_tracks(c); ++k)
          en_modes = std::max(
              en_modes,
              eurocode::build_deck_modal_basis(StructureModel::build(modal_track_bridge(c, v, k), std::nullopt), bo).n_modes());
      // The default basis stops at the EN cut-off (a viaduct's: each deck's own, as its modal groups keep them).
      c.variant_en_modes.push_back(en_modes);
      if (v == 0 && mb.n_decks() > 1) {
        c.bare_n0_hz = c.track ? std::numeric_limits<double>::infinity() : n0;
        if (c.track)  // the structure alone: each deck without the track's mass
          for (int d = 0; d < mb.n_decks(); ++d)
            c.bare_n0_hz = std::min(
                c.bare_n0_hz,
                eurocode::build_modal_basis(StructureModel::build(deck_alone(bending_deck(c.bridge), d), std::nullopt), bo)
                    .n0_hz);
      } else if (v == 0) {
        c.bare_n0_hz = c.track
                           ? eurocode::build_modal_basis(StructureModel::build(bending_deck(c.bridge), std::nullopt), bo).n0_hz
                           : basis.n0_hz;
      }
    } catch (const FieldError& e) {
      if (v == 0) throw e.input_error("");  // the nominal bridge and track, as written at the root
      throw InputError("/bounds", std::string("found a bridge the FE model rejects: ") + e.what());
    } catch (const std::invalid_argument& e) {
      throw InputError(v == 0 ? "/bridge" : "/bounds", std::string("found a bridge the FE model rejects: ") + e.what());
    }
  }
  c.n0_hz = c.variant_n0_hz[0];
  c.n3_hz = c.variant_n3_hz[0];
  if (c.track) {
    try {
      (void)StructureModel::build(c.bridge, c.track);
    } catch (const FieldError& e) {
      throw e.input_error("");
    } catch (const std::invalid_argument& e) {
      throw InputError("/track", std::string("found a track the FE model rejects: ") + e.what());
    }
  }
}

}  // namespace

// Issue 38: the automatic steps (Campaign::interaction_step_m): 1/(120 f_cut) of the stiffest variant's bare
// deck (or of outputs.acceleration_cutoff_hz where higher), the bare deck's as passage_warnings reads it; for
// interaction also the rail element rule and the shortest wavelength of the rail's bands and defects.
static void choose_time_steps(Campaign& c) {
  double f_cut = c.outputs.acceleration_cutoff_hz;
  for (int v = 0; v < static_cast<int>(c.variants.size()); ++v)
    f_cut = std::max(f_cut, bare_deck_cutoff_hz(bending_deck(variant_bridge(c, v))));
  // A deck with torsion (issue 40): its third torsional mode is in the cut-off (en_acceleration_cutoff_hz).
  for (double n3_t : c.variant_n3_torsion_hz) f_cut = std::max(f_cut, n3_t);
  double shortest = 0.0;
  auto take = [&](double lambda) {
    if (lambda > 0) shortest = shortest > 0 ? std::min(shortest, lambda) : lambda;
  };
  for (const BandSet& bs : c.irregularities.band_sets)
    if (!bs.smooth)
      for (const psd::Band& b : bs.bands) take(b.lambda_min_m);
  for (const psd::Defect& d : c.irregularities.defects) take(d.length_m);
  c.shortest_wavelength_m = shortest;
  choose_step(c.solver, f_cut, 0.0, 0.0);
  if (c.interaction_solver && c.interaction_solver->dt_auto) {
    choose_step(*c.interaction_solver, f_cut, 0.0, 0.0);
    c.interaction_step_m = interaction_step_m(interaction_element_m(c.bridge, c.track), shortest);
  }
}

SolverSettings case_solver(const Campaign& c, const TrainGroup& g, double v) {
  if (g.solver != GroupSolver::interaction || !c.interaction_solver) return c.solver;
  SolverSettings s = *c.interaction_solver;
  if (s.dt_auto && c.interaction_step_m > 0 && v > 0 && c.interaction_step_m / v < s.dt_s) {
    s.dt_rule = "auto: " + format_number(c.interaction_step_m, 4) + " m per step at " + format_number(v * 3.6, 5) +
                " km/h (rail element nu <= " + format_number(max_element_courant) +
                (c.shortest_wavelength_m > 0 ? ", " + format_number(steps_per_shortest_wavelength) + " steps per " +
                                                   format_number(c.shortest_wavelength_m) + " m shortest rail wavelength"
                                             : std::string()) +
                "; finer than " + format_number(s.dt_s, 4) + " s = " + s.dt_rule.substr(6) + ")";
    s.dt_s = c.interaction_step_m / v;
  }
  return s;
}

double free_vibration_floor_s(const Campaign& c, int variant) {
  const auto v = static_cast<std::size_t>(variant);
  const double n0 = v < c.variant_n0_hz.size() ? c.variant_n0_hz[v] : c.n0_hz;
  return n0 > 0 ? 1.0 / n0 : 0.0;
}

namespace {
// No railway deck weighs under 1 000 kg/m (a track's rails, sleepers and ballast alone weigh about 1.4 t/m,
// the lightest structures a few t/m): a mass in t/m typed as kg/m (20 for 20 000) is refused, not run with
// an n0 some 30 times too high (n0 285 Hz passed every check).
void check_plausible_mass(const json& root, const BridgeInput& b) {
  for (std::size_t s = 0; s < b.mass_kg_per_m.size(); ++s)
    if (b.mass_kg_per_m[s] < 1000.0) {
      const bool per_span = root.at("bridge").at("mass_kg_per_m").is_array();
      throw InputError(per_span ? json_pointer_append("/bridge/mass_kg_per_m", s) : std::string("/bridge/mass_kg_per_m"),
                       "found " + fmt(b.mass_kg_per_m[s]) +
                           ", expected the deck's mass per metre in kg/m (not t/m): at least 1000 kg/m for a railway deck");
    }
}
}  // namespace

Campaign parse_campaign(const json& root, const std::string& base_dir) {
  Campaign c;
  const JsonObject o(root, "");
  json norm = json::object();
  parse_identity(o, root, c, norm);
  const char* isec = parse_model_and_solvers(o, root, c, norm);
  c.track_mass_on_deck_kg_per_m = track_mass_on_deck_kg_per_m(c.track);
  check_plausible_mass(root, c.bridge);
  if (o.has("bounds")) {
    json bounds_norm;
    c.variants = parse_bounds(o.at("bounds"), "/bounds", c.track, c.bridge, bounds_norm);
    norm["bounds"] = bounds_norm;
  }
  bridge_frequencies(c);

  json checks_norm, out_norm, irr_norm;
  c.checks = parse_checks(o.has("checks") ? o.at("checks") : json::object(), "/checks", c, checks_norm);
  norm["checks"] = checks_norm;
  json limits_norm;
  c.checks.limits = parse_limits(o.has("limits") ? o.at("limits") : json::object(), "/limits", base_dir, limits_norm);
  if (!limits_norm.empty()) norm["limits"] = limits_norm;
  c.outputs = parse_output_spec(o.has("outputs") ? o.at("outputs") : json::object(), "/outputs", c.bridge, out_norm);
  norm["outputs"] = out_norm;
  check_acceleration_cutoff(c);
  c.irregularities =
      parse_irregularities(o.has("irregularities") ? o.at("irregularities") : json::object(), "/irregularities", c, irr_norm);
  norm["irregularities"] = irr_norm;
  parse_train_groups(o, c, base_dir, norm);
  expand_track_groups(o, c);

  c.max_cases = o.integer_or("max_cases", 2000, 1);
  norm["max_cases"] = c.max_cases;
  c.convergence = o.boolean_or("convergence", true);  // issue 19: on by default
  // Only when asked: the check changes summary.json, not a case, and the hash of every campaign written
  // before the key existed stays what it was (their results folders resume).
  if (!c.convergence) norm["convergence"] = false;
  // EN 1991-2 6.4.6.2's search between the speeds (campaigns/procedure/guards.hpp): on unless turned off, kept out
  // of the normalised campaign when on (older hashes unchanged).
  c.speed_refinement = o.boolean_or("speed_refinement", true);
  if (!c.speed_refinement) norm["speed_refinement"] = false;
  bool any_interaction = false;
  for (const TrainGroup& g : c.groups) any_interaction = any_interaction || g.solver == GroupSolver::interaction;
  parse_start_section(o, any_interaction, c, norm);
  if (o.has("uncertain")) {
    if (c.variants.size() > 1)
      throw InputError("/uncertain",
                       "found uncertain parameters with \"bounds\", expected one of them (make the mass or "
                       "stiffness an uncertain parameter instead of a bound)");
    json un;
    (void)o.at("uncertain");  // read: reject_unknown_keys below
    c.uncertain = parse_uncertain(root, c.irregularities.seed, un);
    norm["uncertain"] = un;
  }
  o.reject_unknown_keys(keys(""));
  choose_time_steps(c);
  check_campaign_extent(c, root, isec);
  // Last, once the file is otherwise valid: the interaction step against the fastest interaction case
  // (model_file/model_json.hpp, docs/interaction.md).
  for (const TrainGroup& g : c.groups)
    if (g.solver == GroupSolver::interaction && !g.speeds_m_per_s.empty())
      check_interaction_scheme(case_solver(c, g, *std::max_element(g.speeds_m_per_s.begin(), g.speeds_m_per_s.end())),
                               interaction_element_m(c.bridge, c.track),
                               *std::max_element(g.speeds_m_per_s.begin(), g.speeds_m_per_s.end()), std::string("/") + isec,
                               c.shortest_wavelength_m);
  c.normalised = norm;
  c.hash = campaign_hash(uncertain_hash_form(norm, c.uncertain));
  if (c.uncertain.enabled()) {
    add_uncertain_runs(c, root, base_dir);
    choose_time_steps(c);  // every run's bridge counts: the stiffest sets the step
  }
  if (c.uncertain.adaptive.enabled && c.uncertain.adaptive.check == "passenger_comfort" && !any_interaction)
    throw InputError("/uncertain/adaptive/check",
                     "found \"passenger_comfort\" without an interaction group, expected \"deck_acceleration\" (no car body is "
                     "modelled)");
  return c;
}

Campaign read_campaign_file(const std::string& path) {
  const json root = read_json_file(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_campaign(root, dir);
}

}  // namespace viaduct::campaigns
