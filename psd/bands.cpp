#include "psd/bands.hpp"

#include <algorithm>
#include <cmath>

#include "psd/errors.hpp"

namespace viaduct::psd {

// EN 13848-1/-5 wavelength ranges for longitudinal level (fact sheet §3.1 [M]).
Band band_D1() { return {3.0, 25.0, "D1"}; }
Band band_D2() { return {25.0, 70.0, "D2"}; }
Band band_D3() { return {70.0, 150.0, "D3"}; }

Band band_by_name(const std::string& name, const std::string& field) {
  if (name == "D1") return band_D1();
  if (name == "D2") return band_D2();
  if (name == "D3") return band_D3();
  throw InvalidInput(field, "\"" + name + "\": expected one of \"D1\", \"D2\", \"D3\"");
}

Band user_band(double lmin, double lmax, const std::string& field) {
  if (!(std::isfinite(lmin) && std::isfinite(lmax) && lmin > 0.0 && lmax > lmin))
    throw InvalidInput(field, "[" + std::to_string(lmin) + ", " + std::to_string(lmax) +
                                  "]: expected [lambda_min_m, lambda_max_m] with 0 < min < max");
  return {lmin, lmax, "user"};
}

std::vector<Band> nested_bands(int depth) {
  std::vector<Band> all = {band_D1(), band_D2(), band_D3()};
  if (depth < 1 || depth > 3) throw InvalidInput("bands", "nesting depth " + std::to_string(depth) + ": expected 1, 2 or 3");
  return {all.begin(), all.begin() + depth};
}

void validate_band_set(const std::vector<Band>& bands, const std::string& field) {
  if (bands.empty()) throw InvalidInput(field, "empty band set: give at least one band");
  for (std::size_t i = 0; i < bands.size(); ++i) {
    user_band(bands[i].lambda_min_m, bands[i].lambda_max_m, field + "/" + std::to_string(i));
    for (std::size_t j = 0; j < i; ++j) {
      const bool overlap = n_lo(bands[i]) < n_hi(bands[j]) && n_lo(bands[j]) < n_hi(bands[i]);
      if (overlap)
        throw InvalidInput(field + "/" + std::to_string(i), "band " + bands[i].name + " overlaps band " + std::to_string(j) +
                                                                " (" + bands[j].name + "): bands of a set must be disjoint");
    }
  }
}

double shortest_wavelength_m(const std::vector<Band>& bands) {
  double v = bands.at(0).lambda_min_m;
  for (const auto& b : bands) v = std::min(v, b.lambda_min_m);
  return v;
}
double longest_wavelength_m(const std::vector<Band>& bands) {
  double v = bands.at(0).lambda_max_m;
  for (const auto& b : bands) v = std::max(v, b.lambda_max_m);
  return v;
}

}  // namespace viaduct::psd
