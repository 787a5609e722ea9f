#pragma once
// One case's metrics (issue 21): the typed record every solver's passage is reduced to — the FE and
// interaction passages (engine PassageResult, with the band-limited deck accelerations) and the modal
// one (eurocode ModalPassageResult) — and the one place where the store's column names are made
// ("a_filtered_ms2@x=18", "body_a_ms2@vehicle=3") and read back.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace viaduct::campaigns {

// The metrics' names: metric@location, units in the name (store.hpp splits them at '@').
namespace metric_name {
inline constexpr std::string_view raw_acceleration = "a_ms2";            // FE deck |a|, unfiltered
inline constexpr std::string_view deck_acceleration = "a_filtered_ms2";  // band-limited (EN 1990 A2.4.4.2.1(4)P)
inline constexpr std::string_view displacement = "w_m";
inline constexpr std::string_view bending_moment = "M_Nm";
inline constexpr std::string_view body_acceleration = "body_a_ms2";
inline constexpr std::string_view bogie_acceleration = "bogie_a_ms2";
inline constexpr std::string_view contact_min = "contact_min_N";
inline constexpr std::string_view contact_max = "contact_max_N";
inline constexpr std::string_view contact_loss = "contact_loss";  // 1 if a contact force turned tensile
// A deck with torsion (issue 40): band-limited |a| at the deck's edges, w + e·φ at e = ±width/2.
inline constexpr std::string_view edge_acceleration = "a_edge_filtered_ms2";
// A deck with torsion, FE and interaction groups (issue 40): the rails' twist over 3 m under the loaded
// track, gauge × max |φ(x + 3 m) − φ(x)| over the passage and the deck (m; EN 1990 A2.4.4.2.2).
inline constexpr std::string_view deck_twist = "deck_twist_m";
// Issue 39 item 3: max |V| at a section (the greater side at a node), a support's max and min reaction.
inline constexpr std::string_view shear = "V_N";
inline constexpr std::string_view reaction_max = "R_max_N";
// The largest uplift, max(0, −R) over the passage (≥ 0, larger is worse, as every other metric: statistics
// and envelopes over realisations and speeds take its max); −R_uplift is the smallest reaction.
inline constexpr std::string_view reaction_uplift = "R_uplift_N";

std::string at_section(std::string_view metric, double x_m);   // "w_m@x=18" (x as %.6g)
std::string at_vehicle(std::string_view metric, int vehicle);  // "body_a_ms2@vehicle=3"
std::string at_wheel(std::string_view metric, int wheel);      // "contact_min_N@wheel=0"
// A deck with torsion (issue 40): under another track than the loaded one, "a_filtered_ms2@x=12.5,track=1";
// at a line y of the deck, "a_edge_filtered_ms2@x=12.5,y=-6".
std::string at_section_track(std::string_view metric, double x_m, int track);
std::string at_section_y(std::string_view metric, double x_m, double y_m);
std::string at_support(std::string_view metric, int support);  // "R_max_N@support=0" (supports_of order)
}  // namespace metric_name

// A column name taken apart: its metric and where it was measured.
struct MetricLocation {
  std::string metric;          // the part before '@' (the whole name if none)
  std::string location;        // the part after it ("x=18", "vehicle=3"; "" if none)
  std::optional<double> x_m;   // "@x="
  std::optional<int> vehicle;  // "@vehicle="
  std::optional<int> wheel;    // "@wheel="
  std::optional<int> track;    // ",track=" after the section (issue 40): under that track, not the loaded one
  std::optional<int> support;  // "@support="
};
MetricLocation parse_metric_name(const std::string& name);
// The unit of a metric from its name's suffix ("_ms2" → "m/s2", "_Nm" → "N·m", "_N", "_rad", "_m", "_J",
// "_s", "_hz"); "1" for a count or a ratio (contact_loss, dynamic factors).
std::string metric_unit(const std::string& metric);
// A speed or an x as keys, columns and messages print it: %.6g ("249.6", "18").
std::string label(double x);

// Peaks of one deck section over the passage.
struct SectionMetrics {
  double x_m = 0.0;
  std::optional<double> raw_acceleration_ms2;  // FE only: the modal truncation at the cut-off is the filter
  double deck_acceleration_ms2 = 0.0;          // max |a| band-limited at the acceleration cut-off
  double displacement_m = 0.0;                 // max |w|
  double bending_moment_Nm = 0.0;              // max |M|
  // A deck with torsion (issue 40), FE only: the band-limited max |a| under every other track (index, value)
  // and at the deck's two edges (y = −width/2, +width/2), each w + e·φ.
  std::vector<std::pair<int, double>> other_track_acceleration_ms2;
  std::vector<std::pair<double, double>> edge_acceleration_ms2;
  std::optional<double> shear_N;  // max |V|, both sides (issue 39 item 3; stores of before: none)
};
// A support's vertical reaction over the passage (N, upward positive), issue 39 item 3.
struct SupportMetrics {
  int support = 0;                                    // supports_of order
  double max_reaction_N = 0.0, min_reaction_N = 0.0;  // min ≤ 0 (R = 0 before the train arrives): stored as R_uplift_N = −min
};
struct VehicleMetrics {
  int vehicle = 0;
  double body_acceleration_ms2 = 0.0;            // max |b_v| (EN 1990 A2.4.4.3)
  std::optional<double> bogie_acceleration_ms2;  // vehicles with bogies only
};
struct WheelMetrics {
  int wheel = 0;
  double min_contact_force_N = 0.0, max_contact_force_N = 0.0;
};

struct CaseMetrics {
  std::vector<SectionMetrics> sections;  // the campaign's outputs.sections_m, in order
  std::vector<VehicleMetrics> vehicles;  // interaction only: outputs.vehicles (default all)
  std::vector<WheelMetrics> wheels;      // interaction only: outputs.wheels
  std::optional<bool> contact_loss;      // interaction only
  std::vector<SupportMetrics> supports;  // every support of the bridge
  std::optional<double> deck_twist_m;    // a deck with torsion, FE and interaction only (issue 40)
};

// The record as the store keeps it: named columns in cases.csv order (sections, then vehicles,
// wheels and contact loss; then, issue 39 item 3, the sections' shear and the supports' reactions; then,
// issue 40, the deck twist).
std::vector<std::pair<std::string, double>> metric_columns(const CaseMetrics& m);
std::vector<std::string> metric_column_names(const CaseMetrics& m);

// A stored case's metric by name; none if the case does not have it.
std::optional<double> stored_metric(const std::vector<std::pair<std::string, double>>& metrics, std::string_view name);

}  // namespace viaduct::campaigns
