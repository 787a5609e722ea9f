// The campaign file's sections one by one (campaigns/file/campaign_sections.hpp).
#include "campaigns/file/campaign_sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "engine/coupled_passage.hpp"
#include "model_file/model_json.hpp"
#include "engine/structure.hpp"
#include "engine/vehicle.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"
#include "input/json_input.hpp"
#include "psd/errors.hpp"
#include "psd/irregularity_input.hpp"

namespace viaduct::campaigns::detail {

using json = nlohmann::json;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

const std::vector<std::string>& keys(const std::string& path) { return campaign_keys().at(path); }

namespace {
// The library's names (HSLM-A, HSLM-A1 … A10, HSLM-B…, the axle trains, the multibody presets) are
// reserved: ten one-axle trains named HSLM-A1 … A10 counted as the HSLM check (a deck failing at 4.52 m/s²
// passed at 0.038: issue 38). An inline train may carry such a name only where it is that preset itself
// ({"train": "ICE2"} named "ICE2").
void refuse_reserved_name(const TrainEntry& e, const JsonObject& o, const json& item) {
  const bool is_that_preset =
      item.contains("train") && item.at("train").is_string() && item.at("train").get<std::string>() == e.name;
  if (is_that_preset) return;
  bool reserved = e.name.rfind("HSLM", 0) == 0 || eurocode::find_train(e.name).has_value();
  // A multibody preset's name stays usable for an inline multibody train (an uncertain run's preset is
  // addressed through its inline form, under its own name): its vehicles are explicit and reported.
  if (o.has("axles"))
    for (const std::string& n : train_preset_names()) reserved = reserved || n == e.name;
  if (reserved)
    throw InputError(o.has("name") ? o.pointer("name") : o.pointer("train"),
                     "found \"" + e.name + "\" for a train of your own, expected a name that is not the library's (HSLM-*, " +
                         "the axle trains and multibody presets of `viaduct trains` are reserved: give the library's " +
                         "name alone, e.g. \"HSLM-A\" or \"" + e.name + "\", to run its train)");
}
}  // namespace

std::vector<TrainEntry> library_entries(const json& item, const std::string& ptr, GroupSolver solver,
                                        const std::string& base_dir) {
  std::vector<TrainEntry> out;
  if (item.is_string()) {
    const std::string name = item.get<std::string>();
    if (solver == GroupSolver::interaction) {
      TrainEntry e;
      e.name = name;
      e.multibody = parse_train(item, ptr, base_dir);  // engine preset: ICE2, AVE_S103, Eurostar, manchester
      e.spec = item;
      out.push_back(std::move(e));
      return out;
    }
    if (name == "HSLM-A") {  // shorthand for the ten universal trains of EN 1991-2 §6.4.6.1.1
      for (int i = 1; i <= 10; ++i) {
        TrainEntry e;
        e.name = "HSLM-A" + std::to_string(i);
        e.axles = eurocode::hslm_a_axles(i);
        e.spec = e.name;
        out.push_back(std::move(e));
      }
      return out;
    }
    if (const auto def = eurocode::find_train(name)) {
      TrainEntry e;
      e.name = name;
      e.axles = def->axles;
      e.spec = item;
      out.push_back(std::move(e));
      return out;
    }
    std::string list;
    for (const auto& t : eurocode::train_library()) list += (list.empty() ? "" : ", ") + t.name;
    throw InputError(ptr, "found \"" + name + "\", expected \"HSLM-A\" or an axle train of the library (" + list +
                              "); give {\"train\": \"" + name + "\"} for a multibody train's static axle loads");
  }
  const JsonObject o(item, ptr);
  TrainEntry e;
  if (o.has("train") == o.has("axles"))
    throw InputError(o.has("train") ? o.pointer("axles") : ptr + "/train",
                     "found " + describe_json(item) + ", expected exactly one of \"train\" (multibody) or \"axles\"");
  if (o.has("axles")) {
    if (solver == GroupSolver::interaction)
      throw InputError(o.pointer("axles"), "found axles in an interaction group, expected a multibody \"train\"");
    e.axles = parse_axles(o.at("axles"), o.pointer("axles"));
    e.name = o.string("name");
  } else {
    e.multibody = parse_train(o.at("train"), o.pointer("train"), base_dir);
    e.name = o.string_or("name", o.at("train").is_string() ? o.at("train").get<std::string>() : e.multibody->name);
    if (solver != GroupSolver::interaction) {
      try {
        e.axles = TrainModel::build(*e.multibody).static_axle_loads();
      } catch (const std::invalid_argument& ex) {
        throw InputError(o.pointer("train"), ex.what());
      }
    }
  }
  o.reject_unknown_keys(keys("/trains/*/trains/*"));
  refuse_reserved_name(e, o, item);
  e.spec = json::object();
  e.spec["name"] = e.name;
  if (o.has("axles")) e.spec["axles"] = item.at("axles");
  // A library train is normalised to the train the file holds: the hash (and so --resume and merge) sees
  // its contents, not the file's name — two edits of lib.json merged into one pass before.
  else if (item.at("train").is_object() && item.at("train").contains("library")) e.spec["train"] = train_json(*e.multibody);
  else e.spec["train"] = item.at("train");
  out.push_back(std::move(e));
  return out;
}

namespace {

// {"kmh": [...]}: the speeds as listed (rounded to exact decimals in km/h).
std::vector<double> listed_speeds(const JsonObject& o, json& normalised) {
  std::vector<double> v;
  const auto& arr = o.at("kmh");
  if (!arr.is_array() || arr.empty())
    throw InputError(o.pointer("kmh"), "found " + describe_json(arr) + ", expected a non-empty array of speeds > 0 (km/h)");
  for (std::size_t k = 0; k < arr.size(); ++k)
    v.push_back(
        eurocode::round_kmh(checked_number(arr[k], json_pointer_append(o.pointer("kmh"), k), NumberRule::positive, "km/h")) /
        3.6);
  normalised["kmh"] = arr;
  return v;
}

// {"eurocode": {...}}: EN 1991-2 6.4.6.2's range from min_kmh to max_speed_factor × the line speed,
// refined around each resonance v = n0·λ/i of HSLM-A1…A10 (every bound's n0).
std::vector<double> eurocode_speeds(const JsonObject& o, const Campaign& c, json& normalised) {
  std::vector<double> v;
  const JsonObject e = o.object("eurocode");
  eurocode::SpeedRangeOptions so;
  double line_kmh = 0.0;
  if (e.has("max_line_speed_kmh")) line_kmh = e.number("max_line_speed_kmh", NumberRule::positive, "km/h");
  else if (c.checks.line_speed_m_per_s) line_kmh = *c.checks.line_speed_m_per_s * 3.6;
  else
    throw InputError(e.pointer("max_line_speed_kmh"),
                     "found nothing, expected the maximum line speed (km/h) here or in /checks/line_speed_kmh");
  so.max_line_speed_m_per_s = line_kmh / 3.6;
  const double min_kmh = e.number_or("min_kmh", 144.0, NumberRule::positive, "km/h");  // 40 m/s, 6.4.6.2
  so.min_speed_m_per_s = min_kmh / 3.6;
  so.max_speed_factor = e.number_or("max_speed_factor", 1.2, NumberRule::positive, "");
  const double step_kmh = e.number_or("step_kmh", 5.0, NumberRule::positive, "km/h");
  so.step_m_per_s = step_kmh / 3.6;
  const double refine_step_kmh = e.number_or("refine_step_kmh", 1.0, NumberRule::non_negative, "km/h");
  const double refine_half_kmh = e.number_or("refine_halfwidth_kmh", 5.0, NumberRule::non_negative, "km/h");
  so.refine_step_m_per_s = refine_step_kmh / 3.6;
  so.refine_halfwidth_m_per_s = refine_half_kmh / 3.6;
  so.max_order = e.integer_or("max_order", 4, 1);
  if (so.max_order > 100)
    throw InputError(e.pointer("max_order"), "found " + std::to_string(so.max_order) + ", expected a resonance order <= 100");
  // Bounded before the range is built (a step of 1e-300 km/h would never end).
  const double top_kmh = so.max_speed_factor * line_kmh;
  if (top_kmh > min_kmh && (top_kmh - min_kmh) / step_kmh >= static_cast<double>(max_speeds))
    throw InputError(e.pointer("step_kmh"), "found " + fmt(step_kmh) + " from " + fmt(min_kmh) + " to " + fmt(top_kmh) +
                                                " km/h, expected a step giving at most " + std::to_string(max_speeds) +
                                                " speeds");
  if (refine_step_kmh > 0 && 2.0 * refine_half_kmh / refine_step_kmh >= static_cast<double>(max_speeds))
    throw InputError(e.pointer("refine_step_kmh"), "found " + fmt(refine_step_kmh) + " within +/- " + fmt(refine_half_kmh) +
                                                       " km/h, expected a step giving at most " + std::to_string(max_speeds) +
                                                       " speeds per resonance");
  e.reject_unknown_keys(keys("/speeds/eurocode"));
  // Resonance v = n0·λ/i with λ the coach lengths D of HSLM-A1…A10 (EN 1991-2 6.4.6.3 practice).
  so.frequencies_hz = c.variant_n0_hz;  // every bound's resonances (the upper mass gives the lowest)
  so.wavelengths_m = eurocode::hslm_a_wavelengths_m();
  try {
    v = eurocode::design_speed_range(so).speeds_m_per_s;
  } catch (const std::invalid_argument& ex) {
    throw InputError(o.pointer("eurocode"), std::string("found an empty or invalid range: ") + ex.what());
  }
  normalised["eurocode"] = {{"max_line_speed_kmh", line_kmh},
                            {"min_kmh", min_kmh},
                            {"max_speed_factor", so.max_speed_factor},
                            {"step_kmh", step_kmh},
                            {"refine_step_kmh", refine_step_kmh},
                            {"refine_halfwidth_kmh", refine_half_kmh},
                            {"max_order", so.max_order}};
  return v;
}

// {"from_kmh", "to_kmh", "step_kmh"}: from + i·step up to `to`, and `to` itself (both ends included).
std::vector<double> speed_range(const JsonObject& o, json& normalised) {
  std::vector<double> v;
  const double from = o.number("from_kmh", NumberRule::positive, "km/h");
  const double to = o.number("to_kmh", NumberRule::positive, "km/h");
  const double step = o.number("step_kmh", NumberRule::positive, "km/h");
  if (to < from)
    throw InputError(o.pointer("to_kmh"),
                     "found " + fmt(to) + ", expected >= from_kmh = " + fmt(from) + " (the range would be empty)");
  // Bounded before the loop: 1…1e300 km/h in steps of 1e-3 overflowed the int and exhausted memory.
  if ((to - from) / step >= static_cast<double>(max_speeds))
    throw InputError(o.pointer("step_kmh"), "found " + fmt(step) + " from " + fmt(from) + " to " + fmt(to) +
                                                " km/h, expected a step giving at most " + std::to_string(max_speeds) +
                                                " speeds");
  // Speeds from + i·step up to `to` (inclusive to a relative 1e-9, so 100…400 step 5 includes 400).
  const int n = static_cast<int>(std::floor((to - from) / step + 1e-9)) + 1;
  for (int i = 0; i < n; ++i) v.push_back(eurocode::round_kmh(from + i * step) / 3.6);  // exact decimals in km/h
  // A `to` off the step grid is the last speed: 200…275 step 40 ran 200 and 240 only, and passed a
  // bridge that fails at 275 (docs/campaign.md promises both ends).
  // (Off the grid by more than its tolerance, and a distinct speed once rounded to exact decimals.)
  const double end = eurocode::round_kmh(to) / 3.6;
  if (to - (from + (n - 1) * step) > 1e-9 * step && end > v.back()) v.push_back(end);
  normalised = {{"from_kmh", from}, {"to_kmh", to}, {"step_kmh", step}};
  return v;
}

}  // namespace

// Speeds: {"kmh": [...]}, {"from_kmh", "to_kmh", "step_kmh"} or {"eurocode": {...}} (EN 1991-2 6.4.6.2).
std::vector<double> parse_speeds(const json& j, const std::string& ptr, const Campaign& c, json& normalised) {
  const JsonObject o(j, ptr);
  const int forms = int(o.has("kmh")) + int(o.has("from_kmh") || o.has("to_kmh") || o.has("step_kmh")) + int(o.has("eurocode"));
  if (forms != 1)
    throw InputError(ptr, "found " + describe_json(j) +
                              ", expected exactly one of {\"kmh\": [...]}, {\"from_kmh\", \"to_kmh\", \"step_kmh\"} or "
                              "{\"eurocode\": {...}}");
  normalised = json::object();
  std::vector<double> v = o.has("kmh")        ? listed_speeds(o, normalised)
                          : o.has("eurocode") ? eurocode_speeds(o, c, normalised)
                                              : speed_range(o, normalised);
  o.reject_unknown_keys(keys("/speeds"));
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k] * 3.6 > max_speed_kmh)
      throw InputError(
          o.has("kmh") ? json_pointer_append(o.pointer("kmh"), k) : ptr,
          "found " + fmt(eurocode::speed_kmh(v[k])) + " km/h, expected train speeds <= " + fmt(max_speed_kmh) + " km/h");
  if (v.size() > max_speeds)
    throw InputError(ptr, "found " + std::to_string(v.size()) + " speeds, expected at most " + std::to_string(max_speeds));
  std::sort(v.begin(), v.end());
  for (std::size_t k = 1; k < v.size(); ++k)
    if (v[k] == v[k - 1])
      throw InputError(ptr, "found the speed " + fmt(eurocode::speed_kmh(v[k])) + " km/h twice, expected distinct speeds");
  return v;
}

