// Train models against their sources: fact sheet §1.2 (HSLM-A derived table, [C] from the [V2] rule) and
// §4.1 (IAPF Annex C.2 axle lists [V]).
#include <catch2/catch.hpp>

#include "engine/train_model.hpp"
#include "engine/vehicle.hpp"

#include <cmath>

#include "eurocode/trains.hpp"

using namespace viaduct::eurocode;

TEST_CASE("HSLM-A trains have 2N+14 axles, all P, and the tabulated length and load", "[eurocode][trains]") {
  // Fact sheet §1.2 derived table: axles, first→last axle [m], Σ axle loads [kN].
  struct Row {
    int axles;
    double length_m;
    double total_kN;
  };
  const Row expected[10] = {{50, 397.525, 8500}, {48, 398.525, 9600}, {46, 397.525, 8280}, {44, 394.525, 8360},
                            {42, 389.525, 7140}, {40, 382.525, 7200}, {40, 397.525, 7600}, {38, 387.525, 7220},
                            {36, 375.525, 7560}, {36, 388.525, 7560}};
  for (int i = 1; i <= 10; ++i) {
    INFO("HSLM-A" << i);
    const HslmAParameters& p = hslm_a_parameters(i);
    const auto axles = hslm_a_axles(i);
    CHECK(static_cast<int>(axles.size()) == 2 * p.n_coaches + 14);
    CHECK(static_cast<int>(axles.size()) == expected[i - 1].axles);
    CHECK(train_length_m(axles) == Approx(expected[i - 1].length_m).margin(1e-9));
    CHECK(train_total_load_N(axles) == Approx(expected[i - 1].total_kN * 1e3));
    for (const auto& a : axles) CHECK(a.load_N == p.axle_load_N);
    for (std::size_t k = 1; k < axles.size(); ++k) CHECK(axles[k].offset_m > axles[k - 1].offset_m);
    // The rear half mirrors the front half.
    const double Lt = axles.back().offset_m;
    for (std::size_t k = 0; k < axles.size(); ++k)
      CHECK(axles[k].offset_m + axles[axles.size() - 1 - k].offset_m == Approx(Lt).margin(1e-9));
  }
}

TEST_CASE("HSLM-A1 reproduces the worked axle positions of the fact sheet", "[eurocode][trains]") {
  const auto a = hslm_a_axles(1);
  const double front[] = {0, 3, 14, 17, 20.525, 22.525, 35.7625, 37.7625, 53.7625, 55.7625, 71.7625, 73.7625};
  for (int k = 0; k < 12; ++k) CHECK(a[k].offset_m == Approx(front[k]).margin(1e-9));
  const double rear[] = {359.7625, 361.7625, 375.0, 377.0, 380.525, 383.525, 394.525, 397.525};
  for (int k = 0; k < 8; ++k) CHECK(a[a.size() - 8 + k].offset_m == Approx(rear[k]).margin(1e-9));
  CHECK(hslm_a_parameters(1).axle_load_N == 170e3);
  CHECK(hslm_a_parameters(10).coach_length_m == 27.0);
}

TEST_CASE("HSLM-A rejects bad parameters and indices", "[eurocode][trains]") {
  CHECK_THROWS_AS(hslm_a_parameters(0), std::out_of_range);
  CHECK_THROWS_AS(hslm_a_parameters(11), std::out_of_range);
  HslmAParameters p = hslm_a_parameters(1);
  p.n_coaches = 0;
  CHECK_THROWS_AS(hslm_a_axles(p), std::invalid_argument);
  p = hslm_a_parameters(1);
  p.bogie_axle_spacing_m = 12.0;
  CHECK_THROWS_AS(hslm_a_axles(p), std::invalid_argument);
}

