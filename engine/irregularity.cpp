#include "engine/irregularity.hpp"

#include <cmath>
#include <stdexcept>

namespace viaduct {

IrregularityProfile::IrregularityProfile(double x0_m, double dx_m, std::vector<double> z_m)
    : x0_(x0_m), dx_(dx_m), z_(std::move(z_m)) {
  if (!(dx_ > 0)) throw std::invalid_argument("irregularity: sample spacing must be > 0");
  const int n = static_cast<int>(z_.size());
  if (n < 4) throw std::invalid_argument("irregularity: at least 4 samples are needed");
  for (double z : z_)
    if (!std::isfinite(z)) throw std::invalid_argument("irregularity: samples must be finite");
  // Natural cubic spline on a uniform grid: m[i−1] + 4m[i] + m[i+1] = 6(z[i+1] − 2z[i] + z[i−1])/dx²,
  // m[0] = m[n−1] = 0 (Thomas algorithm).
  m_.assign(n, 0.0);
  std::vector<double> c(n, 0.0), d(n, 0.0);
  for (int i = 1; i < n - 1; ++i) {
    const double rhs = 6.0 * (z_[i + 1] - 2 * z_[i] + z_[i - 1]) / (dx_ * dx_);
    const double denom = 4.0 - (i > 1 ? c[i - 1] : 0.0);
    c[i] = 1.0 / denom;
    d[i] = (rhs - (i > 1 ? d[i - 1] : 0.0)) / denom;
  }
  for (int i = n - 2; i >= 1; --i) m_[i] = d[i] - c[i] * m_[i + 1];
}

ProfileValue IrregularityProfile::at(double x) const {
  if (z_.empty()) return {};
  const double u = (x - x0_) / dx_;
  const int n = static_cast<int>(z_.size());
  if (u < 0.0 || u > n - 1) return {};
  int i = std::min(static_cast<int>(u), n - 2);
  const double t = u - i, h = dx_;
  const double a = 1 - t, b = t;
  ProfileValue v;
  v.z = a * z_[i] + b * z_[i + 1] + ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * h * h / 6.0;
  v.dz = (z_[i + 1] - z_[i]) / h + (-(3 * a * a - 1) * m_[i] + (3 * b * b - 1) * m_[i + 1]) * h / 6.0;
  v.ddz = a * m_[i] + b * m_[i + 1];
  return v;
}

}  // namespace viaduct