// /irregularities/bands: each entry a band or an array of disjoint bands; distinct sets.
void parse_band_sets(const JsonObject& o, IrregularitySpec& s, json& norm) {
  const auto& arr = o.at("bands");
  if (!arr.is_array() || arr.empty())
    throw InputError(o.pointer("bands"), "found " + describe_json(arr) + ", expected a non-empty array of band sets");
  if (!o.has("psd"))
    throw InputError(o.pointer("bands"), "found band sets without a spectrum, expected \"psd\" next to \"bands\"");
  norm["bands"] = json::array();
  std::set<std::string> names;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const std::string bp = json_pointer_append(o.pointer("bands"), k);
    BandSet set;
    set.smooth = false;
    json nset = json::array();
    if (arr[k].is_array()) {
      if (arr[k].empty()) throw InputError(bp, "found an empty band set, expected at least one band");
      for (std::size_t m = 0; m < arr[k].size(); ++m) set.bands.push_back(psd::parse_band(arr[k][m], json_pointer_append(bp, m)));
    } else {
      set.bands.push_back(psd::parse_band(arr[k], bp));
    }
    try {
      psd::validate_band_set(set.bands);
    } catch (const psd::InvalidInput& e) {
      throw InputError(bp, "found overlapping bands, expected disjoint bands: " + psd::message_without_field(e));
    }
    for (const auto& b : set.bands) nset.push_back(psd::band_json(b));
    set.name = band_set_name(set.bands);
    if (!names.insert(set.name).second) throw InputError(bp, "found the band set " + set.name + " twice, expected distinct sets");
    norm["bands"].push_back(nset);
    s.band_sets.push_back(std::move(set));
  }
}

