#include "eurocode/limits.hpp"

#include <limits>

namespace viaduct::eurocode {

DesignLimits DesignLimits::recommended() {
  // Sources: ../shared/reference/eurocode-and-data.md, "Verification status, second pass" (S1 French
  // railway-bridge code re-read on NF EN 1990/A1; S3 NBN EN 1990 ANB:2021 quoting the EN values; S4 Infrabel
  // PTR CE01 ch. 9).
  DesignLimits d;
  d.deck_acceleration_ballasted_ms2 = {
      3.5, "EN 1990 A2.4.4.2.1(4)P recommended gamma_bt (confirmed: NBN EN 1990 ANB:2021, French railway-bridge code)", false,
      false};
  d.deck_acceleration_direct_fastening_ms2 = {
      5.0, "EN 1990 A2.4.4.2.1(4)P recommended gamma_df (confirmed: NBN EN 1990 ANB:2021, French railway-bridge code)", false,
      false};
  d.deflection_span_ratio = {
      600.0, "EN 1990 A2.4.4.2.3(1) recommended L/600 (confirmed: French railway-bridge code; a National Annex may replace it)",
      false, false};
  // EN leaves the end-rotation limits to the relevant authority: the defaults are a railway's rule.
  d.end_rotation_abutment_rad = {6.5e-3,
                                 "railway authority (Infrabel PTR CE01 ch. 9), ballasted track; EN 1990 A2.4.4.2.3 leaves the "
                                 "value to the relevant authority",
                                 false, false};
  d.end_rotation_between_decks_rad = {10e-3,
                                      "railway authority (Infrabel PTR CE01 ch. 9), ballasted track; EN 1990 A2.4.4.2.3 leaves "
                                      "the value to the relevant authority",
                                      false, false};
  d.end_rotation_abutment_rad.origin = d.end_rotation_between_decks_rad.origin = "railway authority";
  const std::string a29 = "EN 1990 A2.4.4.3, Table A2.9 (confirmed: French railway-bridge code; b_v in the passenger vehicles)";
  d.comfort_very_good_ms2 = {1.0, a29 + ", very good", false, false};
  d.comfort_good_ms2 = {1.3, a29 + ", good", false, false};
  d.comfort_acceptable_ms2 = {2.0, a29 + ", acceptable", false, false};
  return d;
}

const std::vector<std::pair<std::string, Limit DesignLimits::*>>& DesignLimits::keys() {
  static const std::vector<std::pair<std::string, Limit DesignLimits::*>> k = {
      {"deck_acceleration_ballasted_ms2", &DesignLimits::deck_acceleration_ballasted_ms2},
      {"deck_acceleration_direct_fastening_ms2", &DesignLimits::deck_acceleration_direct_fastening_ms2},
      {"deflection_span_ratio", &DesignLimits::deflection_span_ratio},
      {"end_rotation_abutment_rad", &DesignLimits::end_rotation_abutment_rad},
      {"end_rotation_between_decks_rad", &DesignLimits::end_rotation_between_decks_rad},
      {"comfort_very_good_ms2", &DesignLimits::comfort_very_good_ms2},
      {"comfort_good_ms2", &DesignLimits::comfort_good_ms2},
      {"comfort_acceptable_ms2", &DesignLimits::comfort_acceptable_ms2},
  };
  return k;
}

const std::vector<std::pair<std::string, std::optional<Limit> DesignLimits::*>>& DesignLimits::optional_keys() {
  static const std::vector<std::pair<std::string, std::optional<Limit> DesignLimits::*>> k = {
      {"deck_end_displacement_m", &DesignLimits::deck_end_displacement_m},
      {"lateral_frequency_hz", &DesignLimits::lateral_frequency_hz},
      {"transverse_angle_rad", &DesignLimits::transverse_angle_rad},
      {"transverse_radius_single_deck_m", &DesignLimits::transverse_radius_single_deck_m},
      {"transverse_radius_multi_deck_m", &DesignLimits::transverse_radius_multi_deck_m},
      {"deck_twist_t1_mm_per_3m", &DesignLimits::deck_twist_t1_mm_per_3m},
      {"deck_twist_t2_mm_per_3m", &DesignLimits::deck_twist_t2_mm_per_3m},
      {"deck_twist_t3_mm_per_3m", &DesignLimits::deck_twist_t3_mm_per_3m},
      {"deck_twist_total_mm_per_3m", &DesignLimits::deck_twist_total_mm_per_3m},
  };
  return k;
}

PlausibleRange plausible_range(const std::string& key) {
  auto ends = [&](const char* tail) {
    const std::string t(tail);
    return key.size() >= t.size() && key.compare(key.size() - t.size(), t.size(), t) == 0;
  };
  if (key.rfind("deck_acceleration", 0) == 0) return {0.5, 50.0, "m/s^2 (3.5 for 3.5 m/s^2, not 0.36 g or 3500 mm/s^2)"};
  if (key == "deflection_span_ratio") return {100.0, 5000.0, "the span over the deflection (600 for L/600, not 1/600)"};
  if (ends("_rad")) return {1e-3, 2e-2, "rad (6.5e-3 for 6.5 mrad)"};
  if (key == "deck_end_displacement_m") return {2e-4, 2e-2, "m (2e-3 for 2 mm)"};
  // Issue 40: a lateral frequency limit of 0.3 to 10 Hz (1.2 Hz recalled), a radius of 500 m to 100 km
  // (Table A2.8 as recalled: 1 700 to 17 500 m).
  if (key == "lateral_frequency_hz") return {0.3, 10.0, "Hz (1.2 for 1.2 Hz)"};
  if (key.rfind("transverse_radius", 0) == 0) return {500.0, 1e5, "m (14000 for 14 km)"};
  // Issue 40: a twist of 0.3 to 20 mm per 3 m (EN's t3 1.5 to tT 7.5 mm/3m; mm, not m).
  if (key.rfind("deck_twist", 0) == 0) return {0.3, 20.0, "mm per 3 m (4.5 for 4.5 mm/3m, not 0.0045)"};
  if (key.rfind("comfort", 0) == 0) return {0.3, 5.0, "m/s^2 (1.0 for 1.0 m/s^2)"};
  return {0.0, std::numeric_limits<double>::infinity(), ""};
}

nlohmann::json to_json(const DesignLimits& d) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, member] : DesignLimits::keys()) {
    const Limit& l = d.*member;
    j[key] = {{"value", l.value},
              {"source", l.source},
              {"unverified", l.unverified},
              {"overridden", l.overridden},
              {"origin", l.origin}};
  }
  for (const auto& [key, member] : DesignLimits::optional_keys())  // no default: listed when a campaign gives it
    if (const auto& l = d.*member)
      j[key] = {{"value", l->value},
                {"source", l->source},
                {"unverified", l->unverified},
                {"overridden", l->overridden},
                {"origin", l->origin}};
  return j;
}

}  // namespace viaduct::eurocode
