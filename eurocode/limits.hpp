#pragma once
// The limits the dynamic checks compare against, each with its source, so that a National Annex, a
// railway's rules or a project's values can replace any of them and the verdict says whose value it used.
// Defaults are the EN recommended values; `unverified` follows the verification-status table of
// ../shared/reference/eurocode-and-data.md ([Vs] there → false here, with the confirming source named).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace viaduct::eurocode {

struct Limit {
  double value = 0.0;
  std::string source;       // the clause and who confirms the value, or the user's source of an override
  bool unverified = false;  // the value is not confirmed by a published source (fact sheet [M]/[M?])
  bool overridden = false;  // replaced by a campaign's "limits" section or annex file
  // Whose default it is: "EN recommended", or "railway authority" where EN leaves the value to the relevant
  // authority (the end rotations, EN 1990 A2.4.4.2.3).
  std::string origin = "EN recommended";
};

struct DesignLimits {
  Limit deck_acceleration_ballasted_ms2;         // γ_bt, EN 1990 A2.4.4.2.1(4)P
  Limit deck_acceleration_direct_fastening_ms2;  // γ_df
  Limit deflection_span_ratio;                   // L/δ ≥ this under LM71 × Φ, A2.4.4.2.3(1)
  Limit end_rotation_abutment_rad;               // deck end ↔ embankment, ballasted
  Limit end_rotation_between_decks_rad;          // θ₁ + θ₂ between two decks, ballasted
  Limit comfort_very_good_ms2;                   // b_v, EN 1990 Table A2.9
  Limit comfort_good_ms2;
  Limit comfort_acceptable_ms2;
  // Vertical displacement of a deck end relative to the adjacent construction (the embankment or the next
  // deck) under variable actions, EN 1991-2 6.5.4.5.2 (issue 39). The fact sheet has it from memory only
  // ([M?]: 3 mm for a line speed up to 160 km/h, 2 mm above) and no stored source confirms the clause's
  // values, so there is no default: the campaign gives the value for its line speed with its source
  // (`deck_end_displacement_m` in "limits"); without one the check is not_checked. Not among keys(): a
  // limit without a value has no place in summary.json's "limits" (to_json lists it when given).
  std::optional<Limit> deck_end_displacement_m;
  // EN 1990 A2.4.4.2.4 (issue 40): the first lateral frequency of a span (f_h0; 1.2 Hz in the fact sheet,
  // from memory [M?]) and Table A2.8's largest change of angle and smallest horizontal radius of curvature
  // (by speed class, the radius for a single deck or for several decks; from memory [M?]). No stored source
  // confirms them (a Finnish National Annex lists A2.4.4.2.4(2) Table A2.8 NOTE 3 and A2.4.4.2.4(3) as
  // nationally determined, no values), so none has a default: the campaign gives each with its source
  // ("limits"); without one the check is not_checked, its value shown. Listed by to_json when given.
  std::optional<Limit> lateral_frequency_hz;
  std::optional<Limit> transverse_angle_rad;
  std::optional<Limit> transverse_radius_single_deck_m;
  std::optional<Limit> transverse_radius_multi_deck_m;
  // EN 1990 A2.4.4.2.2's deck twist limits t1 / t2 / t3 (V <= 120 / 120-200 / > 200 km/h) and the total tT
  // (issue 40). These do have EN recommended values ([Vs], campaigns/procedure/deck_twist.cpp holds them):
  // optional here so that a campaign without a deck with torsion lists none; given (a National Annex or a
  // project's value with its source), they replace that default in deck_twist, deck_twist_dynamic and
  // deck_twist_total.
  std::optional<Limit> deck_twist_t1_mm_per_3m;
  std::optional<Limit> deck_twist_t2_mm_per_3m;
  std::optional<Limit> deck_twist_t3_mm_per_3m;
  std::optional<Limit> deck_twist_total_mm_per_3m;
  // The optional limits above (no default), by key, in a fixed order (deck_end_displacement_m first).
  static const std::vector<std::pair<std::string, std::optional<Limit> DesignLimits::*>>& optional_keys();

  // The EN recommended values with their confirming sources (fact sheet, verification status); the end
  // rotations, which EN leaves to the relevant authority, a railway authority's rule.
  static DesignLimits recommended();
  // The keys of a "limits" section, in a fixed order, with the member each names.
  static const std::vector<std::pair<std::string, Limit DesignLimits::*>>& keys();
};

// The range in which a limit's value is plausible in its key's unit: a value outside is a unit typed
// wrong, refused at its pointer (issue 38: L/600 typed as 0.0016667 made the deflection limit 12 km; 6.5
// mrad typed as 6.5 rad passed every end rotation). Wide enough for every National Annex and railway rule
// the fact sheet lists (γ 3.5 / 5 m/s², L/600 … L/2000, θ 2–10 mrad, b_v 1.0–2.0 m/s²).
struct PlausibleRange {
  double lo = 0.0, hi = 0.0;
  std::string unit;  // what the value means, with an example ("the span over the deflection: 600 for L/600")
};
PlausibleRange plausible_range(const std::string& key);

// {"key": {"value", "source", "unverified", "overridden", "origin"}, …} for summary.json.
nlohmann::json to_json(const DesignLimits& limits);

}  // namespace viaduct::eurocode