// /irregularities/defects: isolated dips and bumps added to each random profile.
void parse_defects(const JsonObject& o, IrregularitySpec& s, json& norm) {
  const auto& arr = o.at("defects");
  if (arr.is_array() && !s.has_random() && !arr.empty())
    throw InputError(
        o.pointer("defects"),
        "found defects without random bands, expected \"psd\" and \"bands\" (defects are added to each random profile)");
  s.defects = psd::parse_defects(o);
  norm["defects"] = json::array();
  for (const psd::Defect& d : s.defects) norm["defects"].push_back(psd::defect_json(d));
}

IrregularitySpec parse_irregularities(const json& j, const std::string& ptr, const Campaign& c, json& norm) {
  IrregularitySpec s;
  const JsonObject o(j, ptr);
  const bool smooth = o.boolean_or("smooth", true);
  norm = json::object();
  norm["smooth"] = smooth;
  if (smooth) s.band_sets.push_back({"smooth", true, {}});
  if (o.has("psd")) {
    s.spectrum = psd::parse_spectrum(o, s.psd_name);
    norm["psd"] = o.at("psd");
  }
  if (o.has("bands")) parse_band_sets(o, s, norm);
  else if (o.has("psd"))
    throw InputError(o.pointer("bands"), "found a spectrum without bands, expected \"bands\": e.g. [\"D1\", [\"D1\", \"D2\"]]");
  if (s.band_sets.empty())
    throw InputError(o.pointer("smooth"), "found false without random bands, expected at least one band set (smooth or PSD)");
  std::optional<double> line_speed_kmh;
  if (c.checks.line_speed_m_per_s) line_speed_kmh = *c.checks.line_speed_m_per_s * 3.6;
  s.sigma_m = psd::parse_target_sigma_m(o, line_speed_kmh);
  std::string scaling;
  s.scaling = psd::parse_scaling(o, s.sigma_m, scaling);
  s.realisations = o.integer_or("realisations", 1, 1);
  if (o.has("seed")) {
    s.seed = o.unsigned_integer("seed");
  } else if (s.has_random()) {
    throw InputError(o.pointer("seed"), "found nothing, expected the campaign seed (a non-negative integer)");
  }
  s.dx_m = o.number_or("dx_m", 0.05, NumberRule::positive, "m");
  if (o.has("defects")) parse_defects(o, s, norm);
  o.reject_unknown_keys(keys("/irregularities"));
  if (s.has_random()) {
    norm["scaling"] = scaling;
    if (s.sigma_m > 0) norm["sigma_mm"] = s.sigma_m * 1e3;
    norm["realisations"] = s.realisations;
    norm["seed"] = s.seed;
    norm["dx_m"] = s.dx_m;
    if (!norm.contains("defects")) norm["defects"] = json::array();
  }
  return s;
}

