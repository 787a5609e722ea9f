// Issue 20: passages of one train at one speed advanced together (run_interaction_passages) come out bit
// for bit as each run alone — every recorded value, every extreme — for any block size, including a
// smooth rail among random ones, Newmark's textbook rule and Bossak's, and a case that fails mid-block.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "engine/coupled_passage.hpp"
#include "engine/divergence.hpp"
#include "model_file/model_json.hpp"  // set_bossak
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

StructureModel bridge_on_track() {
  std::optional<TrackInput> track = track_preset("zhai2004");
  track->approach_m = track->after_m = 8.0;
  return StructureModel::build(test::simply_supported(12.0, 1.722e10, 15575, 0.6, 0.01), track);
}
TrainModel three_ice2_vehicles() {
  TrainInput ti = train_preset("ICE2");
  ti.vehicles.resize(3);
  return TrainModel::build(ti);
}

// Rail c of a family: c = 0 smooth, else two waves whose amplitudes and phases depend on c.
IrregularityProfile rail(int c) {
  if (c == 0) return {};
  return IrregularityProfile::sample(
      [c](double x) {
        return 1e-4 * c * std::sin(2 * M_PI * x / (2.0 + 0.3 * c) + c) + 4e-4 * std::sin(2 * M_PI * x / 7.0 + 0.5 * c);
      },
      -80.0, 120.0, 0.05);
}

InteractionInput input(int c, bool bossak, bool textbook) {
  InteractionInput x;
  x.speed_m_per_s = 250 / 3.6;
  x.solver = {0.2 * 0.2 / x.speed_m_per_s, textbook ? 0.25 : 0.2525, textbook ? 0.5 : 0.505, 0.0};
  if (bossak) set_bossak(x.solver, 0.9);
  x.outputs.sections_m = {3.0, 6.0};
  x.outputs.vehicle_histories = {0, 1};
  x.outputs.wheel_histories = {0, 5};
  x.irregularity = rail(c);
  x.duration_s = 0.9;
  return x;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every number a passage reports, bit for bit.
void require_identical(const PassageResult& a, const PassageResult& b) {
  REQUIRE(a.history.columns == b.history.columns);
  REQUIRE(a.history.values.size() == b.history.values.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.history.values.size(); ++k) differ += !same_bits(a.history.values[k], b.history.values[k]);
  CHECK(differ == 0);
  REQUIRE(a.sections.size() == b.sections.size());
  for (std::size_t s = 0; s < a.sections.size(); ++s) {
    CHECK(same_bits(a.sections[s].max_abs_acceleration_ms2, b.sections[s].max_abs_acceleration_ms2));
    CHECK(same_bits(a.sections[s].max_abs_displacement_m, b.sections[s].max_abs_displacement_m));
    CHECK(same_bits(a.sections[s].max_abs_bending_moment_Nm, b.sections[s].max_abs_bending_moment_Nm));
  }
  REQUIRE(a.vehicles.size() == b.vehicles.size());
  for (std::size_t k = 0; k < a.vehicles.size(); ++k) {
    CHECK(same_bits(a.vehicles[k].max_abs_body_acceleration_ms2, b.vehicles[k].max_abs_body_acceleration_ms2));
    CHECK(same_bits(a.vehicles[k].min_contact_force_N, b.vehicles[k].min_contact_force_N));
    CHECK(same_bits(a.vehicles[k].max_contact_force_N, b.vehicles[k].max_contact_force_N));
  }
  for (std::size_t j = 0; j < a.wheels.size(); ++j) {
    CHECK(same_bits(a.wheels[j].min_contact_force_N, b.wheels[j].min_contact_force_N));
    CHECK(same_bits(a.wheels[j].max_contact_force_N, b.wheels[j].max_contact_force_N));
  }
  CHECK(same_bits(a.energy.input_J, b.energy.input_J));
  CHECK(same_bits(a.energy.max_created_J, b.energy.max_created_J));
}

}  // namespace

TEST_CASE("Cases solved together in a block equal each case solved alone, bit for bit", "[engine][interaction][block]") {
  const StructureModel s = bridge_on_track();
  const TrainModel t = three_ice2_vehicles();
  for (const auto& [bossak, textbook, name] :
       {std::tuple{false, false, "Newmark gamma 0.505"}, std::tuple{false, true, "Newmark beta 1/4, gamma 1/2"},
        std::tuple{true, false, "Bossak rho_inf 0.9"}}) {
    INFO(name);
    std::vector<PassageResult> alone;
    for (int c = 0; c < 5; ++c) alone.push_back(run_interaction_passage(s, t, input(c, bossak, textbook), true));
    // The rails do differ: the responses are not all the same.
    CHECK(!same_bits(alone[0].sections[1].max_abs_acceleration_ms2, alone[3].sections[1].max_abs_acceleration_ms2));
    for (const int k : {2, 5}) {
      INFO("block of " << k);
      std::vector<InteractionInput> in;
      for (int c = 0; c < k; ++c) in.push_back(input(c, bossak, textbook));
      const auto block = run_interaction_passages(s, t, in, true);
      REQUIRE(block.size() == static_cast<std::size_t>(k));
      for (int c = 0; c < k; ++c) {
        INFO("case " << c);
        REQUIRE(!block[c].error);
        require_identical(block[c].result, alone[c]);
      }
    }
  }
}

TEST_CASE("A case that fails in a block leaves it and the others finish as if alone", "[engine][interaction][block]") {
  const StructureModel s = bridge_on_track();
  const TrainModel t = three_ice2_vehicles();
  std::vector<InteractionInput> in;
  for (int c = 0; c < 3; ++c) in.push_back(input(c, false, false));
  // Case 1 diverges half-way (its observer says so, as the engine's guards would).
  in[1].observer = [](double time, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                      const Eigen::VectorXd&) {
    if (time > 0.45) throw DivergenceError("test: diverged", time);
  };
  const auto block = run_interaction_passages(s, t, in, true);
  REQUIRE(block[1].error);
  CHECK_THROWS_AS(std::rethrow_exception(block[1].error), DivergenceError);
  for (int c : {0, 2}) {
    INFO("case " << c);
    REQUIRE(!block[c].error);
    require_identical(block[c].result, run_interaction_passage(s, t, input(c, false, false), true));
  }
}

TEST_CASE("A block refuses cases that do not share the step matrix", "[engine][interaction][block]") {
  const StructureModel s = bridge_on_track();
  const TrainModel t = three_ice2_vehicles();
  std::vector<InteractionInput> in{input(0, false, false), input(1, false, false)};
  in[1].speed_m_per_s *= 1.01;
  CHECK_THROWS_AS(run_interaction_passages(s, t, in), std::invalid_argument);
  in[1] = input(1, false, false);
  in[1].solver.dt_s *= 0.5;
  CHECK_THROWS_AS(run_interaction_passages(s, t, in), std::invalid_argument);
}