TEST_CASE("HSLM-B is N forces of 170 kN at spacing d, and needs explicit N and d", "[eurocode][trains]") {
  const auto b = hslm_b_axles(12, 3.0);
  REQUIRE(b.size() == 12);
  CHECK(train_length_m(b) == Approx(33.0));
  CHECK(train_total_load_N(b) == Approx(12 * 170e3));
  CHECK_THROWS_AS(hslm_b_axles(0, 3.0), std::invalid_argument);
  CHECK_THROWS_AS(hslm_b_axles(10, 0.0), std::invalid_argument);
}

TEST_CASE("Table 6.4 picks HSLM-B below 7 m simple spans and HSLM-A otherwise", "[eurocode][trains]") {
  CHECK(hslm_application(StructureConfiguration::simply_supported, 6.9).use_hslm_b);
  CHECK_FALSE(hslm_application(StructureConfiguration::simply_supported, 6.9).use_hslm_a);
  CHECK(hslm_application(StructureConfiguration::simply_supported, 7.0).use_hslm_a);
  CHECK(hslm_application(StructureConfiguration::continuous_or_complex, 5.0).use_hslm_a);
  CHECK_FALSE(hslm_application(StructureConfiguration::continuous_or_complex, 5.0).use_hslm_b);
}

TEST_CASE("ICE 2 has 56 axles and the load of IAPF Annex C.2", "[eurocode][trains]") {
  const TrainDefinition t = ice2();
  REQUIRE(t.axles.size() == 56);
  // 2 power cars × 4 × 195 kN + 12 coaches × 4 × 112 kN = 1560 + 5376 kN.
  CHECK(train_total_load_N(t.axles) == Approx(6936e3));
  CHECK(train_length_m(t.axles) == Approx(350.52).margin(1e-9));
  CHECK(t.axles[4].offset_m == Approx(19.31));
  CHECK(t.axles[7].offset_m == Approx(40.81));
  CHECK(t.axles[8].offset_m == Approx(45.71));
  CHECK(t.axles[51].offset_m == Approx(331.21));
  CHECK(t.axles[52].offset_m == Approx(336.06));
  // The multibody ICE 2 of the engine runs on the same axles: its geometry reproduces this list.
  CHECK(t.multibody == MultibodyModel::available);
  const viaduct::TrainModel mb = viaduct::TrainModel::build(viaduct::train_preset("ICE2"));
  REQUIRE(mb.wheels().size() == t.axles.size());
  for (std::size_t j = 0; j < t.axles.size(); ++j) CHECK(mb.wheels()[j].offset_m == Approx(t.axles[j].offset_m).margin(1e-9));
}

TEST_CASE("Talgo AV has 40 axles of 170 kN as listed in IAPF Annex C.2", "[eurocode][trains]") {
  const TrainDefinition t = talgo_av();
  REQUIRE(t.axles.size() == 40);
  CHECK(train_total_load_N(t.axles) == Approx(40 * 170e3));
  CHECK(train_length_m(t.axles) == Approx(356.05).margin(1e-9));
  CHECK(t.axles[14].offset_m == Approx(146.36));  // end of rake 1's 13.14 m run
  CHECK(t.axles[15].offset_m == Approx(155.33));
  CHECK(t.axles[34].offset_m == Approx(327.96));
  for (std::size_t k = 1; k < t.axles.size(); ++k) CHECK(t.axles[k].offset_m > t.axles[k - 1].offset_m);
}

TEST_CASE("The train library lists HSLM-A1..A10, ICE2 and Talgo, and names the missing trains", "[eurocode][trains]") {
  const auto lib = train_library();
  REQUIRE(lib.size() == 12);
  CHECK(lib.front().name == "HSLM-A1");
  CHECK(lib[9].name == "HSLM-A10");
  for (const auto& t : lib) CHECK_FALSE(t.source.empty());
  REQUIRE(find_train("ICE2"));
  CHECK(find_train("ICE2")->axles.size() == 56);
  CHECK_FALSE(find_train("Eurostar"));
  const auto missing = unavailable_trains();
  CHECK(missing.size() == 5);
  for (const auto& m : missing) CHECK_FALSE(m.reason.empty());
}