// One "limits" object: {key: {"value", "source"}} over the recommended values. Each override needs its
// source (a National Annex clause, a railway's rule, a project's decision): it is printed on the verdict.
void read_limit_overrides(const json& j, const std::string& ptr, eurocode::DesignLimits& limits, json& norm, bool allow_file) {
  const JsonObject o(j, ptr);
  std::vector<std::string> allowed;
  if (allow_file) {
    allowed.push_back("file");
    if (o.has("file")) (void)o.string("file");  // read by parse_limits; marks the key as known here
  }
  auto read = [&](const std::string& key, eurocode::Limit& lim) {
    const JsonObject l = o.object(key);
    const NumberRule rule = NumberRule::positive;
    const bool ms2 = key.size() > 4 && key.compare(key.size() - 4, 4, "_ms2") == 0;
    const bool rad = key.size() > 4 && key.compare(key.size() - 4, 4, "_rad") == 0;
    const bool m = key.size() > 2 && key.compare(key.size() - 2, 2, "_m") == 0;
    const bool hz = key.size() > 3 && key.compare(key.size() - 3, 3, "_hz") == 0;
    const bool twist = key.rfind("deck_twist", 0) == 0;  // issue 40: mm per 3 m
    lim.value = l.number("value", rule,
                         ms2     ? "m/s^2"
                         : rad   ? "rad"
                         : m     ? "m"
                         : hz    ? "Hz"
                         : twist ? "mm/3m"
                                 : "(span / deflection)");
    const eurocode::PlausibleRange range = eurocode::plausible_range(key);
    if (lim.value < range.lo || lim.value > range.hi)
      throw InputError(l.pointer("value"), "found " + fmt(lim.value) + ", expected a value in [" + fmt(range.lo) + ", " +
                                               fmt(range.hi) + "] in " + range.unit);
    if (!l.has("source"))
      throw InputError(
          l.pointer("source"),
          "missing, expected the source of the value (a National Annex clause, a railway's rule or a project decision)");
    lim.source = l.string("source");
    if (lim.source.empty())
      throw InputError(l.pointer("source"), "found \"\", expected the source of the value (annex, rule or project)");
    lim.unverified = false;
    lim.overridden = true;
    l.reject_unknown_keys({"value", "source"});
    norm[key] = {{"value", lim.value}, {"source", lim.source}};
  };
  for (const auto& [key, member] : eurocode::DesignLimits::keys()) {
    allowed.push_back(key);
    if (o.has(key)) read(key, limits.*member);
  }
  // EN 1991-2 6.5.4.5.2's deck-end displacement and EN 1990 A2.4.4.2.4's lateral limits (issue 40) have no
  // default (eurocode/limits.hpp): read when given; so are the twist limits, whose default the twist check holds.
  for (const auto& [key, member] : eurocode::DesignLimits::optional_keys()) {
    allowed.push_back(key);
    if (!o.has(key)) continue;
    eurocode::Limit lim;
    lim.origin = "no default: the campaign's value";
    read(key, lim);
    limits.*member = lim;
  }
  o.reject_unknown_keys(allowed);
}

// "limits": a National Annex or project file ("file", relative to the campaign) and inline overrides on
// top of it. The normalised form lists the values used, so the hash follows the file's content.
eurocode::DesignLimits parse_limits(const json& j, const std::string& ptr, const std::string& base_dir, json& norm) {
  eurocode::DesignLimits limits = eurocode::DesignLimits::recommended();
  norm = json::object();
  const JsonObject o(j, ptr);
  if (o.has("file")) {
    const std::string name = o.string("file");
    const std::string path = base_dir.empty() || name.empty() || name[0] == '/' ? name : base_dir + "/" + name;
    json file;
    try {
      file = read_json_file(path);
    } catch (const InputError& e) {
      throw InputError(o.pointer("file"), e.pointer().empty() ? std::string(e.what()).substr(2) : std::string(e.what()));
    }
    if (!file.is_object())
      throw InputError(o.pointer("file"), "found " + describe_json(file) + " in \"" + name + "\", expected an object of limits");
    read_limit_overrides(file, path + "#", limits, norm, false);
  }
  read_limit_overrides(j, ptr, limits, norm, true);
  return limits;
}

