#include "verification/case.hpp"

#include <algorithm>
#include <cmath>

namespace viaduct::verification {

const char* to_string(Criterion c) {
  switch (c) {
    case Criterion::relative: return "relative";
    case Criterion::absolute: return "absolute";
    case Criterion::at_least: return "at_least";
    case Criterion::at_most: return "at_most";
  }
  return "?";
}

void evaluate(Check& c) {
  switch (c.criterion) {
    case Criterion::relative: c.error = std::abs(c.computed - c.expected) / std::abs(c.expected); break;
    case Criterion::absolute: c.error = std::abs(c.computed - c.expected); break;
    case Criterion::at_least: c.error = std::max(0.0, c.expected - c.computed); break;
    case Criterion::at_most: c.error = std::max(0.0, c.computed - c.expected); break;
  }
  // NaN compares false: a non-finite value never passes.
  c.passed = std::isfinite(c.computed) && std::isfinite(c.error) && c.error <= c.tolerance;
}

Check& add_check(CaseResult& r, std::string quantity, double computed, double expected, double tolerance, Criterion criterion) {
  Check c{std::move(quantity), computed, expected, tolerance, criterion};
  evaluate(c);
  r.checks.push_back(c);
  return r.checks.back();
}

void finish(CaseResult& r) {
  r.passed = !r.checks.empty() && r.failure.empty();
  const Check* head = nullptr;
  double worst = -1.0;
  for (const Check& c : r.checks) {
    r.passed = r.passed && c.passed;
    const double ratio = !std::isfinite(c.error) ? 1e300 : c.tolerance > 0 ? c.error / c.tolerance : (c.error > 0 ? 1e300 : 0.0);
    if (ratio > worst) worst = ratio, head = &c;
  }
  if (head) {
    r.quantity = head->quantity;
    r.computed = head->computed;
    r.expected = head->expected;
    r.error = head->error;
    r.tolerance = head->tolerance;
    r.criterion = head->criterion;
  }
}

}  // namespace viaduct::verification
