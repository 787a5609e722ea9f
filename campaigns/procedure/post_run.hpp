#pragma once
// The EN procedure's checks after the summary, in this order: the governing cases' convergence under dt/2
// and halved elements, the damping fit, the sections' coverage of the deck, the speed refinement near
// resonances (EN 1991-2 6.4.6.2), the HSLM set (Table 6.4) and damping above Table 6.6 without a source.
// Each may raise a verdict's value to what its rerun read (the verdict takes the largest), turn a pass
// into unresolved, incomplete or fail, and warn; each calls Summary::record_outcome after a change.

#include <map>
#include <string>
#include <vector>

#include "campaigns/procedure/summarise.hpp"

namespace viaduct::campaigns {

// governing: the verdicts' governing cases rerun with their histories (rerun_governing_cases,
// campaigns/procedure/guards.hpp). n_threads: for the speed refinement's reruns.
void post_run_checks(Summary& summary, const Prepared& prepared, const std::vector<Case>& cases,
                     const std::vector<CaseResult>& results, const std::map<std::string, CaseResult>& governing, int n_threads);

}  // namespace viaduct::campaigns
