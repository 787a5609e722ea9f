#include "psd/quality.hpp"

#include <cmath>
#include <cstdio>

#include "psd/errors.hpp"

namespace viaduct::psd {

double quality_class_sigma_m(const std::string& cls, double speed_kmh) {
  if (cls != "A" && cls != "B" && cls != "C" && cls != "D" && cls != "E")
    throw InvalidInput("quality/en13848_class", "\"" + cls + "\": expected one of \"A\", \"B\", \"C\", \"D\", \"E\"");
  if (!(std::isfinite(speed_kmh) && speed_kmh > 0.0))
    throw InvalidInput("quality/speed_kmh", message_number(speed_kmh) + ": must be > 0 km/h");
  // Seed paper (Cantero, Arvidsson, OBrien & Karoumi 2016, §4.2): EN 13848-6 class A at
  // 230–300 km/h corresponds to σ = 0.4 mm of longitudinal level in D1.
  if (cls == "A" && speed_kmh > 230.0 && speed_kmh <= 300.0) return 0.4e-3;
  throw InvalidInput("quality", "EN 13848-6 class " + cls + " at " + message_number(speed_kmh) +
                                    " km/h is not tabulated (the only sourced value is class A at 230-300 km/h"
                                    " = 0.4 mm in D1, seed paper §4.2; EN 13848-6 Table 1 was not available):"
                                    " give \"sigma_mm\" instead");
}

}  // namespace viaduct::psd
