// Uncertain parameters (issue 23): sampled runs as groups of their own, the values reaching the model,
// input errors with their pointers, and the probability of exceedance of a response whose law is known
// in closed form (a peak deck acceleration that falls with the damping ratio, the damping lognormal).
#include <catch2/catch.hpp>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <fstream>

#include "campaigns/procedure/summarise.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/plan.hpp"
#include "campaigns/run/runner.hpp"
#include "campaigns/statistics/sampling.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/vehicle.hpp"
#include "campaign_helpers.hpp"
#include "helpers.hpp"

using namespace viaduct;
using namespace viaduct::campaigns;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

using campaign_test::message_of;
using campaign_test::pointer_of;
using campaign_test::run;

// The small campaign's modal group with lognormal damping and a normal EI.
json uncertain_modal(int samples) {
  json r = campaign_test::small_campaign();
  r["trains"] = json::array({r["trains"][0]});
  r["uncertain"] = {{"parameters",
                     {{{"pointer", "/bridge/damping_ratio"}, {"distribution", "lognormal"}, {"mean", 0.01}, {"cov", 0.3}},
                      {{"pointer", "/bridge/EI_Nm2"},
                       {"name", "EI"},
                       {"distribution", "normal"},
                       {"mean", 2.0e10},
                       {"cov", 0.1},
                       {"lower", 1.6e10},
                       {"upper", 2.4e10}}}},
                    {"samples", samples}};
  return r;
}

// A bare 20 m deck under HSLM-A1 at three speeds around its resonance, one mode: the peak deck
// acceleration falls as the damping ratio grows.
json resonance_campaign(double damping_ratio) {
  return json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test: single-mode resonance",
 "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": )" +
                     format_number(damping_ratio, 17) + R"(, "element_m": 1.0},
 "outputs": {"sections_m": [10.0]},
 "trains": [{"name": "hslm", "solver": "modal", "modal": {"n_modes": 1}, "trains": ["HSLM-A1"],
             "speeds": {"kmh": [280, 295, 310]}}],
 "checks": {"line_speed_kmh": 255},
 "convergence": false
})");
}

double governing_deck_acceleration(const json& summary) {
  for (const auto& v : summary["verdicts"])
    if (v["id"] == "deck_acceleration") return v["value"].get<double>();
  return NAN;
}

}  // namespace

TEST_CASE("Uncertain parameters: each run is the campaign with its values, as groups of their own", "[campaigns][uncertain]") {
  const Campaign c = parse_campaign(uncertain_modal(8));
  REQUIRE(c.uncertain.runs.size() == 8);
  REQUIRE(c.groups.size() == 1 + 8);
  CHECK(c.groups[0].run == -1);
  const std::vector<Case> cases = expand_cases(c);
  CHECK(cases.size() == 14 * 9);
  CHECK(count_cases(c) == cases.size());
  for (std::size_t r = 0; r < 8; ++r) {
    const TrainGroup& g = c.groups[1 + r];
    const UncertainRun& run = c.uncertain.runs[r];
    CHECK(g.name == "hslm@u" + std::to_string(r));
    CHECK(g.run == static_cast<int>(r));
    // The values reach the bridge the run's models are built from, and the modal group's damping.
    const BridgeInput b = variant_bridge(c, g.variant);
    CHECK(b.damping_ratio == run.values[0]);
    CHECK(g.modal.damping_ratio == run.values[0]);
    CHECK(b.EI_Nm2.at(0) == run.values[1]);
    CHECK(run.values[1] >= 1.6e10);
    CHECK(run.values[1] <= 2.4e10);
    CHECK(b.mass_kg_per_m == c.bridge.mass_kg_per_m);
    // Its frequency follows its EI: n0 ∝ √EI (same mass).
    CHECK(c.variant_n0_hz[static_cast<std::size_t>(g.variant)] / c.n0_hz ==
          Approx(std::sqrt(run.values[1] / c.bridge.EI_Nm2[0])).epsilon(1e-6));
  }
  bool keyed = false;
  for (const Case& k : cases) keyed = keyed || k.key.rfind("hslm@u3/HSLM-A1/smooth/", 0) == 0;
  CHECK(keyed);
  // Deterministic in the seed: the same seed draws the same values, another seed others.
  const Campaign again = parse_campaign(uncertain_modal(8));
  CHECK(again.uncertain.runs[5].values == c.uncertain.runs[5].values);
  CHECK(again.hash == c.hash);
  json other = uncertain_modal(8);
  other["uncertain"]["seed"] = 99;
  const Campaign o = parse_campaign(other);
  CHECK(o.uncertain.runs[5].values != c.uncertain.runs[5].values);
  CHECK(o.hash != c.hash);
  // The sensitivity design: N (d + 2) runs; A is the plain design, AB_i takes column i from B.
  json sens = uncertain_modal(8);
  sens["uncertain"]["sensitivity"] = true;
  const Campaign s = parse_campaign(sens);
  REQUIRE(s.uncertain.runs.size() == 8 * 4);
  for (std::size_t k = 0; k < 8; ++k) {
    CHECK(s.uncertain.runs[k].values == c.uncertain.runs[k].values);
    const auto& a = s.uncertain.runs[k].values;
    const auto& b = s.uncertain.runs[8 + k].values;
    const auto& ab1 = s.uncertain.runs[16 + 8 + k].values;  // parameter 1 from B
    CHECK(ab1[0] == a[0]);
    CHECK(ab1[1] == b[1]);
  }
}

