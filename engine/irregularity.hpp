#pragma once
// A vertical rail irregularity r(x) with r' and r'' for the coupling terms of a wheel running over it
// (seed §2.5). Samples on a uniform grid are interpolated by a natural cubic spline, so r, r' and r'' all
// come from the same smooth interpolant (r'' is piecewise linear, never a noisy finite difference).
// Outside the sampled range the rail is smooth (r = 0). Positive r raises the wheel.

#include <string>
#include <vector>

namespace viaduct {

struct ProfileValue {
  double z = 0.0, dz = 0.0, ddz = 0.0;  // m, m/m, 1/m
};

class IrregularityProfile {
 public:
  IrregularityProfile() = default;  // smooth track
  // Throws std::invalid_argument for fewer than 4 samples or a non-positive spacing.
  IrregularityProfile(double x0_m, double dx_m, std::vector<double> z_m);
  // Samples f on [x0, x1] at dx (tests and analytic profiles).
  template <class F>
  static IrregularityProfile sample(F f, double x0, double x1, double dx) {
    std::vector<double> z;
    const int n = static_cast<int>((x1 - x0) / dx + 0.5) + 1;
    for (int i = 0; i < n; ++i) z.push_back(f(x0 + i * dx));
    return IrregularityProfile(x0, dx, std::move(z));
  }
  // (CSV files are read above the engine: model_file/model_json.hpp read_irregularity_csv.)

  bool smooth() const { return n_ == 0; }
  // The sampled range [x_begin, x_end]; both 0 for a smooth rail.
  double x_begin() const { return n_ == 0 ? 0.0 : x0_; }
  double x_end() const { return n_ == 0 ? 0.0 : x0_ + dx_ * static_cast<double>(n_ - 1); }
  ProfileValue at(double x_m) const;

 private:
  double x0_ = 0.0, dx_ = 1.0;
  int n_ = 0;               // samples
  std::vector<double> zm_;  // sample i and its spline second derivative at 2i, 2i + 1: one cache line per lookup
};

}  // namespace viaduct
