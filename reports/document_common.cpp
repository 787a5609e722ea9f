// The report's shared helpers (reports/document_parts.hpp): reading summary.json values, labels, colours.
#include <Eigen/Core>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "campaigns/cases/case_metrics.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/trains.hpp"
#include "reports/document_parts.hpp"
#include "reports/format.hpp"

namespace viaduct::reports::detail {

using json = nlohmann::json;

std::string str(const json& j, const std::string& fallback) {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_null()) return fallback;
  return fmt(j);
}

// Shade k of n, light to dark blue: one curve per train without a legend entry per train.
std::string shade(std::size_t k, std::size_t n) {
  const double f = n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 1.0;
  auto mix = [&](int a, int b) { return static_cast<int>(std::lround(a + f * (b - a))); };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", mix(0x9e, 0x08), mix(0xca, 0x30), mix(0xe1, 0x6b));
  return buf;
}

// "x=18" → "x = 18 m" (a metric's location in a title).
std::string section_words(const std::string& location) {
  if (location.rfind("x=", 0) == 0) return "x = " + location.substr(2) + " m";
  return location;
}

// A vehicle role's colour, a shade per band set (passenger blues, power cars oranges, …).
std::string role_colour(const std::string& label, std::size_t band_index) {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> palette = {
      {"passenger", {"#1f4e99", "#4a90d9", "#9cc3eb"}},
      {"power_car", {"#c25b00", "#ff9632", "#ffc48a"}},
      {"locomotive", {"#1e7b1e", "#4fbf4f", "#a3dea3"}},
      {"freight", {"#555555", "#8c8c8c", "#c0c0c0"}}};
  for (const auto& [role, shades] : palette)
    if (label.rfind(role, 0) == 0) return shades[band_index % shades.size()];
  return std::vector<std::string>{"#7b3f9e", "#b07cd0", "#dcc3ea"}[band_index % 3];
}

// "0.1.0 (git 1a2b3c4d5e6f)" from summary.json's provenance (issue 19).
std::string run_identity(const json& summary) {
  const json& p = summary.is_object() && summary.contains("provenance") ? summary["provenance"] : json();
  if (!p.is_object() || !p.contains("version") || !p["version"].is_string())
    return "not recorded in summary.json (a run before provenance was recorded)";
  std::string id = p["version"].get<std::string>();
  if (p.contains("git_revision") && p["git_revision"].is_string()) {
    const std::string rev = p["git_revision"].get<std::string>();
    const bool dirty = rev.size() > 6 && rev.compare(rev.size() - 6, 6, "-dirty") == 0;
    id += " (git " + (rev.size() >= 40 ? rev.substr(0, 12) + (dirty ? "-dirty" : "") : rev) + ")";
  }
  return id;
}

// The run's identity on every page: version and revision, date, host, warnings and failed cases.
std::string run_footer(const json& summary) {
  const json& p = summary.is_object() && summary.contains("provenance") ? summary["provenance"] : json();
  if (!p.is_object()) return "provenance not recorded";
  auto count = [&](const char* k) {
    return p.contains(k) && p[k].is_number() ? std::to_string(p[k].get<long long>()) : std::string("?");
  };
  std::string f = "Viaduct " + run_identity(summary) + " · run " +
                  (p.contains("date_utc") && p["date_utc"].is_string() ? p["date_utc"].get<std::string>() : "?") + " on " +
                  (p.contains("host") && p["host"].is_string() ? p["host"].get<std::string>() : "?");
  if (p.contains("n_warnings"))
    f += " · " + count("n_warnings") + (count("n_warnings") == "1" ? " warning, " : " warnings, ") + count("n_failed") +
         " failed, " + count("n_diverged") + " diverged cases";
  return f;
}

std::string status_word(const std::string& s) {
  if (s == "pass") return "PASS";
  if (s == "fail") return "FAIL";
  if (s == "not_checkable_in_planar_model") return "not checkable (planar model)";
  // Cases failed or diverged, no finite value, or speeds short of the maximum design speed: its note says which.
  if (s == "incomplete") return "INCOMPLETE (not made in full: see its note)";
  if (s == "info") return "INFO";
  if (s == "not_checked") return "NOT CHECKED";  // no pass/fail: the paragraph above the table says so
  // Not converged under dt/2 and a finer mesh, or a resonance peak between the speeds: its note says which.
  if (s == "unresolved") return "UNRESOLVED (not resolved by the checks of §3.4: see its note)";
  return s.empty() ? "—" : s;
}
std::string limit_cell(const json& v, const std::string& limit_suffix) {
  const json& l = get(v, "limit");
  if (!l.is_number() || !(l.get<double>() > 0)) return "—";
  return fmt(l) + limit_suffix;
}
std::string utilisation_cell(const json& v) {
  const json& u = get(v, "utilisation");
  if (str(get(v, "status"), "") == "not_checked" || !u.is_number() || !get(v, "limit").is_number() ||
      !(get(v, "limit").get<double>() > 0))
    return "—";
  return fmt_percent(u.get<double>());
}
std::string status_class(const std::string& s) {
  if (s == "pass") return "pass";
  if (s == "fail" || s == "incomplete" || s == "unresolved") return "fail";
  return "na";
}

