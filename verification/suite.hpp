#pragma once
// The verification suite: every case in report order, run one after the other, and the result as the
// JSON contract of verification.json:
//   {"version", "date", "passed", "n_cases", "n_failed", "full", "wall_time_s",
//    "cases": [{"id", "title", "group", "purpose", "reference", "source", "quantity", "computed", "expected",
//               "error", "tolerance", "criterion", "passed", "checks": [...], "note", "wall_time_s", "slow"}]}

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "verification/case.hpp"

namespace viaduct::verification {

// Every case, fast and slow, in report order.
std::vector<VerificationCase> all_cases();
// The case with this id; std::out_of_range if there is none.
const VerificationCase& find_case(const std::string& id);

// Runs one case: times it and turns an exception into a failed result (with the message in `failure`).
CaseResult run_case(const VerificationCase& c);

struct SuiteOptions {
  bool full = false;                                    // also the slow cases, and the long variants of the others
  std::vector<std::string> only;                        // ids or id prefixes ("beam." …); empty: every case of the run
  std::function<void(const CaseResult&)> on_case_done;  // progress
};

struct SuiteResult {
  std::string version, date;  // Viaduct version; UTC ISO 8601 time of the run
  bool full = false;
  std::vector<CaseResult> cases;
  int n_failed = 0;
  bool passed() const { return n_failed == 0 && !cases.empty(); }
  double wall_time_s = 0.0;
};

SuiteResult run_suite(const SuiteOptions& options);

// Whether the running suite asked for the long variants (--full); cases read it.
bool full_run();
void set_full_run(bool full);

std::string viaduct_version();
std::string utc_now_iso();

nlohmann::json to_json(const CaseResult& r);
nlohmann::json to_json(const SuiteResult& s);

}  // namespace viaduct::verification
