#include "psd/defects.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "psd/errors.hpp"
#include "psd/spectrum.hpp"

namespace viaduct::psd {

namespace {
double sign(const Defect& d) { return d.shape == DefectShape::dip ? -1.0 : 1.0; }
bool inside(const Defect& d, double x) { return std::abs(x - d.centre_m) <= 0.5 * d.length_m; }
}  // namespace

double defect_z(const Defect& d, double x) {
  if (!inside(d, x)) return 0.0;
  return sign(d) * 0.5 * d.depth_m * (1.0 + std::cos(two_pi * (x - d.centre_m) / d.length_m));
}
double defect_dz_dx(const Defect& d, double x) {
  if (!inside(d, x)) return 0.0;
  const double k = two_pi / d.length_m;
  return -sign(d) * 0.5 * d.depth_m * k * std::sin(k * (x - d.centre_m));
}
double defect_d2z_dx2(const Defect& d, double x) {
  if (!inside(d, x)) return 0.0;
  const double k = two_pi / d.length_m;
  return -sign(d) * 0.5 * d.depth_m * k * k * std::cos(k * (x - d.centre_m));
}

void add_defects(const std::vector<Defect>& defects, Profile& p) {
  const double L = static_cast<double>(p.z_m.size() - 1) * p.dx_m;
  for (std::size_t i = 0; i < defects.size(); ++i) {
    const Defect& d = defects[i];
    const std::string f = "defects/" + std::to_string(i);
    if (!(std::isfinite(d.depth_m) && d.depth_m > 0.0))
      throw InvalidInput(f + "/depth_mm", message_number(d.depth_m * 1e3) + ": must be > 0 mm");
    if (!(std::isfinite(d.length_m) && d.length_m >= min_samples_per_wavelength * p.dx_m))
      throw InvalidInput(f + "/length_m",
                         message_number(d.length_m) + ": must be >= " + message_number(min_samples_per_wavelength) +
                             " * dx_m = " + message_number(min_samples_per_wavelength * p.dx_m) + " m (sampling rule)");
    if (!(std::isfinite(d.centre_m) && d.centre_m - 0.5 * d.length_m >= 0.0 && d.centre_m + 0.5 * d.length_m <= L))
      throw InvalidInput(f + "/x_m", message_number(d.centre_m) +
                                         ": defect [x - length/2, x + length/2]"
                                         " must lie inside [0, " +
                                         message_number(L) + "] m");
  }
  const bool der = !p.dz_dx.empty();
  for (const auto& d : defects)
    for (std::size_t j = 0; j < p.z_m.size(); ++j) {
      const double x = static_cast<double>(j) * p.dx_m;
      if (!inside(d, x)) continue;
      p.z_m[j] += defect_z(d, x);
      if (der) {
        p.dz_dx[j] += defect_dz_dx(d, x);
        p.d2z_dx2_per_m[j] += defect_d2z_dx2(d, x);
      }
    }
}

}  // namespace viaduct::psd
