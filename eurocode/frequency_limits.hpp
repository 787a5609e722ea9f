#pragma once
// Limits of the first bending frequency n₀ of EN 1991-2 Figure 6.10 (§6.4.4) [M], valid 4 m <= L <= 100 m:
//   upper: n₀ = 94.76 · L^−0.748
//   lower: n₀ = 80 / L (4 m <= L <= 20 m), 23.58 · L^−0.592 (20 m < L <= 100 m); both 4.0 Hz at 20 m.
// Unverified: from memory in the fact sheet (§2.1).

#include <nlohmann/json.hpp>
#include <string>

namespace viaduct::eurocode {

struct FrequencyLimits {
  double span_m = 0.0;
  double lower_hz = 0.0;
  double upper_hz = 0.0;
  bool within_validity = false;  // 4 m <= L <= 100 m; the formulas are still evaluated outside
};
FrequencyLimits figure_6_10_limits(double span_m);

enum class FrequencyPosition { below_lower, within, above_upper };
const char* to_string(FrequencyPosition p);

struct FrequencyAssessment {
  FrequencyLimits limits;
  double n0_hz = 0.0;
  FrequencyPosition position = FrequencyPosition::within;
  std::string clause = "EN 1991-2 Figure 6.10 (confirmed: fact sheet [Vs], S1, S2)";
};
FrequencyAssessment assess_first_frequency(double span_m, double n0_hz);
nlohmann::json to_json(const FrequencyAssessment& a);

}  // namespace viaduct::eurocode
