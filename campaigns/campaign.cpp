#include "campaigns/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "engine/coupled_passage.hpp"
#include "input/json_input.hpp"
#include "engine/model_json.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"
#include "psd/irregularity_input.hpp"
#include "psd/errors.hpp"

namespace viaduct::campaigns {
namespace {

using json = nlohmann::json;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

const std::vector<std::string>& keys(const std::string& path) { return campaign_keys().at(path); }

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
  e.spec = json::object();
  e.spec["name"] = e.name;
  if (o.has("axles")) e.spec["axles"] = item.at("axles");
  else e.spec["train"] = item.at("train");
  out.push_back(std::move(e));
  return out;
}

// Speeds: {"kmh": [...]}, {"from_kmh", "to_kmh", "step_kmh"} or {"eurocode": {...}} (EN 1991-2 6.4.6.2).
std::vector<double> parse_speeds(const json& j, const std::string& ptr, const Campaign& c, json& normalised) {
  const JsonObject o(j, ptr);
  const int forms = int(o.has("kmh")) + int(o.has("from_kmh") || o.has("to_kmh") || o.has("step_kmh")) + int(o.has("eurocode"));
  if (forms != 1)
    throw InputError(ptr, "found " + describe_json(j) +
                              ", expected exactly one of {\"kmh\": [...]}, {\"from_kmh\", \"to_kmh\", \"step_kmh\"} or "
                              "{\"eurocode\": {...}}");
  std::vector<double> v;
  normalised = json::object();
  if (o.has("kmh")) {
    const auto& arr = o.at("kmh");
    if (!arr.is_array() || arr.empty())
      throw InputError(o.pointer("kmh"), "found " + describe_json(arr) + ", expected a non-empty array of speeds > 0 (km/h)");
    for (std::size_t k = 0; k < arr.size(); ++k)
      v.push_back(
          eurocode::round_kmh(checked_number(arr[k], json_pointer_append(o.pointer("kmh"), k), NumberRule::positive, "km/h")) /
          3.6);
    normalised["kmh"] = arr;
  } else if (o.has("eurocode")) {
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
  } else {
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
    normalised = {{"from_kmh", from}, {"to_kmh", to}, {"step_kmh", step}};
  }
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
      throw InputError(bp, std::string("found overlapping bands, expected disjoint bands: ") + e.what());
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
  for (const auto& [key, member] : eurocode::DesignLimits::keys()) {
    allowed.push_back(key);
    if (!o.has(key)) continue;
    const JsonObject l = o.object(key);
    eurocode::Limit& lim = limits.*member;
    const NumberRule rule = NumberRule::positive;
    const bool ms2 = key.size() > 4 && key.compare(key.size() - 4, 4, "_ms2") == 0;
    const bool rad = key.size() > 4 && key.compare(key.size() - 4, 4, "_rad") == 0;
    lim.value = l.number("value", rule, ms2 ? "m/s^2" : rad ? "rad" : "(span / deflection)");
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

CheckSpec parse_checks(const json& j, const std::string& ptr, const Campaign& c, json& norm) {
  CheckSpec k;
  const JsonObject o(j, ptr);
  const std::string deck = o.string_or("deck", "ballasted");
  if (deck == "ballasted") k.deck = eurocode::TrackForm::ballasted;
  else if (deck == "direct_fastening") k.deck = eurocode::TrackForm::direct_fastening;
  else throw InputError(o.pointer("deck"), "found \"" + deck + "\", expected \"ballasted\" or \"direct_fastening\"");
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
  k.determinant_length_m = o.number_or("determinant_length_m", longest, NumberRule::positive, "m");
  const std::string maint = o.string_or("maintenance", "careful");
  if (maint == "careful") k.maintenance = eurocode::TrackMaintenance::careful;
  else if (maint == "standard") k.maintenance = eurocode::TrackMaintenance::standard;
  else throw InputError(o.pointer("maintenance"), "found \"" + maint + "\", expected \"careful\" or \"standard\"");
  k.lm71_alpha = o.number_or("lm71_alpha", 1.0, NumberRule::positive, "");
  o.reject_unknown_keys(keys("/checks"));
  norm = {{"deck", deck},
          {"comfort", comfort},
          {"statistic", k.statistic.name},
          {"percentiles", k.percentiles},
          {"determinant_length_m", k.determinant_length_m},
          {"maintenance", maint},
          {"lm71_alpha", k.lm71_alpha}};
  if (k.line_speed_m_per_s) norm["line_speed_kmh"] = *k.line_speed_m_per_s * 3.6;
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
  } else {
    double x = 0.0;
    for (double span : bridge.spans_m) {
      s.sections_m.push_back(x + 0.5 * span);  // the mid-span of every span, as MODEL.json
      x += span;
    }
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

json bridge_json(const BridgeInput& b) {
  json j = {{"spans_m", b.spans_m},
            {"EI_Nm2", b.EI_Nm2},
            {"mass_kg_per_m", b.mass_kg_per_m},
            {"damping_ratio", b.damping_ratio},
            {"rayleigh_modes", {b.rayleigh_mode_i, b.rayleigh_mode_j}},
            {"element_m", b.element_m}};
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
  json j = {{"dt_s", s.dt_s}, {"free_vibration_s", s.free_vibration_s}};
  if (s.bossak) {
    j["scheme"] = "bossak";
    j["rho_infinity"] = s.rho_infinity;
  } else {
    j["newmark_beta"] = s.newmark_beta;
    j["newmark_gamma"] = s.newmark_gamma;
  }
  if (s.force) j["force"] = true;
  return j;
}

}  // namespace

Statistic parse_statistic(const std::string& s, const std::string& ptr) {
  Statistic st;
  st.name = s;
  const std::string expected = ", expected \"mean\", \"max\", \"pNN\" (0 <= NN <= 100) or \"mean+Kstd\"";
  if (s == "mean") {
    st.kind = Statistic::Kind::mean;
  } else if (s == "max") {
    st.kind = Statistic::Kind::max;
  } else if (s.size() > 1 && s[0] == 'p') {
    char* end = nullptr;
    const double p = std::strtod(s.c_str() + 1, &end);
    if (*end != '\0' || !(p >= 0.0 && p <= 100.0)) throw InputError(ptr, "found \"" + s + "\"" + expected);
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
        "irregularities", "checks", "max_cases", "convergence", "start", "limits", "bounds", "uncertain"}},
      {"/uncertain",
       {"parameters", "samples", "design", "seed", "irregularities", "sensitivity", "correlation", "confidence", "characteristic",
        "bootstrap", "adaptive"}},
      {"/uncertain/adaptive", {"check", "estimate", "half_width", "initial_samples", "max_samples"}},
      {"/uncertain/parameters/*",
       {"pointer", "name", "distribution", "source", "lower", "upper", "mean", "std", "cov", "mu_ln", "sigma_ln", "min", "max"}},
      {"/bounds", {"preset", "variants"}},
      {"/bounds/variants/*", {"name", "mass_factor", "ballast_mass_factor", "EI_factor", "source"}},
      {"/trains/*", {"name", "solver", "interaction", "trains", "speeds", "modal"}},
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
       {"deck", "line_speed_kmh", "comfort", "statistic", "percentiles", "determinant_length_m", "maintenance", "lm71_alpha"}},
  };
  static const std::map<std::string, std::vector<std::string>> with_limits = [] {
    auto m = k;
    std::vector<std::string> top = {"file"};
    for (const auto& [key, member] : eurocode::DesignLimits::keys()) {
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

double track_mass_on_deck_kg_per_m(const std::optional<TrackInput>& t) {
  if (!t) return 0.0;
  return t->rail_mass_kg_per_m + (t->sleeper_mass_kg + (t->ballast_on_bridge ? t->ballast_mass_kg : 0.0)) / t->sleeper_spacing_m;
}

BridgeInput modal_bridge(const BridgeInput& bridge, const std::optional<TrackInput>& track) {
  BridgeInput b = bridge;
  for (double& m : b.mass_kg_per_m) m += track_mass_on_deck_kg_per_m(track);
  return b;
}

BridgeInput variant_bridge(const Campaign& c, int v) {
  const BridgeVariant& bv = c.variants.at(static_cast<std::size_t>(v));
  if (bv.overrides) return bv.bridge;
  BridgeInput b = c.bridge;
  for (double& m : b.mass_kg_per_m) m *= bv.mass_factor;
  for (double& ei : b.EI_Nm2) ei *= bv.EI_factor;
  return b;
}

std::optional<TrackInput> variant_track(const Campaign& c, int v) {
  if (c.variants.at(static_cast<std::size_t>(v)).overrides) return c.variants[static_cast<std::size_t>(v)].track;
  std::optional<TrackInput> t = c.track;
  if (t) t->ballast_mass_kg *= c.variants.at(static_cast<std::size_t>(v)).ballast_mass_factor;
  return t;
}

namespace {
// "bounds": {"preset": "en1991-2"} and/or {"variants": [{name, mass_factor, ballast_mass_factor,
// EI_factor, source}]}. The normalised form lists every variant with every factor (preset expanded).
std::vector<BridgeVariant> parse_bounds(const json& j, const std::string& ptr, const std::optional<TrackInput>& track,
                                        json& norm) {
  std::vector<BridgeVariant> out = {BridgeVariant{}};
  const JsonObject o(j, ptr);
  const bool has_track = track.has_value();
  // The ballast bound needs ballast on the deck: with direct fastening it would change only the approach.
  const bool ballast_on_deck = track && track->ballast_on_bridge;
  if (!o.has("preset") && !o.has("variants"))
    throw InputError(ptr, "found " + describe_json(j) + ", expected {\"preset\": \"en1991-2\"} and/or {\"variants\": [...]}");
  if (o.has("preset")) {
    const std::string preset = o.string("preset");
    if (preset != "en1991-2") throw InputError(o.pointer("preset"), "found \"" + preset + "\", expected \"en1991-2\"");
    if (!ballast_on_deck)
      throw InputError(o.pointer("preset"),
                       "found the en1991-2 ballast bound on a bridge without ballast on the deck, "
                       "expected a ballasted \"track\" (its ballast mass is bounded) or explicit \"variants\" with mass_factor");
    BridgeVariant up;
    up.name = "upper_mass";
    up.ballast_mass_factor = 1.3;  // EN 1991-2 6.4.6.3.2: +30 % ballast depth [M] (fact sheet: no source found)
    up.source =
        "EN 1991-2 6.4.6.3.2 upper mass: ballast depth + 30 % (unverified: [M] in the fact sheet; saturated "
        "density not included - give it as a variant)";
    out.push_back(up);
  }
  if (o.has("variants")) {
    const json& arr = o.at("variants");
    if (!arr.is_array() || arr.empty())
      throw InputError(o.pointer("variants"), "found " + describe_json(arr) + ", expected a non-empty array of bridge variants");
    for (std::size_t k = 0; k < arr.size(); ++k) {
      const JsonObject v(arr[k], json_pointer_append(o.pointer("variants"), k));
      BridgeVariant bv;
      bv.name = v.string("name");
      if (bv.name.empty() || bv.name == "nominal" || bv.name.find_first_of("/@ ") != std::string::npos)
        throw InputError(v.pointer("name"),
                         "found \"" + bv.name + "\", expected a name other than \"nominal\" without '/', '@' or spaces");
      for (auto [key, field] : {std::pair<const char*, double*>{"mass_factor", &bv.mass_factor},
                                {"ballast_mass_factor", &bv.ballast_mass_factor},
                                {"EI_factor", &bv.EI_factor}}) {
        *field = v.number_or(key, 1.0, NumberRule::positive, "factor");
        if (*field < 0.1 || *field > 10.0)
          throw InputError(v.pointer(key), "found " + fmt(*field) + ", expected a factor in [0.1, 10]");
      }
      if (bv.ballast_mass_factor != 1.0 && !ballast_on_deck)
        throw InputError(v.pointer("ballast_mass_factor"),
                         std::string("found a ballast factor ") +
                             (has_track ? "with no ballast on the deck (ballast_on_bridge false)" : "without a track model") +
                             ", expected mass_factor (the deck's mass holds what it carries)");
      bv.source = v.string_or("source", "");
      v.reject_unknown_keys({"name", "mass_factor", "ballast_mass_factor", "EI_factor", "source"});
      out.push_back(bv);
    }
  }
  o.reject_unknown_keys({"preset", "variants"});
  const std::size_t first_user = out.size() - (o.has("variants") ? o.at("variants").size() : 0);
  for (std::size_t a = 1; a < out.size(); ++a)
    for (std::size_t b = a + 1; b < out.size(); ++b)
      if (out[a].name == out[b].name)
        throw InputError(json_pointer_append(json_pointer_append(o.pointer("variants"), b - first_user), "name"),
                         "found the variant \"" + out[a].name + "\" twice, expected unique names");
  if (out.size() > 9)
    throw InputError(o.pointer("variants"), "found " + std::to_string(out.size() - 1) + " variants, expected at most 8");
  norm = {{"variants", json::array()}};
  for (std::size_t k = 1; k < out.size(); ++k)
    norm["variants"].push_back({{"name", out[k].name},
                                {"mass_factor", out[k].mass_factor},
                                {"ballast_mass_factor", out[k].ballast_mass_factor},
                                {"EI_factor", out[k].EI_factor},
                                {"source", out[k].source}});
  return out;
}
}  // namespace

namespace {
// Issue 18: what every case costs, from the inputs, before anything is built — the slowest speed of each
// group over the longest path (rail and train) in steps and recorded values, and a step that resolves
// the bridge's first mode (at least 4 steps per period of the highest n0 of any variant).
void check_campaign_extent(const Campaign& c, const json& root, const std::string& isec) {
  const double n0_max = *std::max_element(c.variant_n0_hz.begin(), c.variant_n0_hz.end());
  double cutoff_max = 0.0;  // the highest EN cut-off of any variant: the modal solver's top frequency
  for (std::size_t v = 0; v < c.variant_n0_hz.size(); ++v)
    cutoff_max = std::max(cutoff_max, eurocode::acceleration_cutoff_hz(c.variant_n0_hz[v], c.variant_n3_hz[v]));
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
    const SolverSettings& st = ia ? *c.interaction_solver : c.solver;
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
const char* parse_model_and_solvers(const JsonObject& o, const json& root, Campaign& c, json& norm) {
  c.bridge = parse_bridge(o.at("bridge"), o.pointer("bridge"));
  c.track = o.has("track") ? parse_track(o.at("track"), o.pointer("track")) : std::nullopt;
  norm["bridge"] = bridge_json(c.bridge);
  norm["track"] = track_json(c.track);
  c.solver = o.has("solver") ? parse_solver(o.at("solver"), o.pointer("solver")) : SolverSettings{};
  // As MODEL.json (engine/model_json.cpp): interaction passages default to the Bossak scheme (ρ∞ = 0.9)
  // unless their solver section names them (SolverSettings explains the numerical dissipation). The
  // interaction solver is `interaction_solver` if given, else `solver`.
  const char* isec = o.has("interaction_solver") ? "interaction_solver" : "solver";
  SolverSettings is = o.has(isec) ? parse_solver(o.at(isec), o.pointer(isec)) : SolverSettings{};
  if (!(o.has(isec) && names_scheme(root[isec]))) default_interaction_scheme(is);
  c.interaction_solver = is;
  norm["solver"] = solver_json(c.solver);
  norm["interaction_solver"] = solver_json(*c.interaction_solver);
  return isec;
}

// n0 and n3 of each bridge variant with the track's mass (every group's bridge): Eurocode speed ranges
// (v = n0·D/i) and the acceleration cut-off; the bare deck's n0 for the record. The FE model of the
// bridge and track must build.
void bridge_frequencies(Campaign& c) {
  for (int v = 0; v < static_cast<int>(c.variants.size()); ++v) {
    try {
      eurocode::ModalBasisOptions bo;
      bo.damping_ratio = 0.0;
      const eurocode::ModalBasis basis = eurocode::build_modal_basis(
          StructureModel::build(modal_bridge(variant_bridge(c, v), variant_track(c, v)), std::nullopt), bo);
      c.variant_n0_hz.push_back(basis.n0_hz);
      c.variant_n3_hz.push_back(basis.n3_hz);
      if (v == 0)
        c.bare_n0_hz =
            c.track ? eurocode::build_modal_basis(StructureModel::build(c.bridge, std::nullopt), bo).n0_hz : basis.n0_hz;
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
void parse_modal_options(const JsonObject& g, bool uncertain, const Campaign& c, TrainGroup& grp, json& mn) {
  const json mj = g.has("modal") ? g.at("modal") : json::object();
  const JsonObject m(mj, g.pointer("modal"));
  mn = json::object();
  const double zeta = m.number_or("damping_ratio", c.bridge.damping_ratio, NumberRule::non_negative, "fraction of critical");
  if (zeta >= 1.0) throw InputError(m.pointer("damping_ratio"), "found " + fmt(zeta) + ", expected < 1");
  // Inherited from the bridge unless given: kept implicit with uncertain parameters, so that the
  // normalised campaign's runs still take a sampled /bridge/damping_ratio (older hashes unchanged).
  if (m.has("damping_ratio") || !uncertain) mn["damping_ratio"] = zeta;
  if (m.has("cutoff_hz") && m.has("n_modes"))
    throw InputError(m.pointer("n_modes"), "found both cutoff_hz and n_modes, expected one of them");
  if (m.has("cutoff_hz")) mn["cutoff_hz"] = m.number("cutoff_hz", NumberRule::positive, "Hz");
  if (m.has("n_modes")) mn["n_modes"] = m.integer_or("n_modes", 1, 1);
  const std::string dist = m.string_or("load_distribution", "point_axles");
  if (dist != "point_axles" && dist != "sleeper_spread")
    throw InputError(m.pointer("load_distribution"), "found \"" + dist + "\", expected \"point_axles\" or \"sleeper_spread\"");
  mn["load_distribution"] = dist;
  mn["steps_per_period"] = m.number_or("steps_per_period", 20.0, NumberRule::positive, "");
  // Bounds that keep a modal passage's step and mode counts sane (hostile input, docs/reliability.md).
  if (mn["steps_per_period"].get<double>() > 1000.0)
    throw InputError(m.pointer("steps_per_period"),
                     "found " + fmt(mn["steps_per_period"].get<double>()) + ", expected at most 1000");
  if (mn.contains("n_modes") && mn["n_modes"].get<int>() > 1000)
    throw InputError(m.pointer("n_modes"), "found " + std::to_string(mn["n_modes"].get<int>()) + ", expected at most 1000 modes");
  if (mn.contains("cutoff_hz") && mn["cutoff_hz"].get<double>() > 1000.0)
    throw InputError(m.pointer("cutoff_hz"), "found " + fmt(mn["cutoff_hz"].get<double>()) + ", expected at most 1000 Hz");
  mn["free_vibration_s"] = m.number_or("free_vibration_s", 0.0, NumberRule::non_negative, "s");
  m.reject_unknown_keys(keys("/trains/*/modal"));
  grp.modal.damping_ratio = zeta;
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
  g.reject_unknown_keys(keys("/trains/*"));
  return grp;
}

// /trains: every group, and every group again on each bridge variant v ≥ 1 ("<group>@<variant>").
void parse_train_groups(const JsonObject& o, Campaign& c, const std::string& base_dir, json& norm) {
  json top_speeds_norm;
  std::optional<std::vector<double>> top_speeds;
  if (o.has("speeds")) {
    top_speeds = parse_speeds(o.at("speeds"), "/speeds", c, top_speeds_norm);
    norm["speeds"] = top_speeds_norm;
  }
  const auto& groups = o.at("trains");
  if (!groups.is_array() || groups.empty())
    throw InputError("/trains", "found " + describe_json(groups) + ", expected a non-empty array of train groups");
  norm["trains"] = json::array();
  std::set<std::string> group_names;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    json gnorm;
    TrainGroup grp = parse_train_group(o, groups[gi], gi, c, top_speeds, base_dir, group_names, gnorm);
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

}  // namespace

Campaign parse_campaign(const json& root, const std::string& base_dir) {
  Campaign c;
  const JsonObject o(root, "");
  json norm = json::object();
  parse_identity(o, root, c, norm);
  const char* isec = parse_model_and_solvers(o, root, c, norm);
  c.track_mass_on_deck_kg_per_m = track_mass_on_deck_kg_per_m(c.track);
  if (o.has("bounds")) {
    json bounds_norm;
    c.variants = parse_bounds(o.at("bounds"), "/bounds", c.track, bounds_norm);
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
  c.irregularities =
      parse_irregularities(o.has("irregularities") ? o.at("irregularities") : json::object(), "/irregularities", c, irr_norm);
  norm["irregularities"] = irr_norm;
  parse_train_groups(o, c, base_dir, norm);

  c.max_cases = o.integer_or("max_cases", 2000, 1);
  norm["max_cases"] = c.max_cases;
  c.convergence = o.boolean_or("convergence", true);  // issue 19: on by default
  // Only when asked: the check changes summary.json, not a case, and the hash of every campaign written
  // before the key existed stays what it was (their results folders resume).
  if (!c.convergence) norm["convergence"] = false;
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
  check_campaign_extent(c, root, isec);
  // Last, once the file is otherwise valid: the interaction step against the fastest interaction case
  // (engine/model_json.hpp, docs/interaction.md).
  for (const TrainGroup& g : c.groups)
    if (g.solver == GroupSolver::interaction && !g.speeds_m_per_s.empty())
      check_interaction_scheme(*c.interaction_solver, interaction_element_m(c.bridge, c.track),
                               *std::max_element(g.speeds_m_per_s.begin(), g.speeds_m_per_s.end()), std::string("/") + isec);
  c.normalised = norm;
  c.hash = campaign_hash(uncertain_hash_form(norm, c.uncertain));
  if (c.uncertain.enabled()) add_uncertain_runs(c, root, base_dir);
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
