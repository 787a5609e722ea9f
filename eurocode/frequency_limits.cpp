#include "eurocode/frequency_limits.hpp"

#include <cmath>
#include <stdexcept>

namespace viaduct::eurocode {

FrequencyLimits figure_6_10_limits(double L) {
  if (!(L > 0)) throw std::invalid_argument("figure_6_10_limits: span must be > 0");
  FrequencyLimits f;
  f.span_m = L;
  f.upper_hz = 94.76 * std::pow(L, -0.748);                         // Fig. 6.10 upper [M]
  f.lower_hz = L <= 20.0 ? 80.0 / L : 23.58 * std::pow(L, -0.592);  // Fig. 6.10 lower [M]
  f.within_validity = L >= 4.0 && L <= 100.0;
  return f;
}

const char* to_string(FrequencyPosition p) {
  switch (p) {
    case FrequencyPosition::below_lower: return "below_lower_limit";
    case FrequencyPosition::within: return "within_limits";
    case FrequencyPosition::above_upper: return "above_upper_limit";
  }
  return "?";
}

FrequencyAssessment assess_first_frequency(double L, double n0) {
  if (!(n0 > 0)) throw std::invalid_argument("assess_first_frequency: n0 must be > 0");
  FrequencyAssessment a;
  a.limits = figure_6_10_limits(L);
  a.n0_hz = n0;
  a.position = n0 < a.limits.lower_hz   ? FrequencyPosition::below_lower
               : n0 > a.limits.upper_hz ? FrequencyPosition::above_upper
                                        : FrequencyPosition::within;
  return a;
}

nlohmann::json to_json(const FrequencyAssessment& a) {
  return {{"span_m", a.limits.span_m},
          {"n0_hz", a.n0_hz},
          {"lower_limit_hz", a.limits.lower_hz},
          {"upper_limit_hz", a.limits.upper_hz},
          {"position", to_string(a.position)},
          {"within_validity", a.limits.within_validity},
          {"clause", a.clause},
          {"unverified", false}};
}

}  // namespace viaduct::eurocode
