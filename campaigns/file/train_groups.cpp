#include "campaigns/file/campaign_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "engine/coupled_passage.hpp"
#include "engine/structure.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"
#include "psd/irregularity_input.hpp"
#include "psd/errors.hpp"

// /trains (the train groups: solver, trains, speeds, modal options, each on every bridge variant) and
// /start, as parse_campaign reads them.
namespace viaduct::campaigns::detail {

using json = nlohmann::json;

// A group's solver: "solver", or the older "interaction": true | false.
GroupSolver parse_group_solver(const JsonObject& g) {
  if (g.has("solver") && g.has("interaction"))
    throw InputError(g.pointer("interaction"), "found both \"solver\" and \"interaction\", expected one of them");
  if (!g.has("solver")) return g.boolean_or("interaction", false) ? GroupSolver::interaction : GroupSolver::moving_forces;
  const std::string s = g.string("solver");
  if (s == "modal") return GroupSolver::modal;
  if (s == "interaction") return GroupSolver::interaction;
  if (s == "moving_forces") return GroupSolver::moving_forces;
  throw InputError(g.pointer("solver"), "found \"" + s + "\", expected \"modal\", \"interaction\" or \"moving_forces\"");
}

// A modal group's /trains/*/modal options into grp.modal, normalised into mn.
// A modal group's cutoff_hz or n_modes may keep more modes than EN 1990 A2.4.4.2.1(4)P's max(30 Hz,
// 1.5 n0, n3); fewer (a 3 x 20 m deck kept to its first mode read 3.20 m/s² where its modes to 30 Hz give
// a 3.58 fail) are a study, not the check: the reason is kept, and the deck acceleration cannot pass
// (procedure/verdicts.cpp deck_acceleration_verdict). Every bridge variant's cut-off counts.
std::string modal_truncation_below_en(const Campaign& c, const json& mn) {
  double en = 0.0;
  int en_modes = 0;
  for (std::size_t v = 0; v < c.variant_n0_hz.size(); ++v) {
    en = std::max(en, en_acceleration_cutoff_hz(c, static_cast<int>(v)));  // a deck with torsion: its n3,T too
    en_modes = std::max(en_modes, c.variant_en_modes.at(v));
  }
  // A viaduct's n_modes is each deck's (eurocode::build_deck_modal_basis): held against the deck needing most.
  if (c.bridge.n_decks() > 1 && mn.contains("n_modes")) {
    en_modes = 0;
    eurocode::ModalBasisOptions bo;
    for (int d = 0; d < c.bridge.n_decks(); ++d)
      en_modes = std::max(en_modes, eurocode::build_modal_basis(
                                        StructureModel::build(deck_alone(modal_track_bridge(c, 0, 0), d), std::nullopt), bo)
                                        .n_modes());
  }
  const std::string en_text = "the EN 1990 A2.4.4.2.1(4)P cut-off max(30 Hz, 1.5 n0, n3) = " + fmt(en) + " Hz";
  if (mn.contains("cutoff_hz") && mn["cutoff_hz"].get<double>() < en)
    return "modal.cutoff_hz " + fmt(mn["cutoff_hz"].get<double>()) + " Hz is below " + en_text;
  if (mn.contains("n_modes") && mn["n_modes"].get<int>() < en_modes)
    return "modal.n_modes " + std::to_string(mn["n_modes"].get<int>()) + " keeps fewer than the " + std::to_string(en_modes) +
           " modes up to " + en_text;
  return "";
}

void parse_modal_options(const JsonObject& g, bool uncertain, const Campaign& c, TrainGroup& grp, json& mn) {
  const json mj = g.has("modal") ? g.at("modal") : json::object();
  const JsonObject m(mj, g.pointer("modal"));
  mn = json::object();
  const double zeta = m.number_or("damping_ratio", c.bridge.damping_ratio, NumberRule::non_negative, "fraction of critical");
  if (zeta >= max_damping_ratio)  // 0.9 passed a bridge at 0.67 m/s² that fails at 27 with its own 1 %
    throw InputError(m.pointer("damping_ratio"), "found " + fmt(zeta) + ", expected a fraction of critical below " +
                                                     fmt(max_damping_ratio) + " (0.01 means 1 %)");
  // Inherited from the bridge unless given: kept implicit with uncertain parameters, so that the
  // normalised campaign's runs still take a sampled /bridge/damping_ratio (older hashes unchanged).
  // A viaduct's decks with their own ratios (issue 39): the group inherits each deck's, kept implicit too, so
  // that the normalised campaign re-parses to them (and hashes apart from a group that names one ratio).
  if (m.has("damping_ratio") || (!uncertain && c.bridge.deck_damping_ratio.empty())) mn["damping_ratio"] = zeta;
  if (m.has("cutoff_hz") && m.has("n_modes"))
    throw InputError(m.pointer("n_modes"), "found both cutoff_hz and n_modes, expected one of them");
  if (m.has("cutoff_hz")) mn["cutoff_hz"] = m.number("cutoff_hz", NumberRule::positive, "Hz");
  if (m.has("n_modes")) mn["n_modes"] = m.integer_or("n_modes", 1, 1);
  const std::string dist = m.string_or("load_distribution", "point_axles");
  if (dist != "point_axles" && dist != "sleeper_spread")
    throw InputError(m.pointer("load_distribution"), "found \"" + dist + "\", expected \"point_axles\" or \"sleeper_spread\"");
  mn["load_distribution"] = dist;
  // Issue 38: on elastic bearings the modal acceleration jumps as an axle arrives over a bearing and its peak
  // converges at first order in the step: 20 steps per period of the highest mode read a 20 m deck on 1e9 N/m
  // bearings 5.6 % off, 80 1.9 %, 160 0.94 % (2560-step reference, HSLM-A1 … A10 at 150–420 km/h); on rigid
  // supports 20 is within 0.8 % (docs/engine.md "Time step").
  const bool elastic = std::any_of(c.bridge.supports.begin(), c.bridge.supports.end(),
                                   [](const BridgeSupport& s) { return s.vertical.kind == SupportStiffness::Kind::elastic; });
  mn["steps_per_period"] = m.number_or("steps_per_period", elastic ? 160.0 : 20.0, NumberRule::positive, "");
  // Bounds that keep a modal passage's step and mode counts sane (hostile input, docs/reliability.md).
  if (mn["steps_per_period"].get<double>() > 1000.0)
    throw InputError(m.pointer("steps_per_period"),
                     "found " + fmt(mn["steps_per_period"].get<double>()) + ", expected at most 1000");
  // The peak is read at the time samples: on a 3 x 20 m deck 5 steps per period of the highest mode read
  // 3.37 m/s², 10 read 3.54, 20 read 3.58 and 40 read 3.59 (the default 20 is within 0.3 %).
  if (mn["steps_per_period"].get<double>() < 10.0)
    throw InputError(m.pointer("steps_per_period"),
                     "found " + fmt(mn["steps_per_period"].get<double>()) +
                         ", expected at least 10 steps per period of the highest mode kept (fewer under-read the peak "
                         "between the samples: 5 read 6 % low; the default 20 is within 0.3 % of 40)");
  if (mn.contains("n_modes") && mn["n_modes"].get<int>() > 1000)
    throw InputError(m.pointer("n_modes"), "found " + std::to_string(mn["n_modes"].get<int>()) + ", expected at most 1000 modes");
  if (mn.contains("cutoff_hz") && mn["cutoff_hz"].get<double>() > 1000.0)
    throw InputError(m.pointer("cutoff_hz"), "found " + fmt(mn["cutoff_hz"].get<double>()) + ", expected at most 1000 Hz");
  mn["free_vibration_s"] = m.number_or("free_vibration_s", 0.0, NumberRule::non_negative, "s");
  m.reject_unknown_keys(keys("/trains/*/modal"));
  grp.modal.below_en_cutoff = modal_truncation_below_en(c, mn);
  grp.modal.damping_ratio = zeta;
  if (!m.has("damping_ratio")) grp.modal.deck_damping_ratios = c.bridge.deck_damping_ratio;  // issue 39
  if (mn.contains("cutoff_hz")) grp.modal.cutoff_hz = mn["cutoff_hz"].get<double>();
  if (mn.contains("n_modes")) grp.modal.n_modes = mn["n_modes"].get<int>();
  grp.modal.distribution =
      dist == "sleeper_spread" ? eurocode::LoadDistribution::sleeper_spread : eurocode::LoadDistribution::point_axles;
  grp.modal.steps_per_period = mn["steps_per_period"].get<double>();
  grp.modal.free_vibration_s = mn["free_vibration_s"].get<double>();
}

// A group's /trains/*/trains: library names, HSLM sets and inline trains, unique names.
void parse_group_trains(const JsonObject& g, const std::string& base_dir, TrainGroup& grp, json& gnorm) {
  const auto& items = g.at("trains");
  if (!items.is_array() || items.empty())
    throw InputError(g.pointer("trains"), "found " + describe_json(items) + ", expected a non-empty array of trains");
  gnorm["trains"] = json::array();
  std::set<std::string> train_names;
  for (std::size_t ti = 0; ti < items.size(); ++ti) {
    const std::string tp = json_pointer_append(g.pointer("trains"), ti);
    for (auto& e : library_entries(items[ti], tp, grp.solver, base_dir)) {
      if (e.name.empty() || e.name.find('/') != std::string::npos)
        throw InputError(tp, "found the train name \"" + e.name + "\", expected a non-empty name without '/'");
      if (!train_names.insert(e.name).second)
        throw InputError(tp, "found the train \"" + e.name + "\" twice in group \"" + grp.name + "\", expected unique names");
      gnorm["trains"].push_back(e.spec);
      grp.trains.push_back(std::move(e));
    }
  }
}

// One train group /trains/gi, normalised into gnorm; group_names collects the names seen so far.
// A group's "permitted_speed_kmh": real trains only — the universal trains (HSLM) stand for every train the
// line may carry and run to 1.2 × the line speed (EN 1991-2 6.4.6.2(1)).
void parse_permitted_speed(const JsonObject& g, TrainGroup& grp, json& gnorm) {
  if (!g.has("permitted_speed_kmh")) return;
  const double kmh = g.number("permitted_speed_kmh", NumberRule::positive, "km/h");
  for (const TrainEntry& t : grp.trains)
    if (t.name.rfind("HSLM", 0) == 0)
      throw InputError(g.pointer("permitted_speed_kmh"),
                       "found " + format_number(kmh) + " km/h in a group with " + t.name +
                           ", expected none: the HSLM trains run up to 1.2 x the line speed (EN 1991-2 6.4.6.2(1)); "
                           "give a real train's permitted speed in a group of its own");
  grp.permitted_speed_m_per_s = kmh / 3.6;
  gnorm["permitted_speed_kmh"] = kmh;
}

TrainGroup parse_train_group(const JsonObject& o, const json& group, std::size_t gi, const Campaign& c,
                             const std::optional<std::vector<double>>& top_speeds, const std::string& base_dir,
                             std::set<std::string>& group_names, json& gnorm) {
  const std::string gp = json_pointer_append("/trains", gi);
  const JsonObject g(group, gp);
  TrainGroup grp;
  grp.name = g.string("name");
  grp.base_name = grp.name;
  grp.source_index = static_cast<int>(gi);
  if ((c.variants.size() > 1 || o.has("uncertain")) && grp.name.find('@') != std::string::npos)
    throw InputError(g.pointer("name"),
                     "found \"" + grp.name + "\", expected a name without '@' (it names the bridge variant of a group)");
  if (grp.name.empty() || grp.name.find('/') != std::string::npos)
    throw InputError(g.pointer("name"), "found \"" + grp.name + "\", expected a non-empty name without '/'");
  if (!group_names.insert(grp.name).second)
    throw InputError(g.pointer("name"), "found \"" + grp.name + "\" twice, expected a unique group name");
  grp.solver = parse_group_solver(g);
  gnorm = {{"name", grp.name}, {"solver", to_string(grp.solver)}};
  if (grp.solver == GroupSolver::interaction && !c.track)
    throw InputError(gp, "found an interaction group on a bare bridge, expected a \"track\" (the wheels run on the rail)");
  if (g.has("modal") && grp.solver != GroupSolver::modal)
    throw InputError(g.pointer("modal"), "found modal options in a \"" + std::string(to_string(grp.solver)) +
                                             "\" group, expected them only with \"solver\": \"modal\"");
  if (grp.solver == GroupSolver::modal) parse_modal_options(g, o.has("uncertain"), c, grp, gnorm["modal"]);
  parse_group_trains(g, base_dir, grp, gnorm);
  if (g.has("speeds")) {
    json sn;
    grp.speeds_m_per_s = parse_speeds(g.at("speeds"), g.pointer("speeds"), c, sn);
    gnorm["speeds"] = sn;
  } else if (top_speeds) {
    grp.speeds_m_per_s = *top_speeds;
  } else {
    throw InputError(g.pointer("speeds"), "found no speeds, expected \"speeds\" here or at the top level (/speeds)");
  }
  parse_permitted_speed(g, grp, gnorm);
  g.reject_unknown_keys(keys("/trains/*"));
  return grp;
}

// A {"eurocode": …} speed range's line speed, kept for the speed_range check (Campaign::speeds_line_speed_m_per_s).
void note_line_speed(const json& speeds_norm, Campaign& c) {
  if (!speeds_norm.contains("eurocode")) return;
  const double v = speeds_norm["eurocode"]["max_line_speed_kmh"].get<double>() / 3.6;
  c.speeds_line_speed_m_per_s = std::max(v, c.speeds_line_speed_m_per_s.value_or(0.0));
}

// /trains: every group, and every group again on each bridge variant v ≥ 1 ("<group>@<variant>").
void parse_train_groups(const JsonObject& o, Campaign& c, const std::string& base_dir, json& norm) {
  json top_speeds_norm;
  std::optional<std::vector<double>> top_speeds;
  if (o.has("speeds")) {
    top_speeds = parse_speeds(o.at("speeds"), "/speeds", c, top_speeds_norm);
    norm["speeds"] = top_speeds_norm;
    note_line_speed(top_speeds_norm, c);
  }
  const auto& groups = o.at("trains");
  if (!groups.is_array() || groups.empty())
    throw InputError("/trains", "found " + describe_json(groups) + ", expected a non-empty array of train groups");
  norm["trains"] = json::array();
  std::set<std::string> group_names;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    json gnorm;
    TrainGroup grp = parse_train_group(o, groups[gi], gi, c, top_speeds, base_dir, group_names, gnorm);
    if (gnorm.contains("speeds")) note_line_speed(gnorm["speeds"], c);
    norm["trains"].push_back(gnorm);
    for (int v = 1; v < static_cast<int>(c.variants.size()); ++v) {
      TrainGroup rep = grp;
      rep.name = grp.name + "@" + c.variants[static_cast<std::size_t>(v)].name;
      rep.variant = v;
      c.groups.push_back(std::move(rep));
    }
    c.groups.insert(c.groups.end() - static_cast<long>(c.variants.size() - 1), std::move(grp));
  }
}

// /start: on the track's approach (its length derived from the longest interaction train) or, by
// default, the seed's start; written to the normalised form only when not the default, so that the
// hash of every campaign written before the key stays.
void parse_start_section(const JsonObject& o, bool any_interaction, Campaign& c, json& norm) {
  c.start_on_track = parse_start(o, any_interaction, c.track.has_value());
  if (!c.start_on_track) return;
  norm["start"] = "on_track";
  double longest = 0.0;  // the approach holds the longest interaction train
  for (const TrainGroup& g : c.groups)
    if (g.solver == GroupSolver::interaction)
      for (const TrainEntry& e : g.trains) longest = std::max(longest, TrainModel::build(*e.multibody).length_m());
  c.track->approach_m = on_track_approach_m(*c.track, longest);  // derived: normalised keeps the given one
}

}  // namespace viaduct::campaigns::detail