TEST_CASE("Uncertain parameters: a preset train's vehicle is addressed through its inline form", "[campaigns][uncertain]") {
  // Every preset train reads back from its inline JSON as the same train.
  for (const std::string& name : train_preset_names()) {
    const TrainInput t = train_preset(name);
    const TrainInput back = parse_train(train_json(t), "/t");
    REQUIRE(back.vehicles.size() == t.vehicles.size());
    for (std::size_t v = 0; v < t.vehicles.size(); ++v) {
      CHECK(back.vehicles[v].secondary_stiffness_N_per_m == t.vehicles[v].secondary_stiffness_N_per_m);
      CHECK(back.vehicles[v].body_mass_kg == t.vehicles[v].body_mass_kg);
      CHECK(back.vehicles[v].wheelbase_m == t.vehicles[v].wheelbase_m);
      CHECK(back.vehicles[v].role == t.vehicles[v].role);
      CHECK(back.vehicles[v].front_bogie_shared == t.vehicles[v].front_bogie_shared);
    }
  }
  json r = campaign_test::small_campaign();
  r["trains"] = json::array({r["trains"][2]});  // "ia": interaction, ["manchester"]
  r["uncertain"] = {
      {"parameters",
       {{{"pointer", "/trains/0/trains/0/train/vehicles/0/secondary_stiffness_N_per_m"},
         {"distribution", "uniform"},
         {"min", 2.0e5},
         {"max", 6.0e5}},
        {{"pointer", "/track/pad_stiffness_N_per_m"}, {"distribution", "lognormal"}, {"mean", 6.0e8}, {"cov", 0.2}}}},
      {"samples", 4},
      {"design", "lhs"}};
  const Campaign c = parse_campaign(r);
  const TrainInput preset = train_preset("manchester");
  for (std::size_t k = 0; k < 4; ++k) {
    const TrainGroup& g = c.groups[1 + k];
    const VehicleInput& v = g.trains.at(0).multibody->vehicles.at(0);
    CHECK(v.secondary_stiffness_N_per_m == c.uncertain.runs[k].values[0]);
    CHECK(v.primary_stiffness_N_per_m == preset.vehicles[0].primary_stiffness_N_per_m);
    CHECK(g.trains.at(0).name == "manchester");
    CHECK(variant_track(c, g.variant)->pad_stiffness_N_per_m == c.uncertain.runs[k].values[1]);
  }
}

TEST_CASE("Uncertain parameters: bad input names the pointer", "[campaigns][uncertain][input]") {
  auto with = [](const std::string& key, const json& value) {
    json r = uncertain_modal(8);
    r["uncertain"]["parameters"][0][key] = value;
    return r;
  };
  CHECK(pointer_of(with("pointer", "/solver/dt_s")) == "/uncertain/parameters/0/pointer");
  CHECK(pointer_of(with("pointer", "/bridge/nothing/here")) == "/uncertain/parameters/0/pointer");
  CHECK(pointer_of(with("distribution", "weibull")) == "/uncertain/parameters/0/distribution");
  CHECK(pointer_of(with("shape", 2)) == "/uncertain/parameters/0/shape");
  json twice = uncertain_modal(8);
  twice["uncertain"]["parameters"][1]["pointer"] = "/bridge/damping_ratio";
  CHECK(pointer_of(twice) == "/uncertain/parameters/1/pointer");
  // A name is no number.
  json name = uncertain_modal(8);
  name["uncertain"]["parameters"][1] = {{"pointer", "/trains/0/name"}, {"distribution", "uniform"}, {"min", 1}, {"max", 2}};
  CHECK(pointer_of(name) == "/uncertain/parameters/1/pointer");
  // A law that reaches values the bridge cannot have: the law and the value it reaches are named.
  json negative = uncertain_modal(8);
  negative["uncertain"]["parameters"][0] = {
      {"pointer", "/bridge/damping_ratio"}, {"distribution", "normal"}, {"mean", 0.01}, {"std", 0.02}};
  CHECK(pointer_of(negative) == "/uncertain/parameters/0");
  CHECK_THAT(message_of(negative), Catch::Contains("damping_ratio = -") && Catch::Contains("/bridge/damping_ratio"));
  // Whatever the sample draws: 5 % of this law is negative, and no seed's runs may decide (some seeds drew
  // no negative value, ran and passed).
  negative["uncertain"]["parameters"][0] = {
      {"pointer", "/bridge/damping_ratio"}, {"distribution", "normal"}, {"mean", 0.01}, {"cov", 0.6}};
  for (int seed = 1; seed <= 5; ++seed) {
    negative["uncertain"]["seed"] = seed;
    CHECK(pointer_of(negative) == "/uncertain/parameters/0");
  }
  // Truncated at zero it is accepted.
  negative["uncertain"]["parameters"][0]["lower"] = 0.0;
  CHECK(pointer_of(negative) == "(accepted)");
  json samples = uncertain_modal(1);
  CHECK(pointer_of(samples) == "/uncertain/samples");
  json bounds = uncertain_modal(8);
  bounds["bounds"] = {{"variants", {{{"name", "heavy"}, {"mass_factor", 1.2}, {"source", "test"}}}}};
  CHECK(pointer_of(bounds) == "/uncertain");
  json corr = uncertain_modal(8);
  corr["uncertain"]["correlation"] = {{1.0, 1.5}, {1.5, 1.0}};
  CHECK(pointer_of(corr) == "/uncertain/correlation/0/1");
  corr["uncertain"]["correlation"] = {{1.0, 0.9}, {0.8, 1.0}};
  CHECK(pointer_of(corr) == "/uncertain/correlation/0/1");
  json at = uncertain_modal(8);
  at["trains"][0]["name"] = "hs@lm";
  CHECK(pointer_of(at) == "/trains/0/name");
}

