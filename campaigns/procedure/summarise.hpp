#pragma once
// The EN procedure's result for a run: the summary (statistics + verdicts) and what PASS means.
// summarise = the statistics (campaigns/summary/aggregate.hpp) + the verdicts on the checked statistic
// (campaigns/procedure/verdicts.hpp) + the rule that turns them into the run's outcome; the post-run
// checks (campaigns/procedure/post_run.hpp) may then change verdicts and call record_outcome again.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/cases/cases.hpp"
#include "campaigns/procedure/dynamic_factors.hpp"
#include "campaigns/procedure/scope.hpp"
#include "campaigns/summary/aggregate.hpp"
#include "eurocode/checks.hpp"

namespace viaduct::campaigns {

struct Summary {
  nlohmann::json json;                      // summary.json
  std::vector<eurocode::Verdict> verdicts;  // also in json["verdicts"]
  bool complete = false;                    // every case finished
  int n_failed = 0;                         // cases with status "failed"
  // PASS means every check the campaign's scope requires was made and passed (issue 38): complete, no
  // failed case, and every verdict pass, info (Eq. 6.15) or not checkable in a planar model (named as such
  // on the title page). Anything not_checked or incomplete makes the run incomplete; unresolved is no pass.
  bool passed() const;
  // "pass", "fail" (a check fails), "incomplete" (cases or required checks missing) or "unresolved".
  std::string outcome() const;
  // After any change to `verdicts`: summary.json's "verdicts", "passed", "outcome" and "missing_checks"
  // (each check not made or not resolved, its reason and how to supply it).
  void record_outcome();
};

// results: stored rows, in case order (Store::load). Aggregation reads them and solves nothing again:
// a modal group's design checks use its stored cases' peaks (eurocode::envelope_of_cases); only the
// static references (trains' and LM71's influence-line peaks) are computed here. Also the warnings on the
// model and the failed cases; with any failed case every verdict that would pass, fail or inform is
// "incomplete".
Summary summarise(const Prepared& prepared, const std::vector<Case>& cases, const std::vector<CaseResult>& results);

// JUnit XML: one test case per verdict (fail → <failure>, not checked or incomplete → <error>).
std::string junit_xml(const Campaign& campaign, const std::vector<eurocode::Verdict>& verdicts);

}  // namespace viaduct::campaigns
