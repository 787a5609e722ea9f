// EN 13848 bands, band sets and the EN 13848-6 quality-class lookup (issue 4).
#include <catch2/catch.hpp>

#include <string>

#include "psd/bands.hpp"
#include "psd/errors.hpp"
#include "psd/quality.hpp"

using namespace viaduct::psd;

TEST_CASE("EN 13848 bands are half-open in wavelength: 3 m < lambda <= 25 m for D1", "[psd][bands]") {
  const Band d1 = band_D1(), d2 = band_D2(), d3 = band_D3();
  CHECK(contains(d1, 1.0 / 25.0));  // λ = 25 m is D1
  CHECK_FALSE(contains(d2, 1.0 / 25.0));
  CHECK_FALSE(contains(d1, 1.0 / 3.0));  // λ = 3 m is not
  CHECK(contains(d2, 1.0 / 70.0));
  CHECK(contains(d3, 1.0 / 150.0));
  CHECK_FALSE(contains(d3, 1.0 / 151.0));
  CHECK_NOTHROW(validate_band_set(nested_bands(3)));
  CHECK(nested_bands(2).size() == 2);
  CHECK(longest_wavelength_m(nested_bands(3)) == 150.0);
  CHECK(shortest_wavelength_m(nested_bands(3)) == 3.0);
}

TEST_CASE("Overlapping or malformed bands are rejected with the offending index", "[psd][bands]") {
  try {
    validate_band_set({band_D1(), user_band(20.0, 40.0)});
    FAIL("overlap accepted");
  } catch (const InvalidInput& e) {
    CHECK(e.field == "bands/1");
  }
  CHECK_THROWS_AS(user_band(25.0, 3.0), InvalidInput);
  CHECK_THROWS_AS(user_band(0.0, 3.0), InvalidInput);
  CHECK_THROWS_AS(band_by_name("D4"), InvalidInput);
  CHECK_THROWS_AS(validate_band_set({}), InvalidInput);
}

TEST_CASE("EN 13848-6 class A at 230-300 km/h gives 0.4 mm, other classes ask for sigma_mm", "[psd][quality]") {
  CHECK(quality_class_sigma_m("A", 250.0) == Approx(0.4e-3));  // seed paper §4.2
  CHECK(quality_class_sigma_m("A", 300.0) == Approx(0.4e-3));
  for (auto [cls, v] : {std::pair<std::string, double>{"A", 230.0}, {"A", 160.0}, {"B", 250.0}, {"E", 100.0}}) {
    INFO(cls << " at " << v);
    try {
      quality_class_sigma_m(cls, v);
      FAIL("untabulated class accepted");
    } catch (const InvalidInput& e) {
      CHECK(std::string(e.what()).find("sigma_mm") != std::string::npos);
    }
  }
  CHECK_THROWS_AS(quality_class_sigma_m("F", 250.0), InvalidInput);
}
