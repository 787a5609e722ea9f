#include "psd/profile_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "psd/bands.hpp"
#include "psd/irregularity_input.hpp"
#include "psd/quality.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::psd {
using json = nlohmann::json;

namespace {
const std::vector<std::string> spec_keys = {"psd",      "length_m", "dx_m",    "period_m", "wavelength_m", "bands",
                                            "sigma_mm", "quality",  "scaling", "seed",     "realisation",  "defects"};
}  // namespace

ProfileSpec parse_profile_spec(const json& j) {
  const JsonObject o(j, "");
  // A misspelt key first: its absence would otherwise be reported as something else (a missing target).
  for (const auto& [key, value] : j.items())
    if (std::find(spec_keys.begin(), spec_keys.end(), key) == spec_keys.end()) {
      std::string list;
      for (const auto& k : spec_keys) list += (list.empty() ? "" : ", ") + k;
      throw InputError(o.pointer(key), "unknown key \"" + key + "\", expected one of: " + list);
    }
  ProfileSpec s;
  ProfileOptions& p = s.options;
  std::string name;
  p.spectrum = parse_spectrum(o, name);
  p.length_m = o.number("length_m", NumberRule::positive, "m");
  p.dx_m = o.number("dx_m", NumberRule::positive, "m");
  if (o.has("period_m")) p.period_m = o.number("period_m", NumberRule::positive, "m");
  // One user band [λmin, λmax], or bands (EN 13848 names or user bands), pairwise disjoint.
  if (o.has("wavelength_m") && o.has("bands"))
    throw InputError(o.pointer("bands"), "found both \"wavelength_m\" and \"bands\", expected one of them");
  if (!o.has("wavelength_m") && !o.has("bands"))
    throw InputError("/bands", "found nothing, expected \"bands\" [\"D1\", ...] or \"wavelength_m\" [min, max]");
  if (o.has("wavelength_m")) {
    p.bands = {parse_band(json{{"wavelength_m", o.at("wavelength_m")}}, "")};
  } else {
    const json& b = o.at("bands");
    if (!b.is_array() || b.empty())
      throw InputError(o.pointer("bands"), "found " + describe_json(b) + ", expected a non-empty array such as [\"D1\", \"D2\"]");
    p.bands.clear();
    for (std::size_t i = 0; i < b.size(); ++i) p.bands.push_back(parse_band(b[i], json_pointer_append(o.pointer("bands"), i)));
    try {
      validate_band_set(p.bands);
    } catch (const InvalidInput& e) {
      throw InputError(o.pointer("bands"), "found overlapping bands, expected disjoint bands: " + message_without_field(e));
    }
  }
  p.target_sigma_m = parse_target_sigma_m(o, std::nullopt);
  s.target_from_quality = o.has("quality");
  std::string scaling;
  p.scaling = parse_scaling(o, p.target_sigma_m, scaling);
  if (!o.has("seed")) throw InputError("/seed", "found nothing, expected the seed (a non-negative integer)");
  s.seed = o.unsigned_integer("seed");
  if (o.has("realisation")) s.realisation = o.unsigned_integer("realisation");
  if (o.has("defects")) s.defects = parse_defects(o);
  o.reject_unknown_keys(spec_keys);
  return s;
}

// Library input errors carry the spec key path: turn them into a JSON pointer with the value.
[[noreturn]] void rethrow_spec_error(const InvalidInput& e, const json& j, const ProfileSpec& s) {
  std::string ptr = "/" + e.field;
  if (e.field == "sigma_mm" && s.target_from_quality) ptr = "/quality";
  json found;
  try {
    found = j.at(json::json_pointer(ptr));
  } catch (const std::exception&) {
    found = json();
  }
  std::string w = e.what();
  w = w.substr(w.find(": ") + 2);
  // The library message starts with the value it found ("0.5 m: ..."); the pointer line shows it.
  const std::size_t colon = w.find(": ");
  if (!found.is_null() && colon != std::string::npos) {
    char* end = nullptr;
    std::strtod(w.c_str(), &end);
    if (end != w.c_str() && (w.compare(static_cast<std::size_t>(end - w.c_str()), 2, ": ") == 0 ||
                             w.compare(static_cast<std::size_t>(end - w.c_str()), 4, " m: ") == 0))
      w = w.substr(colon + 2);
  }
  throw InputError(ptr, (found.is_null() ? std::string() : "found " + describe_json(found) + ": ") + w);
}

}  // namespace viaduct::psd
