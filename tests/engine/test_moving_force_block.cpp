// Issue 20: moving-force passages with one model and time step advanced together
// (run_moving_force_passages) — different trains and speeds, so different lengths — come out bit for bit
// as each run alone, for Newmark γ = 0.505-style defaults, the textbook β = ¼, γ = ½ and Bossak.
#include <catch2/catch.hpp>
#include <cstring>

#include "model_file/model_json.hpp"  // set_bossak
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "test_helpers.hpp"

using namespace viaduct;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A train of n axles of `load` every `spacing` metres.
std::vector<Axle> train(int n, double spacing, double load) {
  std::vector<Axle> a;
  for (int i = 0; i < n; ++i) a.push_back({i * spacing, load});
  return a;
}

PassageInput input(int c, double beta, double gamma, TimeScheme family) {
  PassageInput in;
  in.axles = train(4 + 3 * c, 18.0 + 1.5 * c, 170e3 + 5e3 * c);
  in.speed_m_per_s = (160.0 + 35.0 * c) / 3.6;
  in.solver = {5e-4, beta, gamma, 0.0};
  if (family != TimeScheme::newmark) set_scheme(in.solver, family, 0.9);
  in.outputs.sections_m = {6.0, 12.0};
  in.outputs.rail_sections_m = {3.0};
  return in;
}

}  // namespace

TEST_CASE("Moving-force cases solved together equal each case solved alone, bit for bit", "[engine][passage][block]") {
  std::optional<TrackInput> track = track_preset("zhai2004");
  track->approach_m = track->after_m = 6.0;
  const StructureModel s = StructureModel::build(test::simply_supported(24.0, 3e10, 18000, 0.6, 0.01), track);
  for (const auto& [beta, gamma, family] :
       {std::tuple{0.2525, 0.505, TimeScheme::newmark}, std::tuple{0.25, 0.5, TimeScheme::newmark},
        std::tuple{0.25, 0.5, TimeScheme::bossak}, std::tuple{0.25, 0.5, TimeScheme::hht},
        std::tuple{0.25, 0.5, TimeScheme::generalised_alpha}}) {
    INFO("beta " << beta << " gamma " << gamma << " " << scheme_name(family));
    std::vector<PassageInput> in;
    for (int c = 0; c < 5; ++c) in.push_back(input(c, beta, gamma, family));
    const auto block = run_moving_force_passages(s, in, true);
    REQUIRE(block.size() == in.size());
    std::size_t longest = 0, shortest = 1u << 30;
    for (std::size_t c = 0; c < in.size(); ++c) {
      INFO("case " << c);
      REQUIRE(!block[c].error);
      const PassageResult alone = run_moving_force_passage(s, in[c], true);
      const PassageResult& b = block[c].result;
      longest = std::max(longest, static_cast<std::size_t>(b.steps));
      shortest = std::min(shortest, static_cast<std::size_t>(b.steps));
      REQUIRE(b.steps == alone.steps);
      REQUIRE(b.history.columns == alone.history.columns);
      REQUIRE(b.history.values.size() == alone.history.values.size());
      std::size_t differ = 0;
      for (std::size_t k = 0; k < b.history.values.size(); ++k)
        differ += !same_bits(b.history.values[k], alone.history.values[k]);
      CHECK(differ == 0);
      for (std::size_t k = 0; k < b.sections.size(); ++k) {
        CHECK(same_bits(b.sections[k].max_abs_acceleration_ms2, alone.sections[k].max_abs_acceleration_ms2));
        CHECK(same_bits(b.sections[k].max_abs_bending_moment_Nm, alone.sections[k].max_abs_bending_moment_Nm));
      }
      CHECK(same_bits(b.rail_sections[0].max_abs_displacement_m, alone.rail_sections[0].max_abs_displacement_m));
      CHECK(b.sections[1].max_abs_displacement_m > 1e-4);  // the trains did load the bridge
    }
    CHECK(longest > shortest + 100);  // cases of different lengths: the shorter ones left the block early
  }
}

TEST_CASE("A moving-force block refuses cases with different time steps", "[engine][passage][block]") {
  const StructureModel s = StructureModel::build(test::simply_supported(24.0, 3e10, 18000, 0.6, 0.01), std::nullopt);
  std::vector<PassageInput> in{input(0, 0.25, 0.5, TimeScheme::newmark), input(1, 0.25, 0.5, TimeScheme::newmark)};
  in[1].solver.dt_s *= 2;
  CHECK_THROWS_AS(run_moving_force_passages(s, in), std::invalid_argument);
}
