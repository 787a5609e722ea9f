#include "campaigns/cases/case_metrics.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace viaduct::campaigns {
namespace metric_name {

std::string at_section(std::string_view metric, double x_m) { return std::string(metric) + "@x=" + label(x_m); }
std::string at_vehicle(std::string_view metric, int vehicle) {
  return std::string(metric) + "@vehicle=" + std::to_string(vehicle);
}
std::string at_wheel(std::string_view metric, int wheel) { return std::string(metric) + "@wheel=" + std::to_string(wheel); }
std::string at_support(std::string_view metric, int support) {
  return std::string(metric) + "@support=" + std::to_string(support);
}

std::string at_section_track(std::string_view metric, double x_m, int track) {
  return at_section(metric, x_m) + ",track=" + std::to_string(track);
}
std::string at_section_y(std::string_view metric, double x_m, double y_m) { return at_section(metric, x_m) + ",y=" + label(y_m); }

}  // namespace metric_name

std::string label(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

MetricLocation parse_metric_name(const std::string& name) {
  MetricLocation out;
  const auto at = name.find('@');
  out.metric = name.substr(0, at);
  if (at == std::string::npos) return out;
  const std::string where = name.substr(at + 1);
  out.location = where;
  auto value_of = [&](std::string_view tag) -> std::optional<std::string> {
    if (where.rfind(tag, 0) != 0) return std::nullopt;
    return where.substr(tag.size());
  };
  if (const auto x = value_of("x=")) out.x_m = std::strtod(x->c_str(), nullptr);
  if (const auto v = value_of("vehicle=")) out.vehicle = std::atoi(v->c_str());
  if (const auto w = value_of("wheel=")) out.wheel = std::atoi(w->c_str());
  if (const auto t = where.find(",track="); t != std::string::npos) out.track = std::atoi(where.c_str() + t + 7);
  if (const auto k = value_of("support=")) out.support = std::atoi(k->c_str());
  return out;
}

std::string metric_unit(const std::string& metric) {
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return metric.size() > s.size() && metric.compare(metric.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_ms2")) return "m/s2";
  if (ends("_Nm")) return "N·m";
  if (ends("_N")) return "N";
  if (ends("_rad")) return "rad";
  if (ends("_m")) return "m";
  if (ends("_J")) return "J";
  if (ends("_s")) return "s";
  if (ends("_hz")) return "Hz";
  return "1";
}

std::vector<std::pair<std::string, double>> metric_columns(const CaseMetrics& m) {
  namespace n = metric_name;
  std::vector<std::pair<std::string, double>> out;
  for (const SectionMetrics& s : m.sections) {
    if (s.raw_acceleration_ms2) out.emplace_back(n::at_section(n::raw_acceleration, s.x_m), *s.raw_acceleration_ms2);
    out.emplace_back(n::at_section(n::deck_acceleration, s.x_m), s.deck_acceleration_ms2);
    out.emplace_back(n::at_section(n::displacement, s.x_m), s.displacement_m);
    out.emplace_back(n::at_section(n::bending_moment, s.x_m), s.bending_moment_Nm);
    for (const auto& [track, a] : s.other_track_acceleration_ms2)
      out.emplace_back(n::at_section_track(n::deck_acceleration, s.x_m, track), a);
    for (const auto& [y, a] : s.edge_acceleration_ms2) out.emplace_back(n::at_section_y(n::edge_acceleration, s.x_m, y), a);
  }
  for (const VehicleMetrics& v : m.vehicles) {
    out.emplace_back(n::at_vehicle(n::body_acceleration, v.vehicle), v.body_acceleration_ms2);
    if (v.bogie_acceleration_ms2) out.emplace_back(n::at_vehicle(n::bogie_acceleration, v.vehicle), *v.bogie_acceleration_ms2);
  }
  for (const WheelMetrics& w : m.wheels) {
    out.emplace_back(n::at_wheel(n::contact_min, w.wheel), w.min_contact_force_N);
    out.emplace_back(n::at_wheel(n::contact_max, w.wheel), w.max_contact_force_N);
  }
  if (m.contact_loss) out.emplace_back(std::string(n::contact_loss), *m.contact_loss ? 1.0 : 0.0);
  for (const SectionMetrics& s : m.sections)
    if (s.shear_N) out.emplace_back(n::at_section(n::shear, s.x_m), *s.shear_N);
  for (const SupportMetrics& r : m.supports) {
    out.emplace_back(n::at_support(n::reaction_max, r.support), r.max_reaction_N);
    out.emplace_back(n::at_support(n::reaction_uplift, r.support), std::max(0.0, -r.min_reaction_N));
  }
  if (m.deck_twist_m) out.emplace_back(std::string(n::deck_twist), *m.deck_twist_m);
  return out;
}

std::vector<std::string> metric_column_names(const CaseMetrics& m) {
  std::vector<std::string> out;
  for (auto& [name, value] : metric_columns(m)) out.push_back(std::move(name));
  return out;
}

std::optional<double> stored_metric(const std::vector<std::pair<std::string, double>>& metrics, std::string_view name) {
  for (const auto& [k, v] : metrics)
    if (k == name) return v;
  return std::nullopt;
}

}  // namespace viaduct::campaigns
