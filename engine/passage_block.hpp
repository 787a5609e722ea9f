#pragma once
// What the two block drivers share (issue 20: k cases on one step matrix, engine/passage.cpp for moving
// forces, engine/coupled_passage.cpp for interaction): a list longer than a block run block after block,
// a passage's step count, and the block's interleaved structure vectors. Internal to the engine.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/newmark_recurrence.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/substitution_kernels.hpp"

namespace viaduct::detail {

// `run` on consecutive parts of at most LdltFactor::max_block inputs, in order; the outcomes in the
// inputs' order.
template <class Outcome, class Input, class Run>
std::vector<Outcome> in_blocks(const std::vector<Input>& inputs, Run run) {
  std::vector<Outcome> out(inputs.size());
  for (std::size_t at = 0; at < inputs.size(); at += LdltFactor::max_block) {
    const std::vector<Input> part(inputs.begin() + static_cast<long>(at),
                                  inputs.begin() + static_cast<long>(std::min(inputs.size(), at + LdltFactor::max_block)));
    std::vector<Outcome> r = run(part);
    std::move(r.begin(), r.end(), out.begin() + static_cast<long>(at));
  }
  return out;
}

// The steps of a passage of duration_s at dt_s, bounded before the cast (a step count beyond int
// returned all-zero peaks, issue 18).
inline int passage_steps(double duration_s, double dt_s) {
  const double steps = std::ceil(duration_s / dt_s - 1e-9);
  if (!(steps >= 1 && steps <= 2.0e8))
    throw std::invalid_argument("passage of " + std::to_string(duration_s) + " s at dt = " + std::to_string(dt_s) +
                                " s: " + std::to_string(steps) + " steps, expected 1 to 2e8");
  return static_cast<int>(steps);
}

// The structure's state (u, w₁, w₂) and loads of a block's k cases on n DOFs, n × k interleaved (entry
// p of case c at [p k + c]: engine/newmark.hpp).
struct BlockColumns {
  BlockColumns(int n, int k_cases)
      : k(k_cases), nk(static_cast<std::size_t>(n) * k_cases), U(nk, 0.0), W1(nk, 0.0), W2(nk, 0.0), F(nk, 0.0) {}
  int k;
  std::size_t nk;
  kernels::BlockVector U, W1, W2, F;

  NewmarkStateView column(int c, const NewmarkRecurrence* r) const { return {U.data() + c, W1.data() + c, W2.data() + c, r, k}; }
  // A case that leaves the block (ended or failed): its state zeroed, and zero it stays — arithmetic on
  // zeros, which the other columns never read.
  void zero_column(int c) {
    for (std::size_t at = static_cast<std::size_t>(c); at < nk; at += static_cast<std::size_t>(k)) U[at] = W1[at] = W2[at] = 0.0;
  }
};

}  // namespace viaduct::detail