TEST_CASE("Uncertain parameters: the probability of exceedance of a response whose law is known in closed form",
          "[campaigns][uncertain][verification]") {
  // ζ lognormal (median ζm, σ_ln); the peak deck acceleration Y(ζ) falls with ζ, so Y > Y(ζq) exactly
  // when ζ < ζq, and P(Y > Y(ζq)) = Φ((ln ζq − μ)/σ) = q. With ζq the q-quantile and the limit set to
  // Y(ζq) (one deterministic passage), the estimate must be q within the design's discrepancy: a
  // 2^m-point Sobol' design in one dimension has one point in each interval [k/N, (k+1)/N), so the
  // empirical probability is within 1/N of q.
  const double median = 0.01, sigma_ln = 0.4, q = 0.25;
  const double zeta_q = median * std::exp(sigma_ln * normal_quantile(q));
  const double limit = governing_deck_acceleration(run(resonance_campaign(zeta_q), "closed-form-limit"));
  REQUIRE(std::isfinite(limit));
  const double y_median = governing_deck_acceleration(run(resonance_campaign(median), "closed-form-median"));
  REQUIRE(y_median < limit);  // the response falls with the damping

  const int n = 32;
  json u = resonance_campaign(median);
  u["limits"] = {{"deck_acceleration_ballasted_ms2", {{"value", limit}, {"source", "test: Y at the 25 % damping quantile"}}}};
  u["uncertain"] = {{"parameters",
                     {{{"pointer", "/bridge/damping_ratio"},
                       {"name", "zeta"},
                       {"distribution", "lognormal"},
                       {"mu_ln", std::log(median)},
                       {"sigma_ln", sigma_ln}}}},
                    {"samples", n},
                    {"seed", 3}};
  int status = -1;
  const json s = run(u, "closed-form", &status);
  // The nominal (median) bridge is below the limit Y(ζq) > Y(ζm); its one mode (n_modes 1, the closed
  // form's) is a study below the EN cut-off, not the check: incomplete, exit 1.
  CHECK(status == 1);
  for (const auto& v : s["verdicts"])
    if (v["id"] == "deck_acceleration") {
      CHECK(v["status"] == "incomplete");
      CHECK(v["value"].get<double>() < limit);
      CHECK(v["note"].get<std::string>().find("modal.n_modes 1 keeps fewer than the 3 modes") != std::string::npos);
    }
  const json& unc = s.at("uncertainty");
  const json& deck = unc.at("checks").at(0);
  REQUIRE(deck.at("id") == "deck_acceleration");
  REQUIRE(deck.at("status") == "ok");
  CHECK(deck.at("limit").get<double>() == limit);
  const double p = deck.at("probability_of_exceedance").get<double>();
  CHECK(std::abs(p - q) <= 1.0 / n + 1e-12);
  CHECK(deck.at("n").get<int>() == n);
  const auto wilson = deck.at("wilson").get<std::vector<double>>();
  const auto cp = deck.at("clopper_pearson").get<std::vector<double>>();
  CHECK(wilson[0] < q);
  CHECK(q < wilson[1]);
  CHECK(cp[0] < q);
  CHECK(q < cp[1]);
  CHECK(cp[0] <= wilson[0]);  // the exact interval is the wider one
  // The physics the closed form rests on: the responses, ordered by ζ, fall; each run's value is its
  // own passage's (the median run's response equals the nominal's at the same ζ).
  const auto y = deck.at("responses").get<std::vector<double>>();
  const auto& runs = unc.at("run_values");
  REQUIRE(y.size() == static_cast<std::size_t>(n));
  std::vector<std::pair<double, double>> by_zeta;
  for (std::size_t k = 0; k < y.size(); ++k) by_zeta.emplace_back(runs[k]["values"][0].get<double>(), y[k]);
  std::sort(by_zeta.begin(), by_zeta.end());
  for (std::size_t k = 1; k < by_zeta.size(); ++k) CHECK(by_zeta[k].second < by_zeta[k - 1].second);
  // The runs sample the law: the ζ quantiles of the design are the lognormal's within 1/N in probability.
  std::size_t below_median = 0;
  for (const auto& [zeta, value] : by_zeta) below_median += zeta < median;
  CHECK(std::abs(static_cast<double>(below_median) / n - 0.5) <= 1.0 / n);
  // The characteristic value (p95 over the runs) lies inside its bootstrap interval and above the median's.
  const double p95 = deck.at("characteristic").get<double>();
  const auto boot = deck.at("characteristic_bootstrap").get<std::vector<double>>();
  CHECK(boot[0] <= p95);
  CHECK(p95 <= boot[1]);
  CHECK(p95 > y_median);
  CHECK(!deck.contains("characteristic_note"));  // 32 runs: at least 1/(1 - 0.95) = 20
  // Convergence: the estimates at n = 8, 16 and the full 32.
  REQUIRE(deck.at("convergence").size() == 3);
  CHECK(deck.at("convergence").back().at("probability_of_exceedance") == deck.at("probability_of_exceedance"));
  // The nominal verdicts are the nominal bridge's alone.
  CHECK(governing_deck_acceleration(s) == Approx(y_median).epsilon(1e-12));
  CHECK(s["groups"].size() == 1);
  // No run's bridge gets verdicts of its own (its LM71 checks once added 3 per run, deciding the exit).
  for (const auto& v : s["verdicts"]) {
    INFO(v["id"]);
    CHECK(v["id"].get<std::string>().rfind("bridge@", 0) != 0);
  }
}

