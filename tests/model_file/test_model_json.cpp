// MODEL.json parsing: bad input is refused with the JSON pointer of the fault and what was expected.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "input/json_input.hpp"
#include "engine/model_checks.hpp"
#include "model_file/model_json.hpp"
#include "engine/train_model.hpp"

using namespace viaduct;
using nlohmann::json;

namespace {
json valid_model() {
  return json::parse(R"({
    "bridge": {"spans_m": [20], "EI_Nm2": 8e10, "mass_kg_per_m": 14000, "damping_ratio": 0.01, "element_m": 0.5},
    "track": null,
    "axles": [{"offset_m": 0, "load_N": 2e5}, {"offset_m": 3, "load_N": 2e5}],
    "speed_kmh": 250
  })");
}

std::string pointer_of_error(const json& j) {
  try {
    (void)parse_model(j);
  } catch (const InputError& e) {
    return e.pointer();
  }
  return "(accepted)";
}
}  // namespace

TEST_CASE("A valid model parses with SI conversions and defaults", "[engine][input]") {
  const PassageInput p = parse_model(valid_model());
  CHECK(p.speed_m_per_s == Approx(250 / 3.6));
  CHECK(p.bridge.EI_Nm2 == std::vector<double>{8e10});
  CHECK_FALSE(p.track.has_value());
  REQUIRE(p.outputs.sections_m.size() == 1);
  CHECK(p.outputs.sections_m[0] == Approx(10.0));  // default: mid-span
  CHECK(p.solver.newmark_beta == 0.25);
}

TEST_CASE("Bad MODEL.json input names the JSON pointer of the fault", "[engine][input]") {
  auto with = [](const std::string& ptr, json value) {
    json j = valid_model();
    j[json::json_pointer(ptr)] = std::move(value);
    return j;
  };
  json missing = valid_model();
  missing["bridge"].erase("EI_Nm2");
  CHECK(pointer_of_error(missing) == "/bridge/EI_Nm2");
  CHECK(pointer_of_error(with("/bridge/EI_Nm2", -1.0)) == "/bridge/EI_Nm2");
  CHECK(pointer_of_error(with("/bridge/mass_kg_per_m", "heavy")) == "/bridge/mass_kg_per_m");
  CHECK(pointer_of_error(with("/bridge/spans_m/0", 0.0)) == "/bridge/spans_m/0");
  CHECK(pointer_of_error(with("/bridge/element_m", 0.7)) == "/bridge/element_m");          // 20/0.7 is not whole
  CHECK(pointer_of_error(with("/bridge/damping_ratio", 2.0)) == "/bridge/damping_ratio");  // percent by mistake
  CHECK(pointer_of_error(with("/axles/1/load_N", 0.0)) == "/axles/1/load_N");
  CHECK(pointer_of_error(with("/speed_kmh", -5.0)) == "/speed_kmh");
  CHECK(pointer_of_error(with("/outputs", json{{"sections_m", {25.0}}})) == "/outputs/sections_m/0");
  CHECK(pointer_of_error(with("/track", "no_such_track")) == "/track");
  CHECK(pointer_of_error(with("/track", json{{"pad_stiffness_N_per_m", -1.0}})) == "/track/pad_stiffness_N_per_m");
  CHECK(pointer_of_error(with("/track", json{{"rail_element_m", 0.25}})) == "/track/rail_element_m");
  CHECK(pointer_of_error(with("/bridge/supports", json::array({json{{"x_m", 3.3}}}))) == "/bridge/supports/0/x_m");
  CHECK(pointer_of_error(with("/bridge/supports", json::array({json{{"x_m", 0.0}, {"vertical", "stiff"}}}))) ==
        "/bridge/supports/0/vertical");
  CHECK(pointer_of_error(with("/solver", json{{"newmark_gamma", 0.4}})) == "/solver/newmark_gamma");
  // β = γ − ½ leaves the velocity undetermined by the solver's (u, w₁, w₂) state.
  CHECK(pointer_of_error(with("/solver", json{{"newmark_gamma", 1.0}, {"newmark_beta", 0.5}})) == "/solver/newmark_beta");
  CHECK(pointer_of_error(with("/bridge/spam", 1.0)) == "/bridge/spam");  // unknown keys are errors
  CHECK(pointer_of_error(with("/speed_kph", 250.0)) == "/speed_kph");
}

TEST_CASE("Error messages say what was found and what was expected", "[engine][input]") {
  json j = valid_model();
  j["bridge"]["EI_Nm2"] = -1.0;
  try {
    (void)parse_model(j);
    FAIL("accepted a negative EI");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("/bridge/EI_Nm2") != std::string::npos);
    CHECK(msg.find("-1") != std::string::npos);
    CHECK(msg.find("> 0") != std::string::npos);
  }
}

