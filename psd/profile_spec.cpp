#include "psd/profile_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <string>

#include "psd/bands.hpp"
#include "psd/quality.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::psd {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& pointer, const json& found, const std::string& expected) {
  std::string v = found.is_null() ? std::string("(missing)") : found.dump();
  if (v.size() > 80) v = v.substr(0, 77) + "...";
  throw SpecError(pointer + " = " + v + ": " + expected);
}

void check_keys(const json& obj, const std::string& ptr, const std::set<std::string>& allowed) {
  if (!obj.is_object()) fail(ptr.empty() ? "/" : ptr, obj, "expected a JSON object");
  for (const auto& [key, value] : obj.items()) {
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(ptr + "/" + key, value, "unknown key; allowed keys: " + list);
    }
  }
}

double number(const json& obj, const std::string& key, const std::string& ptr, bool positive) {
  const std::string p = ptr + "/" + key;
  if (!obj.contains(key)) fail(p, json(), "required number");
  const json& v = obj.at(key);
  if (!v.is_number()) fail(p, v, "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || (positive && !(d > 0.0))) fail(p, v, "expected a finite number > 0");
  return d;
}

std::uint64_t unsigned_integer(const json& obj, const std::string& key, const std::string& ptr) {
  const json& v = obj.at(key);
  if (!v.is_number_unsigned()) fail(ptr + "/" + key, v, "expected a non-negative integer");
  return v.get<std::uint64_t>();
}

Spectrum parse_psd(const json& v) {
  if (v.is_string()) {
    try {
      return make_preset(v.get<std::string>());
    } catch (const InvalidInput& e) {
      const std::string w = e.what();
      fail("/psd", v, w.substr(w.find(": ") + 2));
    }
  }
  if (!v.is_object()) fail("/psd", v, "expected a preset name or {\"table\": [[n_cycles_per_m, S_m3], ...]}");
  check_keys(v, "/psd", {"table"});
  if (!v.contains("table") || !v.at("table").is_array())
    fail("/psd/table", v.value("table", json()), "expected an array of [n_cycles_per_m, S_m2_per_cycle_per_m]");
  std::vector<double> n, S;
  const json& t = v.at("table");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const json& row = t.at(i);
    if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number())
      fail("/psd/table/" + std::to_string(i), row, "expected [n_cycles_per_m, S_m2_per_cycle_per_m]");
    n.push_back(row[0].get<double>());
    S.push_back(row[1].get<double>());
  }
  try {
    return make_table(n, S);
  } catch (const InvalidInput& e) {
    const std::string w = e.what();
    const std::string ptr = "/" + e.field;
    const std::size_t row = e.field.rfind('/');
    json found = t;
    if (e.field.rfind("psd/table/", 0) == 0) found = t.at(std::stoul(e.field.substr(row + 1)));
    fail(ptr, found, w.substr(w.find(": ") + 2));
  }
}

}  // namespace