TEST_CASE("Uncertain parameters: the normalised campaign re-parses to the same runs", "[campaigns][uncertain][normalise]") {
  const Campaign c = parse_campaign(uncertain_modal(8));
  const Campaign again = parse_campaign(c.normalised);
  CHECK(again.hash == c.hash);
  REQUIRE(again.groups.size() == c.groups.size());
  for (std::size_t g = 0; g < c.groups.size(); ++g) {
    CHECK(again.groups[g].name == c.groups[g].name);
    // The modal damping follows the sampled /bridge/damping_ratio in the normalised form too.
    CHECK(again.groups[g].modal.damping_ratio == c.groups[g].modal.damping_ratio);
    CHECK(variant_bridge(again, again.groups[g].variant).EI_Nm2 == variant_bridge(c, c.groups[g].variant).EI_Nm2);
  }
}

TEST_CASE("Uncertain runs are deterministic for any thread count and block size, and resume",
          "[campaigns][uncertain][parallel][slow]") {
  // The interaction group with a track and a vehicle parameter, the rail joined: run n sees realisation n.
  json r = campaign_test::small_campaign();
  r["trains"] = json::array({r["trains"][2]});
  r["uncertain"] = {
      {"parameters",
       {{{"pointer", "/trains/0/trains/0/train/vehicles/0/secondary_stiffness_N_per_m"},
         {"distribution", "lognormal"},
         {"mean", 4.0e5},
         {"cov", 0.2}},
        {{"pointer", "/track/pad_stiffness_N_per_m"}, {"distribution", "uniform"}, {"min", 3.0e8}, {"max", 9.0e8}}}},
      {"samples", 4},
      {"irregularities", "join"}};
  const Campaign c = parse_campaign(r);
  for (const Case& k : expand_cases(c)) {
    const TrainGroup& g = c.groups[static_cast<std::size_t>(k.group)];
    if (g.run >= 0 && k.key.find("/smooth/") == std::string::npos) CHECK(k.realisation == g.run);
  }
  auto run_with = [&](const std::string& name, int threads, int block, bool resume = false) {
    RunOptions o;
    o.output_dir = (campaign_test::temp_dir(name) / "out").string();
    o.threads = threads;
    o.block = block;
    o.quiet = true;
    const int status = run_campaign_cli(r, o);
    REQUIRE((status == 0 || status == 1));
    if (resume) {
      // Half the cases lost (as a run stopped half way), then --resume.
      const fs::path db = fs::path(o.output_dir) / "results.sqlite";
      REQUIRE(campaign_test::exec_sql(db, "DELETE FROM metrics WHERE case_id % 2 = 0; DELETE FROM cases WHERE idx % 2 = 0") ==
              "");
      o.resume = true;
      const int again = run_campaign_cli(r, o);
      REQUIRE((again == 0 || again == 1));
    }
    return fs::path(o.output_dir);
  };
  const fs::path one = run_with("u-threads1", 1, 1);
  const fs::path two = run_with("u-threads2", 2, 0);
  const fs::path resumed = run_with("u-resume", 2, 3, true);
  const std::string csv = campaign_test::read_file(one / "cases.csv");
  CHECK(campaign_test::read_csv(one / "cases.csv").rows.size() == 18 + 4 * 6);
  for (const fs::path& d : {two, resumed}) {
    CHECK(campaign_test::read_file(d / "cases.csv") == csv);
    CHECK(campaign_test::summary_results(d / "summary.json") == campaign_test::summary_results(one / "summary.json"));
  }
  const json s = json::parse(campaign_test::read_file(one / "summary.json"));
  REQUIRE(s.contains("uncertainty"));
  CHECK(s["uncertainty"]["irregularities"] == "join");
  // Both checks: the deck and the passenger coach's comfort, each run with its response.
  REQUIRE(s["uncertainty"]["checks"].size() == 2);
  for (const auto& ch : s["uncertainty"]["checks"]) {
    CHECK(ch["status"] == "ok");
    CHECK(ch["responses"].size() == 4);
  }
  // The store holds the runs' values and the estimates.
  const fs::path db = one / "results.sqlite";
  CHECK(campaign_test::sqlite_text(db, "SELECT COUNT(*) FROM uncertain_runs") == "8");
  CHECK(campaign_test::sqlite_text(db, "SELECT COUNT(*) FROM uncertain_responses") == "8");
  CHECK(campaign_test::sqlite_double(db,
                                     "SELECT value FROM uncertainty WHERE check_id = 'deck_acceleration' AND estimate = "
                                     "'probability_of_exceedance'") ==
        s["uncertainty"]["checks"][0]["probability_of_exceedance"].get<double>());
  CHECK(campaign_test::sqlite_double(db,
                                     "SELECT value FROM uncertain_runs WHERE run = 'u2' AND parameter = "
                                     "'pad_stiffness_N_per_m'") == s["uncertainty"]["run_values"][2]["values"][1].get<double>());
}