// checks.lateral_actions (issue 40): [{"name", "force_N" (a point force at its worst place, e.g. the nosing
// force of EN 1991-2 6.5.2) or "line_load_N_per_m" (over every deck: wind, centrifugal), "source"}], the
// values the campaign states with their sources (none is a default: the fact sheet confirms none). They
// load the lateral beam, so the bridge needs EI_lateral_Nm2. Ranges catch a unit typed wrong (100 for 100 kN).
static std::vector<LateralAction> parse_lateral_actions(const JsonObject& o, const BridgeInput& bridge) {
  const std::string ap = o.pointer("lateral_actions");
  const auto& arr = o.at("lateral_actions");
  if (!arr.is_array() || arr.empty())
    throw InputError(ap, "found " + describe_json(arr) +
                             ", expected a non-empty array of lateral actions [{\"name\", \"force_N\" or "
                             "\"line_load_N_per_m\", \"source\"}, …]");
  if (!bridge.has_lateral())
    throw InputError(ap,
                     "found lateral actions on a deck without EI_lateral_Nm2, expected /bridge/EI_lateral_Nm2 (the deck's "
                     "lateral bending stiffness) beside them");
  std::vector<LateralAction> out;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const JsonObject a(arr[k], json_pointer_append(ap, k));
    LateralAction act;
    act.name = a.string("name");
    if (act.name.empty()) throw InputError(a.pointer("name"), "found \"\", expected the action's name (\"nosing\", \"wind\", …)");
    const bool point = a.has("force_N"), line = a.has("line_load_N_per_m");
    if (point == line)
      throw InputError(a.pointer(point ? "line_load_N_per_m" : "force_N"),
                       std::string(point ? "found beside force_N" : "missing") +
                           ", expected either force_N (a point force, N) or line_load_N_per_m (a line load, N/m)");
    const double value =
        point ? a.number("force_N", NumberRule::positive, "N") : a.number("line_load_N_per_m", NumberRule::positive, "N/m");
    const double lo = point ? 1e3 : 10.0, hi = point ? 1e7 : 1e6;
    if (value < lo || value > hi)
      throw InputError(a.pointer(point ? "force_N" : "line_load_N_per_m"),
                       "found " + fmt(value) + ", expected " + (point ? "a force" : "a line load") + " in [" + fmt(lo) + ", " +
                           fmt(hi) + "] " + (point ? "N (100e3 for 100 kN)" : "N/m (5e3 for 5 kN/m)"));
    (point ? act.force_N : act.line_load_N_per_m) = value;
    if (!a.has("source"))
      throw InputError(a.pointer("source"),
                       "missing, expected the source of the value (EN 1991-2 6.5.2 as read, a National "
                       "Annex, the project's wind study)");
    act.source = a.string("source");
    if (act.source.empty()) throw InputError(a.pointer("source"), "found \"\", expected the source of the value");
    a.reject_unknown_keys(keys("/checks/lateral_actions/*"));
    out.push_back(act);
  }
  return out;
}

