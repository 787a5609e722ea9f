#pragma once
// What `viaduct run` prints when a run has finished: one line for the run, one per verdict (status, value,
// limit, governing train and speed, or why a check was not made), the uncertain runs' estimates and the
// outcome with each required check not made and how to make it.

#include <cstddef>
#include <vector>

#include "campaigns/file/expansion.hpp"
#include "campaigns/procedure/summarise.hpp"

namespace viaduct::campaigns {

void print_run_result(const Campaign& campaign, const std::vector<Case>& cases, const Summary& summary, double wall,
                      int n_threads, std::size_t n_run);

}  // namespace viaduct::campaigns
