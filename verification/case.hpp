#pragma once
// One verification case and its result: what is checked, against which independent reference (with its
// source), the computed and the expected value, the error, the tolerance and the verdict. Plain data; the
// suite (suite.hpp) runs the cases and verification/report.hpp writes them out.

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace viaduct::verification {

inline constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// How the error is measured and compared with the tolerance.
enum class Criterion {
  relative,  // error = |computed − expected| / |expected|,  pass when error ≤ tolerance
  absolute,  // error = |computed − expected|,                pass when error ≤ tolerance
  at_least,  // a bound: error = max(0, expected − computed), pass when error ≤ tolerance
  at_most,   // a bound: error = max(0, computed − expected), pass when error ≤ tolerance
};
const char* to_string(Criterion c);

// A line of a plot: computed curves are drawn solid, reference curves dashed (and listed second).
struct Curve {
  Curve() = default;
  explicit Curve(std::string label_, bool reference_ = false, bool markers_ = false)
      : label(std::move(label_)), reference(reference_), markers(markers_) {}
  std::string label;
  std::vector<double> x, y;
  bool reference = false;
  bool markers = false;
  bool scatter = false;  // points only, no line
};

struct Plot {
  Plot() = default;
  Plot(std::string title_, std::string xlabel_, std::string ylabel_)
      : title(std::move(title_)), xlabel(std::move(xlabel_)), ylabel(std::move(ylabel_)) {}
  std::string title, xlabel, ylabel;
  std::vector<Curve> curves;
  std::vector<double> vlines;  // e.g. the expected resonance or maximum
  std::string xscale = "linear", yscale = "linear";
};

// A sub-check of a case (one frequency of a list, one train of an envelope, ...).
struct Check {
  std::string quantity;  // with its unit
  double computed = not_a_number;
  double expected = not_a_number;
  double tolerance = not_a_number;
  Criterion criterion = Criterion::relative;
  double error = not_a_number;  // filled by evaluate()
  bool passed = false;          // filled by evaluate()
};

struct CaseResult {
  std::string id, title, group;
  std::string purpose;    // what physics the case asserts
  std::string reference;  // what the computed value is compared with
  std::string source;     // where the reference comes from
  // The headline check (the first of `checks` unless a case sets its own); every check must pass.
  std::string quantity;
  double computed = not_a_number, expected = not_a_number, error = not_a_number, tolerance = not_a_number;
  Criterion criterion = Criterion::relative;
  bool passed = false;
  std::vector<Check> checks;
  std::vector<Plot> plots;
  std::string note;     // caveats (e.g. a reference that is not the published value)
  std::string failure;  // an exception's message, when the case could not run
  double wall_time_s = 0.0;
  bool slow = false;
};

// Error and verdict of one check.
void evaluate(Check& c);
// Adds a check and evaluates it; returns it.
Check& add_check(CaseResult& r, std::string quantity, double computed, double expected, double tolerance,
                 Criterion criterion = Criterion::relative);
// Sets the headline from the check with the largest error/tolerance ratio and the verdict from all
// checks (a case without checks, or with a non-finite value, fails).
void finish(CaseResult& r);

struct VerificationCase {
  std::string id, title, group;
  bool slow = false;  // excluded from the default `viaduct verify` run and from the default ctest run
  std::function<CaseResult()> run;
};

}  // namespace viaduct::verification
