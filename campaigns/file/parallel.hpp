#pragma once
// f(0), …, f(n − 1), independent of each other, on the OpenMP threads (issue 41: a study's runs parsed
// and its variants' models built side by side); when some throw, the exception of the lowest index is
// rethrown after all have finished, so the error named does not depend on the thread count.

#include <omp.h>

#include <exception>
#include <vector>

namespace viaduct::campaigns {

template <class F>
void each_in_parallel(int n, F&& f) {
  std::vector<std::exception_ptr> failed(static_cast<std::size_t>(n > 0 ? n : 0));
#pragma omp parallel for schedule(dynamic, 1)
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