TEST_CASE("Uncertain parameters: correlated laws through a Gaussian copula", "[campaigns][uncertain][correlation]") {
  json r = uncertain_modal(256);
  r["uncertain"]["parameters"][1].erase("lower");
  r["uncertain"]["parameters"][1].erase("upper");
  r["uncertain"]["correlation"] = {{1.0, 0.8}, {0.8, 1.0}};
  r["uncertain"]["design"] = "lhs";
  r["max_cases"] = 5000;
  const Campaign c = parse_campaign(r);
  const Distribution& zeta = c.uncertain.parameters[0].distribution;
  const Distribution& ei = c.uncertain.parameters[1].distribution;
  // The normal scores of the values: (ln ζ − μ)/σ and (EI − mean)/sd, correlated 0.8, each standard normal.
  std::vector<double> za, zb;
  for (const UncertainRun& run : c.uncertain.runs) {
    za.push_back((std::log(run.values[0]) - zeta.a) / zeta.b);
    zb.push_back((run.values[1] - ei.a) / ei.b);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  const double ma = mean(za), mb = mean(zb);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t k = 0; k < za.size(); ++k) {
    sab += (za[k] - ma) * (zb[k] - mb);
    saa += (za[k] - ma) * (za[k] - ma);
    sbb += (zb[k] - mb) * (zb[k] - mb);
  }
  CHECK(sab / std::sqrt(saa * sbb) == Approx(0.8).margin(0.05));
  CHECK(std::abs(ma) < 0.05);
  CHECK(std::sqrt(saa / 255.0) == Approx(1.0).margin(0.05));
  json sens = r;
  sens["uncertain"]["sensitivity"] = true;
  CHECK(pointer_of(sens) == "/uncertain/correlation");
}

TEST_CASE("Uncertain runs split into shards merge to the whole run's bytes", "[campaigns][uncertain][shards][slow]") {
  const fs::path dir = campaign_test::temp_dir("u-shards");
  json r = resonance_campaign(0.01);
  r["uncertain"] = {{"parameters",
                     {{{"pointer", "/bridge/damping_ratio"}, {"distribution", "lognormal"}, {"mean", 0.01}, {"cov", 0.4}},
                      {{"pointer", "/bridge/mass_kg_per_m"}, {"distribution", "uniform"}, {"min", 13000}, {"max", 17000}}}},
                    {"samples", 8},
                    {"sensitivity", true}};
  const std::string file = (dir / "u.json").string();
  std::ofstream(file) << r.dump();
  using campaign_test::run_viaduct;
  const int whole =
      run_viaduct({"run", file, "-o", (dir / "whole").string(), "--threads", "2", "--no-report", "-q"}, dir / "w.log");
  REQUIRE((whole == 0 || whole == 1));
  for (const char* s : {"1/3", "2/3", "3/3"})
    REQUIRE(run_viaduct({"run", file, "--shard", s, "-o", (dir / (std::string("s") + s[0])).string(), "--threads", "1", "-q"},
                        dir / "s.log") == 0);
  REQUIRE(run_viaduct({"merge", (dir / "s1").string(), (dir / "s2").string(), (dir / "s3").string(), "-o",
                       (dir / "merged").string(), "--no-report", "-q"},
                      dir / "m.log") == whole);
  CHECK(campaign_test::read_file(dir / "merged" / "cases.csv") == campaign_test::read_file(dir / "whole" / "cases.csv"));
  CHECK(campaign_test::summary_results(dir / "merged" / "summary.json") ==
        campaign_test::summary_results(dir / "whole" / "summary.json"));
  const json s = json::parse(campaign_test::read_file(dir / "whole" / "summary.json"));
  CHECK(s["uncertainty"]["runs"] == 8 * 4);
  CHECK(s["uncertainty"]["checks"][0]["sensitivity"]["total"].size() == 2);
}

