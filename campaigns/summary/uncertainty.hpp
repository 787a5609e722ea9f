#pragma once
// The statistics of an uncertain study (docs/uncertainty.md): per check, the runs' responses against the
// limit — the probability of exceedance with its Wilson and Clopper–Pearson intervals, the characteristic
// value with its bootstrap interval, Sobol' indices where the design is Saltelli's, the adaptive stages.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/file/campaign.hpp"

namespace viaduct::campaigns {

// summary.json "uncertainty": per check, the runs' responses and the estimators. responses[q][r] is run
// r's response to check q (NaN where the run has no value for it).
struct UncertainResponses {
  std::vector<std::string> ids;         // "deck_acceleration", "passenger_comfort"
  std::vector<std::string> quantities;  // what is measured, with the statistic
  std::vector<double> limits;
  std::vector<std::string> limit_sources;
  std::string unit = "m/s^2";
  std::vector<std::vector<double>> responses;
  std::vector<bool> complete;      // per run: every case finished and ok
  std::vector<bool> contact_loss;  // per run: a case lost wheel-rail contact
};
nlohmann::json uncertainty_json(const Campaign& c, const UncertainResponses& r);

}  // namespace viaduct::campaigns