TEST_CASE("The example models parse", "[engine][input]") {
  for (const char* name : {"skidtrask_ice2_moving_forces.json", "skidtrask_bare_bridge.json"}) {
    INFO(name);
    const PassageInput p = parse_model(read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/" + name));
    CHECK(p.axles.size() == 56);  // ICE 2: 2 power cars + 12 coaches, 4 axles each (IAPF Annex C.2)
  }
  const PassageInput two =
      parse_model(read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/two_span_elastic_bearings.json"));
  CHECK(two.bridge.spans_m.size() == 2);
  REQUIRE(two.bridge.supports.size() == 3);
  CHECK(two.bridge.supports[0].vertical.kind == SupportStiffness::Kind::elastic);
  CHECK(two.bridge.supports[1].vertical.kind == SupportStiffness::Kind::rigid);
  const PassageInput vbi =
      parse_model(read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/skidtrask_ice2_interaction.json"));
  REQUIRE(vbi.train.has_value());
  CHECK(vbi.train->vehicles.size() == 14);
  CHECK(vbi.interaction);
  // The interaction default (SolverSettings): Bossak with ρ∞ = 0.9, α_m = (ρ∞ − 1)/(ρ∞ + 1) = −1/19,
  // γ = ½ − α_m, β = (1 − α_m)²/4 (Wood, Bossak & Zienkiewicz 1980).
  CHECK(vbi.solver.bossak());
  CHECK(vbi.solver.alpha_m() == Approx(-1.0 / 19));
  CHECK(vbi.solver.newmark_gamma == Approx(0.5 + 1.0 / 19));
  CHECK(vbi.solver.newmark_beta == Approx(0.25 * (20.0 / 19) * (20.0 / 19)));
}

TEST_CASE("start on_track is for interaction on a track, and lengthens the approach to hold the train", "[engine][input]") {
  json m = read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/skidtrask_ice2_interaction.json");
  const PassageInput entering = parse_model(m);
  CHECK_FALSE(entering.start_on_track);
  m["start"] = "on_track";
  const PassageInput on_track = parse_model(m);
  CHECK(on_track.start_on_track);
  // The leading wheel starts approach_m before the bridge: the rail holds the train (350.5 m) and the
  // 12 m end transition behind it.
  const double length = TrainModel::build(*on_track.train).length_m();
  CHECK(on_track.track->approach_m == Approx(entering.track->approach_m + length + 12.0));
  m["start"] = "standing";
  CHECK(pointer_of_error(m) == "/start");
  json forces = valid_model();
  forces["start"] = "on_track";
  CHECK(pointer_of_error(forces) == "/start");  // moving forces have no start
  m["start"] = "on_track";
  m.erase("track");
  m["bridge"]["element_m"] = 0.3;
  m["solver"]["dt_s"] = 2e-4;
  CHECK(pointer_of_error(m) == "/start");  // a bare bridge has no approach to stand on
}

TEST_CASE("A model without dt_s steps 1/(120 f_cut), and an interaction model by the rail and its profile too",
          "[engine][input][dt]") {
  // Issue 38. 20 m, EI 8e10, 14 t/m: n3 ≈ 84.5 Hz sets f_cut.
  const PassageInput p = parse_model(valid_model());
  CHECK(p.solver.dt_auto);
  CHECK(bare_deck_cutoff_hz(p.bridge) == Approx(84.5).epsilon(0.01));
  CHECK(p.solver.dt_s == Approx(fe_step_s(bare_deck_cutoff_hz(p.bridge))));
  CHECK(p.solver.dt_rule.rfind("auto: 1/(120 f_cut)", 0) == 0);
  json given = valid_model();
  given["solver"] = {{"dt_s", 0.0004}};
  CHECK_FALSE(parse_model(given).solver.dt_auto);
  CHECK(parse_model(given).solver.dt_s == 0.0004);
  given["solver"]["dt_s"] = "auto";
  CHECK(parse_model(given).solver.dt_s == p.solver.dt_s);
  given["solver"]["dt_s"] = "fine";
  CHECK(pointer_of_error(given) == "/solver/dt_s");

  // A new user's first interaction model: the seed deck, ICE 2 at 300 km/h, no dt. The former default
  // 1 ms was refused by the element rule (nu = 0.42 on 0.2 m rail elements); now it runs at 1/(120 f_cut).
  json ia = read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/skidtrask_ice2_interaction.json");
  ia["solver"].erase("dt_s");
  const PassageInput first = parse_model(ia);
  CHECK(first.solver.dt_s <= max_element_courant * 0.2 / (300 / 3.6));
  CHECK(first.solver.dt_s == Approx(fe_step_s(bare_deck_cutoff_hz(first.bridge))));
  ia["solver"]["dt_s"] = 0.001;
  CHECK(pointer_of_error(ia) == "/solver/dt_s");

  // A 1 m / 0.2 mm rail wave: 200 steps per metre at 300 km/h (60 µs); ν = 0.2 (0.48 ms) is refused.
  const auto dir = std::filesystem::temp_directory_path() / ("viaduct-dt-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "wave.csv");
    csv << "x_m,z_m\n";
    for (int i = 0; i <= 17000; ++i) csv << -60.0 + 0.01 * i << "," << 2e-4 * std::sin(2 * M_PI * (-60.0 + 0.01 * i)) << "\n";
  }
  ia["irregularity"] = {{"csv", (dir / "wave.csv").string()}};
  ia["solver"].erase("dt_s");
  CHECK(parse_model(ia).solver.dt_s == Approx(1.0 / 200 / (300 / 3.6)).epsilon(0.01));
  ia["solver"]["dt_s"] = 0.00048;
  CHECK(pointer_of_error(ia) == "/solver/dt_s");
  ia["solver"]["force"] = true;
  CHECK(pointer_of_error(ia) == "(accepted)");
  std::filesystem::remove_all(dir);
}