TEST_CASE("Uncertain parameters: only what the runs' solvers read can be uncertain", "[campaigns][uncertain][input]") {
  auto with_pointer = [](json r, const std::string& pointer) {
    r["uncertain"] = {{"parameters", {{{"pointer", pointer}, {"distribution", "uniform"}, {"min", 1.0}, {"max", 2.0}}}},
                      {"samples", 4}};
    return r;
  };
  const json mixed = campaign_test::small_campaign();  // modal, moving forces ({"train": "manchester"}), interaction
  // Geometry, meshes and numerical settings: the runs share the nominal rail window, sections and defects.
  for (const char* p : {"/bridge/spans_m/0", "/bridge/element_m", "/track/approach_m", "/track/sleeper_spacing_m",
                        "/trains/0/modal/steps_per_period", "/trains/2/trains/0/train/vehicles/0/wheelbase_m"}) {
    INFO(p);
    CHECK(pointer_of(with_pointer(mixed, p)) == "/uncertain/parameters/0/pointer");
  }
  // A suspension the moving-force group never feels (it runs the coach's static axle loads) ...
  CHECK_THAT(message_of(with_pointer(mixed, "/trains/1/trains/0/train/vehicles/0/secondary_stiffness_N_per_m")),
             Catch::Contains("static axle loads"));
  // ... while its mass reaches them, and the interaction group reads the suspension.
  CHECK(pointer_of(with_pointer(mixed, "/trains/1/trains/0/train/vehicles/0/body_mass_kg")) == "(accepted)");
  // A track stiffness when every group is modal (the modal solver carries the track's mass only).
  json modal = mixed;
  modal["trains"] = json::array({mixed["trains"][0]});
  CHECK_THAT(message_of(with_pointer(modal, "/track/pad_stiffness_N_per_m")), Catch::Contains("every group is modal"));
  CHECK(pointer_of(with_pointer(modal, "/track/rail_mass_kg_per_m")) == "(accepted)");
  // Odd pointers and laws: an InputError with the pointer, never an exception of another kind.
  CHECK(pointer_of(with_pointer(mixed, "/trains/99999999999999999999999/trains/0/train/vehicles/0/body_mass_kg")) ==
        "/uncertain/parameters/0/pointer");
  json zero = uncertain_modal(8);
  zero["uncertain"]["parameters"][1] = {{"pointer", "/bridge/EI_Nm2"}, {"distribution", "normal"}, {"mean", 0.0}, {"cov", 0.1}};
  CHECK(pointer_of(zero) == "/uncertain/parameters/1/cov");
  json mixed_law = uncertain_modal(8);
  mixed_law["uncertain"]["parameters"][0]["mu_ln"] = -4.6;
  CHECK(pointer_of(mixed_law) == "/uncertain/parameters/0/mean");
  // Two parameters may not share a name (the store's rows and the report's bars are by name).
  json names = uncertain_modal(8);
  names["uncertain"]["parameters"][1]["name"] = "damping_ratio";
  CHECK(pointer_of(names) == "/uncertain/parameters/1/name");
  json many = uncertain_modal(20000);
  many["uncertain"]["sensitivity"] = true;
  CHECK(pointer_of(many) == "/uncertain/samples");
}

