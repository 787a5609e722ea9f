#pragma once
// f(0), …, f(n − 1), independent of each other, on the run's threads (issue 41: a study's runs parsed and
// its variants' models built side by side); when some throw, the exception of the lowest index is rethrown
// after all have finished, so the error named does not depend on the thread count.

#include <omp.h>

#include <atomic>
#include <exception>
#include <vector>

namespace viaduct::campaigns {

// The threads each_in_parallel takes (0: OpenMP's default team, every core): the command's --threads, or an
// MPI rank's share of its node, set once by the command (apps/cmd_run.cpp, campaigns/run/mpi_runner.cpp).
// Process-wide, not omp_set_num_threads: that holds for the calling thread only, and a line's bridges are
// parsed and prepared on threads of their own too.
inline std::atomic<int>& parallel_threads() {
  static std::atomic<int> n{0};
  return n;
}

template <class F>
void each_in_parallel(int n, F&& f) {
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(n > 0 ? n : 0));
  const int threads = parallel_threads().load();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (int i = 0; i < n; ++i) {
    try {
      f(i);
    } catch (...) {
      failed[static_cast<std::size_t>(i)] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace viaduct::campaigns