ProfileSpec parse_profile_spec(const json& j) {
  check_keys(j, "",
             {"psd", "length_m", "dx_m", "wavelength_m", "bands", "sigma_mm", "quality", "scaling", "seed", "realisation",
              "defects", "period_m"});
  ProfileSpec s;
  ProfileOptions& o = s.options;
  if (!j.contains("psd")) fail("/psd", json(), "required: a preset name or {\"table\": ...}");
  o.spectrum = parse_psd(j.at("psd"));
  o.length_m = number(j, "length_m", "", true);
  o.dx_m = number(j, "dx_m", "", true);
  if (j.contains("period_m")) o.period_m = number(j, "period_m", "", true);

  if (j.contains("wavelength_m") && j.contains("bands"))
    fail("/bands", j.at("bands"), "give either \"wavelength_m\" [min, max] or \"bands\", not both");
  if (j.contains("wavelength_m")) {
    const json& w = j.at("wavelength_m");
    if (!w.is_array() || w.size() != 2 || !w[0].is_number() || !w[1].is_number())
      fail("/wavelength_m", w, "expected [lambda_min_m, lambda_max_m]");
    const double a = w[0].get<double>(), b = w[1].get<double>();
    if (!(std::isfinite(a) && std::isfinite(b) && a > 0.0 && b > a))
      fail("/wavelength_m", w, "expected [lambda_min_m, lambda_max_m] with 0 < min < max");
    o.bands = {user_band(a, b)};
  } else if (j.contains("bands")) {
    const json& b = j.at("bands");
    if (!b.is_array() || b.empty()) fail("/bands", b, "expected a non-empty array such as [\"D1\", \"D2\"]");
    o.bands.clear();
    for (std::size_t i = 0; i < b.size(); ++i) {
      const std::string p = "/bands/" + std::to_string(i);
      if (!b[i].is_string()) fail(p, b[i], "expected \"D1\", \"D2\" or \"D3\"");
      const std::string name = b[i].get<std::string>();
      if (name != "D1" && name != "D2" && name != "D3") fail(p, b[i], "expected \"D1\", \"D2\" or \"D3\"");
      for (std::size_t k = 0; k < i; ++k)
        if (b[k] == b[i]) fail(p, b[i], "band listed twice");
      o.bands.push_back(band_by_name(name));
    }
  } else {
    fail("/bands", json(), "required: \"bands\" [\"D1\", ...] or \"wavelength_m\" [min, max]");
  }

  if (j.contains("sigma_mm") && j.contains("quality"))
    fail("/quality", j.at("quality"), "give either \"sigma_mm\" or \"quality\", not both");
  bool has_target = false;
  if (j.contains("sigma_mm")) {
    o.target_sigma_m = number(j, "sigma_mm", "", true) * 1e-3;  // mm at the edge → m
    has_target = true;
  } else if (j.contains("quality")) {
    const json& q = j.at("quality");
    check_keys(q, "/quality", {"en13848_class", "speed_kmh"});
    if (!q.contains("en13848_class") || !q.at("en13848_class").is_string())
      fail("/quality/en13848_class", q.value("en13848_class", json()), "expected \"A\" … \"E\"");
    const double v = number(q, "speed_kmh", "/quality", true);
    try {
      o.target_sigma_m = quality_class_sigma_m(q.at("en13848_class").get<std::string>(), v);
    } catch (const InvalidInput& e) {
      const std::string w = e.what();
      fail("/" + e.field,
           e.field == "quality/speed_kmh" ? q.at("speed_kmh")
           : e.field == "quality"         ? q
                                          : q.at("en13848_class"),
           w.substr(w.find(": ") + 2));
    }
    has_target = true;
    s.target_from_quality = true;
  }
  if (j.contains("scaling")) {
    const json& sc = j.at("scaling");
    const std::string v = sc.is_string() ? sc.get<std::string>() : "";
    if (v == "scale_psd") o.scaling = Scaling::scale_psd;
    else if (v == "scale_exact") o.scaling = Scaling::scale_exact;
    else if (v == "none") o.scaling = Scaling::none;
    else fail("/scaling", sc, "expected \"scale_psd\", \"scale_exact\" or \"none\"");
    if (has_target && o.scaling == Scaling::none)
      fail("/scaling", sc, "a sigma_mm or quality target needs \"scale_psd\" or \"scale_exact\"");
    if (!has_target && o.scaling != Scaling::none)
      fail("/scaling", sc, "scaling needs a target: give \"sigma_mm\" or \"quality\"");
  } else if (has_target) {
    fail("/scaling", json(),
         "required with a sigma target: \"scale_psd\" (sigma in D1 on average) or"
         " \"scale_exact\" (sigma in D1 exact per realisation)");
  }

  if (!j.contains("seed")) fail("/seed", json(), "required non-negative integer (campaign seed)");
  s.seed = unsigned_integer(j, "seed", "");
  if (j.contains("realisation")) s.realisation = unsigned_integer(j, "realisation", "");

  if (j.contains("defects")) {
    const json& d = j.at("defects");
    if (!d.is_array()) fail("/defects", d, "expected an array of {type, x_m, length_m, depth_mm}");
    for (std::size_t i = 0; i < d.size(); ++i) {
      const std::string p = "/defects/" + std::to_string(i);
      check_keys(d[i], p, {"type", "x_m", "length_m", "depth_mm"});
      Defect def;
      const json t = d[i].value("type", json());
      if (t == "dip") def.shape = DefectShape::dip;
      else if (t == "bump") def.shape = DefectShape::bump;
      else fail(p + "/type", t, "expected \"dip\" or \"bump\"");
      def.centre_m = number(d[i], "x_m", p, false);
      def.length_m = number(d[i], "length_m", p, true);
      def.depth_m = number(d[i], "depth_mm", p, true) * 1e-3;  // mm → m
      s.defects.push_back(def);
    }
  }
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
  fail(ptr, found, w);
}

}  // namespace viaduct::psd