TEST_CASE("Uncertain parameters: pointers after \"HSLM-A\" address the same train in the normalised campaign",
          "[campaigns][uncertain][normalise]") {
  json r = campaign_test::small_campaign();
  r["trains"] = json::array({r["trains"][1]});  // moving forces
  r["trains"][0]["trains"] = json::array({"HSLM-A", {{"name", "coach"}, {"train", "manchester"}}});
  r["uncertain"] = {{"parameters",
                     {{{"pointer", "/trains/0/trains/1/train/vehicles/0/body_mass_kg"},
                       {"distribution", "uniform"},
                       {"min", 3.0e4},
                       {"max", 4.0e4}}}},
                    {"samples", 4}};
  const Campaign c = parse_campaign(r);
  CHECK(c.normalised["uncertain"]["parameters"][0]["pointer"] == "/trains/0/trains/10/train/vehicles/0/body_mass_kg");
  const Campaign again = parse_campaign(c.normalised);
  CHECK(again.hash == c.hash);
  REQUIRE(again.groups.size() == c.groups.size());
  for (std::size_t g = 1; g < c.groups.size(); ++g)
    for (std::size_t t = 0; t < c.groups[g].trains.size(); ++t) {
      INFO(c.groups[g].name << " " << c.groups[g].trains[t].name);
      const auto& a = c.groups[g].trains[t].axles;
      const auto& b = again.groups[g].trains[t].axles;
      REQUIRE(a.size() == b.size());
      for (std::size_t k = 0; k < a.size(); ++k) CHECK(a[k].load_N == b[k].load_N);
    }
  // The sampled mass reaches the coach's static axle loads, not HSLM-A's.
  CHECK(c.groups[1].trains[10].axles[0].load_N != c.groups[0].trains[10].axles[0].load_N);
  CHECK(c.groups[1].trains[0].axles[0].load_N == c.groups[0].trains[0].axles[0].load_N);
  // viaduct plan counts the runs' cases as the expansion does.
  json joined = campaign_test::small_campaign();
  joined["trains"] = json::array({joined["trains"][2]});
  joined["uncertain"] = {
      {"parameters", {{{"pointer", "/track/pad_stiffness_N_per_m"}, {"distribution", "uniform"}, {"min", 3e8}, {"max", 9e8}}}},
      {"samples", 4},
      {"irregularities", "join"}};
  const Campaign j = parse_campaign(joined);
  const CampaignPlan plan = plan_campaign(j, 2, "");
  std::size_t planned = 0;
  for (const auto& g : plan.groups) planned += g.cases;
  CHECK(planned == count_cases(j));
}

TEST_CASE("Uncertain parameters: a response that does not vary has no Sobol' indices, and says why",
          "[campaigns][uncertain][degenerate]") {
  // The modal group has its own damping ratio: the bridge's, sampled, reaches no group of this campaign.
  json r = resonance_campaign(0.01);
  r["trains"][0]["modal"]["damping_ratio"] = 0.01;
  r["uncertain"] = {
      {"parameters", {{{"pointer", "/bridge/damping_ratio"}, {"distribution", "uniform"}, {"min", 0.005}, {"max", 0.02}}}},
      {"samples", 8},
      {"sensitivity", true}};
  int status = -1;
  const json s = run(r, "degenerate", &status);
  CHECK((status == 0 || status == 1));
  const json& deck = s["uncertainty"]["checks"][0];
  CHECK(deck["status"] == "ok");
  CHECK(deck["std"].get<double>() < 1e-9 * deck["mean"].get<double>());
  CHECK(deck.contains("variation_note"));
  // p95 from 16 runs (A and B of 8 each; fewer than 1/(1 - 0.95) = 20): interpolated, and said so.
  CHECK(deck["characteristic_note"].get<std::string>().find("rests on 16 runs, fewer than 1/(1 - p) = 20") != std::string::npos);
  CHECK(deck["sensitivity"]["status"] == "not computable: the response does not vary");
  bool warned = false;
  for (const auto& w : s["warnings"]) warned = warned || w["scope"] == "uncertain";
  CHECK(warned);
}

TEST_CASE("Adaptive sampling doubles the Sobol' design until the interval is narrow enough", "[campaigns][uncertain][adaptive]") {
  // The closed-form study above: P(Y > Y(ζ_0.25)) = 0.25, whose Wilson 95 % half width falls below 0.1
  // between 64 and 128 runs.
  const double median = 0.01, sigma_ln = 0.4;
  const double zeta_q = median * std::exp(sigma_ln * normal_quantile(0.25));
  const double limit = governing_deck_acceleration(run(resonance_campaign(zeta_q), "adaptive-limit"));
  json u = resonance_campaign(median);
  u["limits"] = {{"deck_acceleration_ballasted_ms2", {{"value", limit}, {"source", "test"}}}};
  u["uncertain"] = {{"parameters",
                     {{{"pointer", "/bridge/damping_ratio"},
                       {"distribution", "lognormal"},
                       {"mu_ln", std::log(median)},
                       {"sigma_ln", sigma_ln}}}},
                    {"samples", 1024},
                    {"seed", 3},
                    {"adaptive", {{"half_width", 0.1}, {"initial_samples", 8}}}};
  // max_cases must hold the largest stage (1024 runs × 3 speeds), checked before the first stage runs.
  int status = -1;
  (void)run(u, "adaptive-too-many", &status);
  CHECK(status == 2);
  u["max_cases"] = 4000;
  const json s = run(u, "adaptive", &status);
  CHECK(status == 1);  // one mode: the deck acceleration is incomplete (a study below the EN cut-off)
  const json& a = s["uncertainty"]["adaptive"];
  REQUIRE(a.is_object());
  CHECK(a["reached"] == true);
  const json& stages = a["stages"];
  REQUIRE(stages.size() >= 2);
  for (std::size_t k = 0; k + 1 < stages.size(); ++k) {
    CHECK(stages[k]["samples"] == 8 << k);
    CHECK(stages[k]["half_width"].get<double>() > 0.1);  // not narrow enough: the runner went on
  }
  CHECK(stages.back()["half_width"].get<double>() <= 0.1);
  const int n = stages.back()["samples"].get<int>();
  CHECK(s["uncertainty"]["samples"] == n);
  CHECK(n < 1024);
  // The same as a fixed design of that N: the stages kept their runs.
  json fixed = u;
  fixed["uncertain"].erase("adaptive");
  fixed["uncertain"]["samples"] = n;
  const json f = run(fixed, "adaptive-fixed");
  CHECK(f["uncertainty"]["checks"][0]["responses"] == s["uncertainty"]["checks"][0]["responses"]);
  CHECK(f["uncertainty"]["checks"][0]["probability_of_exceedance"] == s["uncertainty"]["checks"][0]["probability_of_exceedance"]);
  CHECK(f["uncertainty"]["run_values"] == s["uncertainty"]["run_values"]);
  // Run again into its folder (--resume): the stages find their cases stored (the later stages' rows lie
  // beyond an earlier stage's expansion) and end where they ended.
  {
    RunOptions o;
    o.output_dir =
        (fs::temp_directory_path() / ("viaduct-campaign-tests-" + std::to_string(::getpid())) / "adaptive" / "out").string();
    o.quiet = true;
    o.resume = true;
    CHECK(run_campaign_cli(u, o) == 1);
    const json again = json::parse(campaign_test::read_file(fs::path(o.output_dir) / "summary.json"));
    CHECK(again["uncertainty"]["checks"] == s["uncertainty"]["checks"]);
    CHECK(again["uncertainty"]["adaptive"] == a);
  }
  // What it cannot do: a Latin hypercube (no prefix property), the sensitivity design (a fixed N).
  json lhs = u;
  lhs["uncertain"]["design"] = "lhs";
  CHECK(pointer_of(lhs) == "/uncertain/design");
  json sens = u;
  sens["uncertain"]["sensitivity"] = true;
  CHECK(pointer_of(sens) == "/uncertain/sensitivity");
}

