#include "engine/irregularity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace viaduct {

IrregularityProfile::IrregularityProfile(double x0_m, double dx_m, std::vector<double> z_m)
    : x0_(x0_m), dx_(dx_m), n_(static_cast<int>(z_m.size())) {
  if (!(dx_ > 0)) throw std::invalid_argument("irregularity: sample spacing must be > 0");
  const int n = n_;
  if (n < 4) throw std::invalid_argument("irregularity: at least 4 samples are needed");
  for (double z : z_m)
    if (!std::isfinite(z)) throw std::invalid_argument("irregularity: samples must be finite");
  // Natural cubic spline on a uniform grid: m[i−1] + 4m[i] + m[i+1] = 6(z[i+1] − 2z[i] + z[i−1])/dx²,
  // m[0] = m[n−1] = 0 (Thomas algorithm).
  const std::vector<double>& z = z_m;
  std::vector<double> m(n, 0.0), c(n, 0.0), d(n, 0.0);
  for (int i = 1; i < n - 1; ++i) {
    const double rhs = 6.0 * (z[i + 1] - 2 * z[i] + z[i - 1]) / (dx_ * dx_);
    const double denom = 4.0 - (i > 1 ? c[i - 1] : 0.0);
    c[i] = 1.0 / denom;
    d[i] = (rhs - (i > 1 ? d[i - 1] : 0.0)) / denom;
  }
  for (int i = n - 2; i >= 1; --i) m[i] = d[i] - c[i] * m[i + 1];
  zm_.resize(2 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) zm_[2 * i] = z[i], zm_[2 * i + 1] = m[i];
}

ProfileValue IrregularityProfile::at(double x) const {
  if (zm_.empty()) return {};
  const double u = (x - x0_) / dx_;
  const int n = n_;
  if (u < 0.0 || u > n - 1) return {};
  int i = std::min(static_cast<int>(u), n - 2);
  const double t = u - i, h = dx_;
  const double a = 1 - t, b = t;
  const double* q = zm_.data() + 2 * static_cast<std::size_t>(i);  // z_i, m_i, z_i+1, m_i+1
  const double z0 = q[0], m0 = q[1], z1 = q[2], m1 = q[3];
  ProfileValue v;
  v.z = a * z0 + b * z1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
  v.dz = (z1 - z0) / h + (-(3 * a * a - 1) * m0 + (3 * b * b - 1) * m1) * h / 6.0;
  v.ddz = a * m0 + b * m1;
  return v;
}

}  // namespace viaduct