CheckSpec parse_checks(const json& j, const std::string& ptr, const Campaign& c, json& norm) {
  CheckSpec k;
  const JsonObject o(j, ptr);
  const std::string deck = o.string_or("deck", "ballasted");
  if (deck == "ballasted") k.deck = eurocode::TrackForm::ballasted;
  else if (deck == "direct_fastening") k.deck = eurocode::TrackForm::direct_fastening;
  else throw InputError(o.pointer("deck"), "found \"" + deck + "\", expected \"ballasted\" or \"direct_fastening\"");
  // The 5 m/s² of direct fastening on a track the campaign models as ballasted on the deck would pass what
  // its own track fails at 3.5 (EN 1990 A2.4.4.2.1(4)P: γ_bt for ballasted track).
  if (k.deck == eurocode::TrackForm::direct_fastening && c.track && c.track->ballast_on_bridge)
    throw InputError(o.pointer("deck"),
                     "found \"direct_fastening\" with a track ballasted on the bridge (/track), expected \"ballasted\" "
                     "(3.5 m/s², EN 1990 A2.4.4.2.1(4)P), or a track without ballast on the bridge");
  if (o.has("line_speed_kmh")) k.line_speed_m_per_s = o.number("line_speed_kmh", NumberRule::positive, "km/h") / 3.6;
  const std::string comfort = o.string_or("comfort", "very_good");
  if (comfort == "very_good") k.comfort = eurocode::ComfortLevel::very_good;
  else if (comfort == "good") k.comfort = eurocode::ComfortLevel::good;
  else if (comfort == "acceptable") k.comfort = eurocode::ComfortLevel::acceptable;
  else throw InputError(o.pointer("comfort"), "found \"" + comfort + "\", expected \"very_good\", \"good\" or \"acceptable\"");
  // Default statistic p95: EN 1990 §4.1.2(1) takes characteristic values of actions as the 95 % fractile;
  // the max over R realisations would grow with R, and the mean is exceeded by half the realisations.
  k.statistic = parse_statistic(o.string_or("statistic", "p95"), o.pointer("statistic"));
  if (o.has("percentiles")) {
    const auto& arr = o.at("percentiles");
    if (!arr.is_array())
      throw InputError(o.pointer("percentiles"), "found " + describe_json(arr) + ", expected an array of numbers in [0, 100]");
    k.percentiles.clear();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string pp = json_pointer_append(o.pointer("percentiles"), i);
      const double p = checked_number(arr[i], pp, NumberRule::non_negative, "%");
      if (p > 100.0) throw InputError(pp, "found " + fmt(p) + ", expected a percentile in [0, 100]");
      k.percentiles.push_back(p);
    }
  }
  double longest = 0.0;
  for (double s : c.bridge.spans_m) longest = std::max(longest, s);
  // A viaduct: each deck's own L_Φ (its longest span) is used where a check is made per deck; one number for
  // the chain would give a short deck the long deck's smaller Φ.
  if (c.bridge.n_decks() > 1 && o.has("determinant_length_m"))
    throw InputError(o.pointer("determinant_length_m"),
                     "found a determinant length on a viaduct of " + std::to_string(c.bridge.n_decks()) +
                         " decks, expected none: each deck's L_Φ is its own longest span (EN 1991-2 Table 6.2)");
  k.determinant_length_m = o.number_or("determinant_length_m", longest, NumberRule::positive, "m");
  // EN 1991-2 Table 6.2: L_Φ is a span, k × the mean span of a continuous deck (k ≤ 1.5: at most the deck's
  // length) or a fraction of a span; Φ2 = 1.44/(√L_Φ − 0.2) + 0.82 needs L_Φ > 0.04 m (Eq. 6.4).
  if (k.determinant_length_m < 1.0 || k.determinant_length_m > c.bridge.length_m() * (1 + 1e-9))
    throw InputError(o.pointer("determinant_length_m"), "found " + fmt(k.determinant_length_m) +
                                                            " m, expected 1 m to the deck's length " + fmt(c.bridge.length_m()) +
                                                            " m (EN 1991-2 Table 6.2)");
  // EN 1991-2 6.4.5.2(3): where no dynamic factor is specified Φ3 (standard maintenance) is used (from
  // memory: not confirmed in the fact sheet's sources; Φ3 >= Φ2, so the default is the conservative one).
  const std::string maint = o.string_or("maintenance", "standard");
  if (maint == "careful") k.maintenance = eurocode::TrackMaintenance::careful;
  else if (maint == "standard") k.maintenance = eurocode::TrackMaintenance::standard;
  else throw InputError(o.pointer("maintenance"), "found \"" + maint + "\", expected \"careful\" or \"standard\"");
  k.lm71_alpha = o.number_or("lm71_alpha", 1.0, NumberRule::positive, "");
  // EN 1991-2 6.3.2(3): α is one of 0.75, 0.83, 0.91, 1.00, 1.10, 1.21, 1.33, 1.46 (unverified); 0.01 shrank
  // the LM71 deflection and rotation 100-fold.
  if (k.lm71_alpha < 0.75 - 1e-9 || k.lm71_alpha > 1.46 + 1e-9)
    throw InputError(o.pointer("lm71_alpha"),
                     "found " + fmt(k.lm71_alpha) + ", expected a classification factor from 0.75 to 1.46 (EN 1991-2 6.3.2(3))");
  // EN 1991-2 6.3.3(3)P: the lines for heavy rail traffic are designated (by the relevant authority): SW/2.
  k.heavy_traffic = o.boolean_or("heavy_traffic", false);
  // A deck with torsion (issue 40): the track's own twist, for the total twist of EN 1990 A2.4.4.2.2.
  if (o.has("track_twist_mm_per_3m")) {
    k.track_twist_mm_per_3m = o.number("track_twist_mm_per_3m", NumberRule::non_negative, "mm/3m");
    if (!c.bridge.has_torsion())
      throw InputError(o.pointer("track_twist_mm_per_3m"),
                       "found the track's twist on a deck without torsion, expected GJ_Nm2 and "
                       "torsional_inertia_kgm2_per_m on the bridge (a planar deck's twist is not checked)");
  }
  if (o.has("lateral_actions")) k.lateral_actions = parse_lateral_actions(o, c.bridge);
  o.reject_unknown_keys(keys("/checks"));
  norm = {{"deck", deck},
          {"comfort", comfort},
          {"statistic", k.statistic.name},
          {"percentiles", k.percentiles},
          {"determinant_length_m", k.determinant_length_m},
          {"maintenance", maint},
          {"lm71_alpha", k.lm71_alpha}};
  if (k.line_speed_m_per_s) norm["line_speed_kmh"] = *k.line_speed_m_per_s * 3.6;
  if (k.heavy_traffic) norm["heavy_traffic"] = true;  // only when set: the hash of every other campaign unchanged
  if (k.track_twist_mm_per_3m) norm["track_twist_mm_per_3m"] = *k.track_twist_mm_per_3m;
  for (const LateralAction& a : k.lateral_actions) {  // issue 40: only when given, likewise
    json e = {{"name", a.name}, {"source", a.source}};
    if (a.force_N > 0) e["force_N"] = a.force_N;
    else e["line_load_N_per_m"] = a.line_load_N_per_m;
    norm["lateral_actions"].push_back(e);
  }
  if (c.bridge.n_decks() > 1) norm.erase("determinant_length_m");  // refused on a viaduct: re-parses to itself
  return k;
}

OutputSpec parse_output_spec(const json& j, const std::string& ptr, const BridgeInput& bridge, json& norm) {
  OutputSpec s;
  const JsonObject o(j, ptr);
  const double L = bridge.length_m();
  if (o.has("sections_m")) {
    s.sections_m = o.numbers("sections_m", NumberRule::any, "m");
    for (std::size_t k = 0; k < s.sections_m.size(); ++k)
      if (s.sections_m[k] < 0 || s.sections_m[k] > L)
        throw InputError(json_pointer_append(o.pointer("sections_m"), k),
                         "found " + fmt(s.sections_m[k]) + ", expected a deck section in [0, " + fmt(L) + "] m");
    if (s.sections_m.empty()) throw InputError(o.pointer("sections_m"), "found [], expected at least one deck section");
    // A deck on rigid bearings does not move over them: sections there alone gave a deck acceleration
    // and deflection of exactly 0, and a pass.
    const std::vector<BridgeSupport> supports = supports_of(bridge);
    auto at_rigid_support = [&](double x) {
      for (const BridgeSupport& b : supports)
        if (b.vertical.kind == SupportStiffness::Kind::rigid && std::abs(x - b.x_m) <= 1e-6 * std::max(1.0, L)) return true;
      return false;
    };
    if (std::all_of(s.sections_m.begin(), s.sections_m.end(), at_rigid_support))
      throw InputError(o.pointer("sections_m"),
                       "found only sections over rigid supports (the deck does not move there: every response would be 0), "
                       "expected at least one section within a span (e.g. mid-span; the default is every quarter point and "
                       "mid-span, and every support inside a deck)");
  } else {
    s.sections_m = default_sections_m(bridge);  // quarter points, mid-spans, interior supports (every deck's)
  }
  for (const char* key : {"vehicles", "wheels"}) {
    if (!o.has(key)) continue;
    const auto& arr = o.at(key);
    std::vector<int> v;
    if (!arr.is_array())
      throw InputError(o.pointer(key), "found " + describe_json(arr) + ", expected an array of 0-based indices");
    for (std::size_t k = 0; k < arr.size(); ++k) {
      if (!arr[k].is_number_integer() || arr[k].get<long long>() < 0)
        throw InputError(json_pointer_append(o.pointer(key), k), "found " + describe_json(arr[k]) + ", expected an index >= 0");
      v.push_back(arr[k].get<int>());
    }
    if (std::string(key) == "vehicles") s.vehicles = v;
    else s.wheels = v;
  }
  s.keep_histories = o.boolean_or("keep_histories", false);
  s.acceleration_cutoff_hz = o.number_or("acceleration_cutoff_hz", 0.0, NumberRule::non_negative, "Hz (0 = EN 1990 cut-off)");
  if (s.acceleration_cutoff_hz != 0.0 && !(s.acceleration_cutoff_hz >= 1.0 && s.acceleration_cutoff_hz <= 1000.0))
    throw InputError(
        o.pointer("acceleration_cutoff_hz"),
        "found " + fmt(s.acceleration_cutoff_hz) + " Hz, expected 0 (the EN 1990 cut-off) or a frequency in [1, 1000] Hz");
  o.reject_unknown_keys(keys("/outputs"));
  norm = {{"sections_m", s.sections_m},
          {"wheels", s.wheels},
          {"keep_histories", s.keep_histories},
          {"acceleration_cutoff_hz", s.acceleration_cutoff_hz}};
  if (s.vehicles) norm["vehicles"] = *s.vehicles;
  return s;
}