std::string governing_text(const json& g) {
  if (!g.is_object()) return "—";
  std::string s = str(get(g, "train"), "?");
  // A static check (LM71) records speed 0: no speed then.
  if (get(g, "speed_kmh").is_number() && get(g, "speed_kmh").get<double>() > 0)
    s += " @ " + fmt_sig(get(g, "speed_kmh").get<double>(), 5) + " km/h";
  else if (get(g, "speed_kmh").is_number()) s += " (static)";
  if (get(g, "x_m").is_number()) s += ", x = " + fmt(get(g, "x_m")) + " m";
  if (get(g, "vehicle").is_number())
    s += ", vehicle " + fmt(get(g, "vehicle")) +
         (get(g, "vehicle_role").is_string() ? " (" + get(g, "vehicle_role").get<std::string>() + ")" : "");
  if (get(g, "variant").is_string()) s += ", variant " + get(g, "variant").get<std::string>();
  if (get(g, "contact_loss_cases").is_number() && get(g, "contact_loss_cases").get<double>() > 0)
    s += "; CONTACT LOSS in " + fmt(get(g, "contact_loss_cases")) + " realisation(s)";
  return s;
}

// A cell's value of a metric (the checked statistic, or mean / std …).
std::optional<double> cell_value(const json& cell, const std::string& metric, const std::string& field) {
  const json& v = get(get(get(cell, "metrics"), metric), field);
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

// Metric names (with their @ qualifier) of a prefix present in some cell of a group.
std::vector<std::string> metrics_with_prefix(const json& cells, const std::string& group, const std::string& prefix) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& c : cells) {
    if (str(get(c, "group")) != group) continue;
    const json& m = get(c, "metrics");
    if (!m.is_object()) continue;
    for (auto it = m.begin(); it != m.end(); ++it)
      if (campaigns::parse_metric_name(it.key()).metric == prefix && seen.insert(it.key()).second) out.push_back(it.key());
  }
  return out;
}

SpeedSeries speed_series(const json& cells, const std::string& group, const std::string& train, const std::string& band,
                         const std::vector<std::string>& metrics, double scale) {
  std::vector<std::tuple<double, double, double, double>> rows;  // speed, statistic, mean, std (of the max metric)
  for (const auto& c : cells) {
    if (str(get(c, "group")) != group || str(get(c, "train")) != train || str(get(c, "band")) != band) continue;
    if (!get(c, "speed_kmh").is_number()) continue;
    double best = -std::numeric_limits<double>::infinity(), mean = 0, sd = 0;
    for (const auto& m : metrics) {
      const auto s = cell_value(c, m, "statistic");
      if (s && std::abs(*s) > best) {
        best = std::abs(*s);
        mean = std::abs(cell_value(c, m, "mean").value_or(*s));
        sd = cell_value(c, m, "std").value_or(0.0);
      }
    }
    if (std::isfinite(best)) rows.emplace_back(get(c, "speed_kmh").get<double>(), best, mean, sd);
  }
  std::sort(rows.begin(), rows.end());
  SpeedSeries s;
  for (const auto& [v, st, m, sd] : rows) {
    s.speed.push_back(v);
    s.value.push_back(st * scale);
    s.mean.push_back(m * scale);
    s.lo.push_back((m - sd) * scale);
    s.hi.push_back((m + sd) * scale);
  }
  return s;
}

std::vector<std::string> string_list(const json& a) {
  std::vector<std::string> v;
  if (a.is_array())
    for (const auto& e : a)
      if (e.is_string()) v.push_back(e.get<std::string>());
  return v;
}

const json* find_verdict(const json& verdicts, const std::string& id) {
  if (!verdicts.is_array()) return nullptr;
  for (const auto& v : verdicts)
    if (str(get(v, "id")) == id) return &v;
  return nullptr;
}

// Axles of a library train by name (EN 1991-2 HSLM-A table or the real-train library), or of an inline
// spec with "axles"; empty when unknown (a multibody train described inline, say).
std::vector<Axle> train_axles(const json& spec) {
  std::vector<Axle> axles;
  if (spec.is_string()) {
    const std::string name = spec.get<std::string>();
    if (auto t = eurocode::find_train(name)) return t->axles;
    if (name.rfind("HSLM-A", 0) == 0) {
      try {
        return eurocode::hslm_a_axles(std::stoi(name.substr(6)));
      } catch (const std::exception&) {
      }
    }
    return axles;
  }
  const json& a = get(spec, "axles");
  if (a.is_array())
    for (const auto& e : a)
      if (get(e, "offset_m").is_number() && get(e, "load_N").is_number())
        axles.push_back({get(e, "offset_m").get<double>(), get(e, "load_N").get<double>()});
  if (axles.empty() && get(spec, "train").is_string()) return train_axles(get(spec, "train"));
  return axles;
}
std::string train_label(const json& spec) {
  if (spec.is_string()) return spec.get<std::string>();
  if (get(spec, "name").is_string()) return get(spec, "name").get<std::string>();
  return "inline train";
}

json limit_line(double y, const std::string& label) { return {{"y", y}, {"label", label}}; }

std::string versions_line() {
  std::string s = "Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                  std::to_string(EIGEN_MINOR_VERSION);
  s += ", nlohmann_json " + std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
       "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  s += std::string(", SQLite ") + sqlite3_libversion();
#ifdef __VERSION__
  s += std::string(", compiler ") + __VERSION__;
#endif
  return s;
}

}  // namespace viaduct::reports::detail
