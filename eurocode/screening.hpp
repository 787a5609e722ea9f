#pragma once
// Is a dynamic analysis required? EN 1991-2 §6.4.4, the Figure 6.9 flow chart — as far as it can be
// sourced. The whole chart is [M?] in the fact sheet (§2.2: "reconstructed from memory, uncertain"), and
// the numerical contents of Annex F Tables F.1/F.2 ((v/n₀)lim) are [NF]. So:
//   * every answer carries `unverified = true` and the chain of boxes it followed;
//   * where the chart needs (v/n₀)lim, the caller may supply it (read from Table F.1/F.2); without it the
//     answer is `cannot_decide`;
//   * where the chart needs the torsional frequency n_T and it is not given, the answer is `cannot_decide`;
//   * where n_T is given and n_T <= 1.2 n0, never `not_required` (issue 40), whichever branch was followed.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace viaduct::eurocode {

enum class ScreeningDecision { required, not_required, cannot_decide };
const char* to_string(ScreeningDecision d);

struct ScreeningInput {
  double span_m = 0.0;                  // L (determinant span for a simple structure)
  double n0_hz = 0.0;                   // first bending frequency under permanent actions
  double max_line_speed_m_per_s = 0.0;  // V, the maximum line speed at the site
  bool continuous = false;              // continuous bridge
  // "Simple structure" (Fig. 6.9 note 1 [M?]): simply supported, line-beam or simple-plate behaviour,
  // negligible skew, rigid supports.
  bool simple_structure = true;
  std::optional<double> torsion_frequency_hz;  // n_T
  std::optional<double> v_over_n0_limit_m;     // (v/n₀)lim from Annex F Table F.1/F.2, if read by the user
};

struct ScreeningResult {
  ScreeningDecision decision = ScreeningDecision::cannot_decide;
  std::string reason;
  std::vector<std::string> path;  // the boxes of Figure 6.9 that were followed, in order
  bool unverified = true;         // Figure 6.9 is [M?]: check against the standard
  std::string clause = "EN 1991-2 §6.4.4, Figure 6.9 (unverified: [M?] reconstruction in the fact sheet)";
};

// Throws std::invalid_argument for non-positive L, n₀ or V.
ScreeningResult dynamic_analysis_required(const ScreeningInput& input);
nlohmann::json to_json(const ScreeningResult& r);

}  // namespace viaduct::eurocode