// A viaduct in the form parse_bridge reads back ("decks", each deck's supports from its own start).
// A span's segments as the bridge reads them back (issue 39), null where there are none.
json segments_json(const BridgeInput& b) {
  if (b.segments.empty()) return nullptr;
  json all = json::array();
  for (std::size_t s = 0; s < b.spans_m.size(); ++s) {
    json list = json::array();
    if (b.segments[s].empty())  // a uniform span among segmented ones: one segment
      list.push_back({{"length_m", b.spans_m[s]}, {"EI_Nm2", b.EI_Nm2[s]}, {"mass_kg_per_m", b.mass_kg_per_m[s]}});
    for (const SpanSegment& g : b.segments[s])
      list.push_back({{"length_m", g.length_m}, {"EI_Nm2", g.EI_Nm2}, {"mass_kg_per_m", g.mass_kg_per_m}});
    all.push_back(list);
  }
  return all;
}

// A deck with torsion (issue 40): GJ and the polar moment per span, and (on the bridge) its tracks.
static void torsion_json(const BridgeInput& b, json& j, bool tracks) {
  if (!b.has_torsion()) return;
  j["GJ_Nm2"] = b.GJ_Nm2;
  j["torsional_inertia_kgm2_per_m"] = b.torsional_inertia_kgm2_per_m;
  if (!tracks || b.track_eccentricity_m.empty()) return;
  j["tracks"] = json::array();
  for (double e : b.track_eccentricity_m) j["tracks"].push_back({{"eccentricity_m", e}});
}

json viaduct_json(const BridgeInput& b) {
  json decks = json::array();
  auto stiff = [](const SupportStiffness& s) -> json {
    if (s.kind == SupportStiffness::Kind::rigid) return "rigid";
    if (s.kind == SupportStiffness::Kind::free) return "free";
    return s.value;
  };
  for (int d = 0; d < b.n_decks(); ++d) {
    const BridgeInput one = deck_alone(b, d);
    json k = {{"spans_m", one.spans_m}};
    if (const json segs = segments_json(one); segs.is_null()) k["EI_Nm2"] = one.EI_Nm2, k["mass_kg_per_m"] = one.mass_kg_per_m;
    else k["segments"] = segs;
    if (one.has_lateral()) k["EI_lateral_Nm2"] = one.EI_lateral_Nm2;  // issue 40: only when given (the hash of before)
    if (one.spans_m.size() > 1) k["continuity"] = "continuous";
    torsion_json(one, k, false);
    if (!b.deck_damping_ratio.empty()) k["damping_ratio"] = one.damping_ratio;  // issue 39: only when given
    k["supports"] = json::array();
    for (const auto& s : supports_of(one))
      k["supports"].push_back({{"x_m", s.x_m}, {"vertical", stiff(s.vertical)}, {"rotational", stiff(s.rotational)}});
    decks.push_back(k);
  }
  json j = {{"decks", decks},
            {"joint_gap_m", b.joint_gap_m},
            {"damping_ratio", b.damping_ratio},
            {"rayleigh_modes", {b.rayleigh_mode_i, b.rayleigh_mode_j}},
            {"element_m", b.element_m}};
  if (b.mass_includes_track) j["mass_includes_track"] = *b.mass_includes_track;
  // The tracks beside "decks" (each deck's GJ and I_p are in the deck: parse_bridge refuses them beside).
  if (b.has_torsion() && !b.track_eccentricity_m.empty()) {
    j["tracks"] = json::array();
    for (double e : b.track_eccentricity_m) j["tracks"].push_back({{"eccentricity_m", e}});
  }
  return j;
}

