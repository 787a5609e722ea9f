#pragma once
// The record of one case as it leaves the case loop: what the store keeps, the summary reduces and the
// procedure's reruns compare. Shared by the parts of campaigns/ (cases, store, summary, procedure, run),
// so that none of them depends on another for it.

#include <string>
#include <utility>
#include <vector>

namespace viaduct::campaigns {

// Metrics of one case, in the campaign's column order (metric_columns): names carry units and the
// section / vehicle / wheel they belong to, e.g. "a_filtered_ms2@x=18", "body_a_ms2@vehicle=3".
struct CaseResult {
  int index = 0;
  std::string key;
  std::string status = "ok";  // "ok" or "failed" (a numerical outcome, with its message)
  std::string message;
  std::vector<std::pair<std::string, double>> metrics;
  double wall_time_s = 0.0;  // stored in results.sqlite only, never in the byte-compared exports
  std::string history_csv;   // outputs.keep_histories (FE cases)
};

}  // namespace viaduct::campaigns
