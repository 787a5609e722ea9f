#include "psd/irregularity_input.hpp"

#include "psd/quality.hpp"

namespace viaduct::psd {

using nlohmann::json;

std::string message_without_field(const InvalidInput& e) {
  // The library names its field first ("psd: unknown PSD preset …"): the pointer says it already.
  std::string w = e.what();
  if (!e.field.empty() && w.rfind(e.field + ": ", 0) == 0) w = w.substr(e.field.size() + 2);
  return w;
}

void rethrow_at(const InvalidInput& e, const std::string& pointer) { throw InputError(pointer, message_without_field(e)); }

Spectrum parse_spectrum(const JsonObject& o, std::string& name) {
  const json& p = o.at("psd");
  try {
    if (p.is_string()) {
      name = p.get<std::string>();
      return make_preset(name);
    }
    const JsonObject t(p, o.pointer("psd"));
    const json& rows = t.at("table");
    if (!rows.is_array() || rows.size() < 2)
      throw InputError(t.pointer("table"), "found " + describe_json(rows) + ", expected >= 2 rows [n_cycles_per_m, S_m3]");
    std::vector<double> n, S;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const std::string rp = json_pointer_append(t.pointer("table"), k);
      if (!rows[k].is_array() || rows[k].size() != 2)
        throw InputError(rp, "found " + describe_json(rows[k]) + ", expected [n_cycles_per_m, S_m3]");
      n.push_back(checked_number(rows[k][0], rp + "/0", NumberRule::positive, "cycles/m"));
      S.push_back(checked_number(rows[k][1], rp + "/1", NumberRule::positive, "m³"));
    }
    t.reject_unknown_keys({"table"});
    name = "table";
    return make_table(n, S);
  } catch (const InvalidInput& e) {
    rethrow_at(e, o.pointer("psd"));
  }
}

Band parse_band(const json& j, const std::string& pointer) {
  if (j.is_string()) {
    try {
      return band_by_name(j.get<std::string>());
    } catch (const InvalidInput&) {
      throw InputError(pointer,
                       "found " + describe_json(j) + ", expected \"D1\", \"D2\", \"D3\" or {\"wavelength_m\": [min, max]}");
    }
  }
  const JsonObject o(j, pointer);
  const json& w = o.at("wavelength_m");
  if (!w.is_array() || w.size() != 2)
    throw InputError(o.pointer("wavelength_m"), "found " + describe_json(w) + ", expected [lambda_min_m, lambda_max_m]");
  const double a = checked_number(w[0], o.pointer("wavelength_m") + "/0", NumberRule::positive, "m");
  const double b = checked_number(w[1], o.pointer("wavelength_m") + "/1", NumberRule::positive, "m");
  o.reject_unknown_keys({"wavelength_m"});
  try {
    return user_band(a, b);
  } catch (const InvalidInput& e) {
    rethrow_at(e, o.pointer("wavelength_m"));
  }
}

json band_json(const Band& b) {
  if (b.name == "D1" || b.name == "D2" || b.name == "D3") return b.name;
  return json{{"wavelength_m", {b.lambda_min_m, b.lambda_max_m}}};
}

double parse_target_sigma_m(const JsonObject& o, std::optional<double> line_speed_kmh) {
  if (o.has("sigma_mm") && o.has("quality"))
    throw InputError(o.pointer("quality"), "found both sigma_mm and quality, expected one of them");
  if (o.has("sigma_mm")) return o.number("sigma_mm", NumberRule::positive, "mm") * 1e-3;
  if (!o.has("quality")) return 0.0;
  const JsonObject q = o.object("quality");
  const std::string cls = q.string("en13848_class");
  double speed_kmh = 0.0;
  if (q.has("speed_kmh")) speed_kmh = q.number("speed_kmh", NumberRule::positive, "km/h");
  else if (line_speed_kmh) speed_kmh = *line_speed_kmh;
  else throw InputError(q.pointer("speed_kmh"), "found nothing, expected the line speed (km/h) of the quality class");
  q.reject_unknown_keys({"en13848_class", "speed_kmh"});
  try {
    return quality_class_sigma_m(cls, speed_kmh);
  } catch (const InvalidInput& e) {
    // Its field is the key inside "quality" ("quality/en13848_class", "quality/speed_kmh") or "quality".
    const std::string inner = e.field.rfind("quality/", 0) == 0 ? e.field.substr(8) : std::string();
    rethrow_at(e, inner.empty() ? o.pointer("quality") : q.pointer(inner));
  }
}

Scaling parse_scaling(const JsonObject& o, double target_sigma_m, std::string& name) {
  name = o.string_or("scaling", target_sigma_m > 0 ? "scale_exact" : "none");
  Scaling s;
  if (name == "none") s = Scaling::none;
  else if (name == "scale_exact") s = Scaling::scale_exact;
  else if (name == "scale_psd") s = Scaling::scale_psd;
  else throw InputError(o.pointer("scaling"), "found \"" + name + "\", expected \"scale_exact\", \"scale_psd\" or \"none\"");
  if (s != Scaling::none && !(target_sigma_m > 0))
    throw InputError(o.pointer("scaling"), "found \"" + name + "\" without a target, expected sigma_mm or quality");
  if (s == Scaling::none && target_sigma_m > 0)
    throw InputError(o.pointer("scaling"), "found \"none\" with a target sigma, expected \"scale_exact\" or \"scale_psd\"");
  return s;
}

std::vector<Defect> parse_defects(const JsonObject& o) {
  const json& arr = o.at("defects");
  if (!arr.is_array()) throw InputError(o.pointer("defects"), "found " + describe_json(arr) + ", expected an array");
  std::vector<Defect> out;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    const JsonObject d(arr[k], json_pointer_append(o.pointer("defects"), k));
    Defect def;
    const std::string type = d.string("type");
    if (type == "dip") def.shape = DefectShape::dip;
    else if (type == "bump") def.shape = DefectShape::bump;
    else throw InputError(d.pointer("type"), "found \"" + type + "\", expected \"dip\" or \"bump\"");
    def.centre_m = d.number("x_m", NumberRule::any, "m");
    def.length_m = d.number("length_m", NumberRule::positive, "m");
    def.depth_m = d.number("depth_mm", NumberRule::positive, "mm") * 1e-3;
    d.reject_unknown_keys({"type", "x_m", "length_m", "depth_mm"});
    out.push_back(def);
  }
  return out;
}

json defect_json(const Defect& d) {
  return {{"type", d.shape == DefectShape::dip ? "dip" : "bump"},
          {"x_m", d.centre_m},
          {"length_m", d.length_m},
          {"depth_mm", d.depth_m * 1e3}};
}

}  // namespace viaduct::psd