json bridge_json(const BridgeInput& b) {
  if (b.deck_spans.size() > 1) return viaduct_json(b);
  json j = {{"spans_m", b.spans_m}};
  if (const json segs = segments_json(b); segs.is_null()) j["EI_Nm2"] = b.EI_Nm2, j["mass_kg_per_m"] = b.mass_kg_per_m;
  else j["segments"] = segs;
  j.update({{"damping_ratio", b.damping_ratio},
            {"rayleigh_modes", {b.rayleigh_mode_i, b.rayleigh_mode_j}},
            {"element_m", b.element_m}});
  if (b.spans_m.size() > 1) j["continuity"] = "continuous";
  if (b.mass_includes_track) j["mass_includes_track"] = *b.mass_includes_track;
  torsion_json(b, j, true);
  if (b.has_lateral()) j["EI_lateral_Nm2"] = b.EI_lateral_Nm2;  // issue 40: only when given (the hash of before)
  if (!b.supports.empty()) {
    auto stiff = [](const SupportStiffness& s) -> json {
      if (s.kind == SupportStiffness::Kind::rigid) return "rigid";
      if (s.kind == SupportStiffness::Kind::free) return "free";
      return s.value;
    };
    j["supports"] = json::array();
    for (const auto& s : b.supports)
      j["supports"].push_back({{"x_m", s.x_m}, {"vertical", stiff(s.vertical)}, {"rotational", stiff(s.rotational)}});
  }
  return j;
}

json track_json(const std::optional<TrackInput>& t) {
  if (!t) return nullptr;
  json j = {{"preset", t->preset},
            {"rail_EI_Nm2", t->rail_EI_Nm2},
            {"rail_mass_kg_per_m", t->rail_mass_kg_per_m},
            {"sleeper_spacing_m", t->sleeper_spacing_m},
            {"sleeper_mass_kg", t->sleeper_mass_kg},
            {"pad_stiffness_N_per_m", t->pad_stiffness_N_per_m},
            {"pad_damping_Ns_per_m", t->pad_damping_Ns_per_m},
            {"ballast_mass_kg", t->ballast_mass_kg},
            {"ballast_stiffness_N_per_m", t->ballast_stiffness_N_per_m},
            {"ballast_damping_Ns_per_m", t->ballast_damping_Ns_per_m},
            {"subballast_stiffness_N_per_m", t->subballast_stiffness_N_per_m},
            {"subballast_damping_Ns_per_m", t->subballast_damping_Ns_per_m},
            {"ballast_on_bridge", t->ballast_on_bridge},
            {"end_stiffening", t->end_stiffening},
            {"approach_m", t->approach_m},
            {"after_m", t->after_m},
            {"rail_element_m", t->sleeper_spacing_m / t->rail_elements_per_sleeper}};
  if (!t->ballast_on_bridge) {
    j["under_sleeper_pad_stiffness_N_per_m"] = t->under_sleeper_pad_stiffness_N_per_m;
    j["under_sleeper_pad_damping_Ns_per_m"] = t->under_sleeper_pad_damping_Ns_per_m;
  }
  if (t->end_transition_m >= 0) j["end_transition_m"] = t->end_transition_m;  // < 0: automatic (omitted)
  return j;
}

json solver_json(const SolverSettings& s) {
  // "auto" (issue 38): the normalised campaign re-parses to the same choice; the chosen steps are in summary.json.
  json j = {{"dt_s", s.dt_auto ? json("auto") : json(s.dt_s)}, {"free_vibration_s", s.free_vibration_s}};
  if (s.family != TimeScheme::newmark) {
    j["scheme"] = scheme_name(s.family);
    j["rho_infinity"] = s.rho_infinity;
  } else {
    j["newmark_beta"] = s.newmark_beta;
    j["newmark_gamma"] = s.newmark_gamma;
  }
  if (s.force) j["force"] = true;
  return j;
}

}  // namespace viaduct::campaigns::detail

namespace viaduct::campaigns {

std::vector<double> span_starts_m(const BridgeInput& b) {
  std::vector<double> out;
  double x = 0.0;
  if (b.deck_spans.size() < 2) {
    for (double span : b.spans_m) {
      out.push_back(x);
      x += span;
    }
    return out;
  }
  for (const DeckExtent& d : deck_extents(b)) {
    x = d.x_begin_m;
    for (int i = d.first_span; i < d.first_span + d.n_spans; ++i) {
      out.push_back(x);
      x += b.spans_m[static_cast<std::size_t>(i)];
    }
  }
  return out;
}

std::vector<double> default_sections_m(const BridgeInput& b) {
  std::vector<double> x;
  const std::vector<double> starts = span_starts_m(b);
  for (std::size_t i = 0; i < b.spans_m.size(); ++i)
    for (double f : {0.25, 0.5, 0.75}) x.push_back(starts[i] + f * b.spans_m[i]);
  // Supports strictly inside a deck: the piers of a continuous deck (or an intermediate bearing a user
  // gave); a deck's end bearings are not sections (M = 0 there, and a bare deck's entry bearing is where an
  // FE axle arrives from nowhere: guards.cpp).
  std::vector<DeckExtent> decks;
  if (b.deck_spans.size() < 2) decks.push_back({0.0, b.length_m(), 0, static_cast<int>(b.spans_m.size())});
  else decks = deck_extents(b);
  const double tol = 1e-6 * std::max(1.0, b.length_m());
  for (const BridgeSupport& s : supports_of(b)) {
    if (s.vertical.kind == SupportStiffness::Kind::free) continue;
    for (const DeckExtent& d : decks)
      if (s.x_m > d.x_begin_m + tol && s.x_m < d.x_end_m - tol) x.push_back(s.x_m);
  }
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end(), [&](double a, double c) { return std::abs(a - c) <= tol; }), x.end());
  return x;
}

int deck_of(const BridgeInput& b, double x_m) {
  if (b.deck_spans.size() < 2) return 0;
  const std::vector<DeckExtent> decks = deck_extents(b);
  for (std::size_t d = 0; d < decks.size(); ++d)
    if (x_m <= decks[d].x_end_m + 0.5 * b.joint_gap_m) return static_cast<int>(d);
  return static_cast<int>(decks.size()) - 1;
}

}  // namespace viaduct::campaigns