TEST_CASE("SIGTERM between two adaptive stages stops the study, resumably, as it stops a single run",
          "[campaigns][uncertain][adaptive][hostile]") {
  // Issue 38: a signal that came after a stage's last case (Slurm's time limit) was cleared by the next
  // stage, which ran on: the study must end with the interrupted status and continue with --resume.
  json u = resonance_campaign(0.01);
  u["uncertain"] = {
      {"parameters",
       {{{"pointer", "/bridge/damping_ratio"}, {"distribution", "lognormal"}, {"mu_ln", std::log(0.01)}, {"sigma_ln", 0.4}}}},
      {"samples", 64},
      {"seed", 3},
      {"adaptive", {{"half_width", 1e-6}, {"initial_samples", 8}}}};
  u["max_cases"] = 4000;
  RunOptions o;
  o.output_dir = (campaign_test::temp_dir("adaptive-sigterm") / "out").string();
  o.quiet = true;
  o.threads = 1;
  bool sent = false;
  o.on_case_stored = [&](std::size_t finished, std::size_t to_run) {
    if (!sent && finished == to_run) {  // the first stage's last case: the signal lands between the stages
      sent = true;
      std::raise(SIGTERM);
    }
  };
  CHECK(run_campaign_cli(u, o) == 3);
  CHECK(sent);
  // The stage in hand keeps its cases (its post-run checks wait for --resume); no other stage began.
  json first = u;
  first["uncertain"].erase("adaptive");
  first["uncertain"]["samples"] = 8;
  const std::string stored = campaign_test::sqlite_text(fs::path(o.output_dir) / "results.sqlite", "SELECT COUNT(*) FROM cases");
  CHECK(stored == std::to_string(count_cases(parse_campaign(first))));
  // --resume continues the study where it stopped.
  o.on_case_stored = nullptr;
  o.resume = true;
  CHECK(run_campaign_cli(u, o) == 1);
  const json r = json::parse(campaign_test::read_file(fs::path(o.output_dir) / "summary.json"));
  CHECK(r["uncertainty"]["samples"] == 64);
}

TEST_CASE("SIGTERM after the last case starts no post-run rerun: interrupted, and --resume finishes", "[campaigns][hostile]") {
  json c = resonance_campaign(0.01);
  c["convergence"] = true;  // the governing case rerun with dt/2 and halved elements: post-run work
  RunOptions o;
  o.output_dir = (campaign_test::temp_dir("sigterm-after-cases") / "out").string();
  o.quiet = true;
  o.threads = 1;
  bool sent = false;
  o.on_case_stored = [&](std::size_t finished, std::size_t to_run) {
    if (!sent && finished == to_run) {
      sent = true;
      std::raise(SIGTERM);
    }
  };
  CHECK(run_campaign_cli(c, o) == 3);
  CHECK(sent);
  CHECK(!fs::exists(fs::path(o.output_dir) / "summary.json"));  // no verdict from a run told to stop
  o.on_case_stored = nullptr;
  o.resume = true;
  const int status = run_campaign_cli(c, o);
  CHECK((status == 0 || status == 1));
  const json s = json::parse(campaign_test::read_file(fs::path(o.output_dir) / "summary.json"));
  CHECK(s.contains("convergence"));
}
