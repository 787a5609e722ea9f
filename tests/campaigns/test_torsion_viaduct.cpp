// A viaduct of decks with torsion (issue 40 on issue 39's chains): the checks a single deck with torsion
// makes — the over-damped torsional modes, L/600 read under the loaded track, the deck twist and n_T — made
// per deck of the chain; and a track model with an interaction group on a deck with torsion (issue 40).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "campaign_helpers.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/procedure/guards.hpp"
#include "eurocode/checks.hpp"
#include "helpers.hpp"
#include "prepared.hpp"

using namespace viaduct;
using json = nlohmann::json;

namespace {

// Two decks of the example double-track deck's section (examples/double_track_torsion.json: EI 3.8e10,
// 15 000 kg/m, I_p 150 000 kg·m²/m, tracks at ±2.35 m, bare, ζ 1 %, Rayleigh at bending modes 1 and 3):
// deck 1 of 25 m with its GJ (n_T = 6 Hz), deck 2 of 20 m torsionally soft, n_T = (1/2L)·√(GJ/I_p) = 2.5 Hz
// with GJ = (2·20·2.5)²·150 000 = 1.5e9 N·m², far below its n0 = 4·(25/20)² = 6.25 Hz.
constexpr double tv_L1 = 25.0, tv_L2 = 20.0, tv_GJ1 = 1.35e10, tv_GJ2 = 1.5e9, tv_Ip = 150000.0, tv_e = 2.35;

json torsion_viaduct() {
  const json d1 = {{"spans_m", {tv_L1}},
                   {"EI_Nm2", 3.8e10},
                   {"mass_kg_per_m", 15000},
                   {"GJ_Nm2", tv_GJ1},
                   {"torsional_inertia_kgm2_per_m", tv_Ip}};
  json d2 = d1;
  d2["spans_m"] = {tv_L2};
  d2["GJ_Nm2"] = tv_GJ2;
  return {{"schema", "viaduct-campaign/1"},
          {"name", "two decks with torsion"},
          {"bridge",
           {{"decks", {d1, d2}},
            {"joint_gap_m", 0.1},
            {"damping_ratio", 0.01},
            {"element_m", 0.5},
            {"rayleigh_modes", {1, 3}},
            {"tracks", {{{"eccentricity_m", -tv_e}}, {{"eccentricity_m", tv_e}}}},
            {"deck_width_m", 12.0}}},
          // One coach's axle loads (a short passage): the checks read here are static or modal.
          {"trains", {{{"name", "coach"}, {"solver", "moving_forces"}, {"trains", {{{"train", "manchester"}}}}}}},
          {"speeds", {{"kmh", {195}}}},
          {"checks", {{"deck", "ballasted"}, {"line_speed_kmh", 180}}},
          {"convergence", false},
          {"speed_refinement", false}};
}

// One deck of it as a single-deck campaign (its checks made and verified in test_tracks.cpp).
json torsion_deck_alone(int d) {
  json c = torsion_viaduct();
  const json deck = c["bridge"]["decks"][static_cast<std::size_t>(d)];
  c["bridge"].erase("decks");
  c["bridge"].erase("joint_gap_m");
  for (auto it = deck.begin(); it != deck.end(); ++it) c["bridge"][it.key()] = it.value();
  return c;
}

json without_torsion(json c) {
  for (auto& d : c["bridge"]["decks"])
    for (const char* k : {"GJ_Nm2", "torsional_inertia_kgm2_per_m"}) d.erase(k);
  c["bridge"].erase("tracks");
  c["bridge"].erase("deck_width_m");
  return c;
}

// Hand: the mid-span reading w + e·φ of a simply supported deck on fork supports under LM71 (4 × 250 kN at
// 1.6 m, 80 kN/m beyond 0.8 m of the outer axles) on the track at e, its first axle at a (EN 1991-2 6.3.2).
// At mid-span w per unit load at a ≤ L/2 is a(3L² − 4a²)/(48 EI), φ·e per unit load e²·a/(2 GJ) (symmetric
// in a ↔ L − a); the uniform load's share over [0, b] integrates them: (3L²b²/2 − b⁴)/(48 EI), e² b²/(4 GJ).
double lm71_midspan_under_track(double L, double EI, double GJ, double e, double a) {
  const double P = 250e3, q = 80e3;
  auto inf = [&](double x) {
    if (x <= 0 || x >= L) return 0.0;
    const double s = std::min(x, L - x);
    return s * (3 * L * L - 4 * s * s) / (48 * EI) + e * e * s / (2 * GJ);
  };
  auto part = [&](double b) {  // ∫ over [0, b] of the half influence line, b ≤ L/2
    b = std::clamp(b, 0.0, L / 2);
    return (1.5 * L * L * b * b - b * b * b * b) / (48 * EI) + e * e * b * b / (4 * GJ);
  };
  double r = 0.0;
  for (double o : {0.0, 1.6, 3.2, 4.8}) r += P * inf(a + o);
  const double l = a - 0.8, rr = a + 4.8 + 0.8;  // the uniform load outside [l, rr], which holds mid-span
  return r + q * (part(l) + part(L - rr));
}

// Its maximum over the train's placements (the twist's line is a tent, so the worst puts an axle right at
// mid-span, not the train centred: the uniform load's gap then sits lower on it).
double lm71_midspan_worst(double L, double EI, double GJ, double e) {
  double best = 0.0;
  for (double a = L / 2 - 4.8; a <= L / 2 + 1e-9; a += 1e-3) best = std::max(best, lm71_midspan_under_track(L, EI, GJ, e, a));
  return best;
}

double number(const json* v, const char* key) {
  REQUIRE(v);
  return (*v)[key].get<double>();
}

}  // namespace

TEST_CASE("A viaduct with torsion: a deck's over-damped torsional mode is found on it, with its own fit",
          "[campaigns][torsion][viaduct]") {
  const campaigns::Campaign c = campaigns::parse_campaign(torsion_viaduct());
  const auto p = campaigns::prepare(c);
  const auto over = campaigns::rayleigh_overdamped_modes(*p);
  // Hand: deck 2 alone, bare, fitted at its bending modes 1 and 3, f1 = (π/2L²)·√(EI/m), f3 = 9 f1:
  // ζ(f) = ζ (f1 f3 / f + f) / (f1 + f3) at f = n_T = 2.5 Hz, 2.29 ζ > 2 ζ. Deck 1's 6 Hz mode under its
  // 4 and 36 Hz fit gets 0.75 ζ: not over-damped.
  const double f1 = M_PI / (2 * tv_L2 * tv_L2) * std::sqrt(3.8e10 / 15000.0), f3 = 9 * f1;
  const double nT = std::sqrt(tv_GJ2 / tv_Ip) / (2 * tv_L2);
  const double zeta = 0.01 * (f1 * f3 / nT + nT) / (f1 + f3);
  std::vector<campaigns::OverdampedMode> torsional;
  std::copy_if(over.begin(), over.end(), std::back_inserter(torsional), [](const auto& m) { return m.torsional; });
  REQUIRE(torsional.size() == 1);
  CHECK(torsional[0].deck == 1);
  CHECK(torsional[0].frequency_hz == Approx(nT).epsilon(5e-3));
  CHECK(torsional[0].damping_ratio == Approx(zeta).epsilon(1e-2));
  // The same deck as a single-deck campaign finds the same mode with the same ζ (one deck: deck −1).
  const campaigns::Campaign one = campaigns::parse_campaign(torsion_deck_alone(1));
  const auto single = campaigns::rayleigh_overdamped_modes(*campaigns::prepare(one));
  REQUIRE(single.size() == 1);
  CHECK(single[0].deck == -1);
  CHECK(single[0].damping_ratio == Approx(torsional[0].damping_ratio).epsilon(1e-9));
  // Deck 1 stiff enough: none on the viaduct of two such decks.
  json stiff = torsion_viaduct();
  stiff["bridge"]["decks"][1]["GJ_Nm2"] = tv_GJ1;
  const campaigns::Campaign cs = campaigns::parse_campaign(stiff);
  const auto none = campaigns::rayleigh_overdamped_modes(*campaigns::prepare(cs));
  CHECK(std::none_of(none.begin(), none.end(), [](const auto& m) { return m.torsional; }));
}

// Three campaigns of two 1-speed, 2-case moving-force runs: about 3 s of CPU.
TEST_CASE("A viaduct with torsion: L/600 under the loaded track, the deck twist and n_T per deck",
          "[campaigns][torsion][viaduct]") {
  const json s = campaign_test::run(torsion_viaduct(), "torsion-viaduct");
  const json flat = campaign_test::run(without_torsion(torsion_viaduct()), "torsion-viaduct-planar");
  const json alone2 = campaign_test::run(torsion_deck_alone(1), "torsion-viaduct-deck2");
  REQUIRE(s.is_object());
  REQUIRE(flat.is_object());
  REQUIRE(alone2.is_object());
  const campaigns::Campaign c = campaigns::parse_campaign(torsion_viaduct());

  // L/600 (EN 1990 A2.4.4.2.3(1)) of each deck, read under the loaded track at mid-span, by hand × Φ3 or Φ2
  // (its own L_Φ = L) × α; above the planar viaduct's (its axis, bending alone).
  const double L[2] = {tv_L1, tv_L2}, GJ[2] = {tv_GJ1, tv_GJ2}, x_mid[2] = {tv_L1 / 2, tv_L1 + 0.1 + tv_L2 / 2};
  for (int d = 0; d < 2; ++d) {
    const std::string id = "bridge/deck" + std::to_string(d + 1) + "/vertical_deflection";
    const json* w = campaign_test::verdict(s, id);
    const double Phi =
        c.checks.maintenance == eurocode::TrackMaintenance::careful ? eurocode::phi_2(L[d]) : eurocode::phi_3(L[d]);
    const double hand = Phi * c.checks.lm71_alpha * lm71_midspan_worst(L[d], 3.8e10, GJ[d], tv_e);
    const double axis = number(campaign_test::verdict(flat, id), "value");
    INFO("deck " << d + 1 << ": axis " << axis << " m, under the track " << number(w, "value") << " m, hand " << hand);
    CHECK(number(w, "value") == Approx(hand).epsilon(2e-3));
    CHECK(number(w, "value") > 1.1 * axis);
    CHECK((*w)["governing"]["x_m"].get<double>() == Approx(x_mid[d]));  // on the line's axis
    CHECK((*w)["note"].get<std::string>().find("governs under track") != std::string::npos);
  }
  // Deck 2's is that of deck 2 alone as a single-deck campaign.
  CHECK(number(campaign_test::verdict(s, "bridge/deck2/vertical_deflection"), "value") ==
        Approx(number(campaign_test::verdict(alone2, "bridge/vertical_deflection"), "value")).epsilon(1e-9));

  // The deck twist (EN 1990 A2.4.4.2.2): each deck's, deck 2's that of deck 2 alone, the viaduct's the worst.
  const double t1 = number(campaign_test::verdict(s, "bridge/deck1/deck_twist"), "value");
  const double t2 = number(campaign_test::verdict(s, "bridge/deck2/deck_twist"), "value");
  CHECK(t2 == Approx(number(campaign_test::verdict(alone2, "deck_twist"), "value")).epsilon(1e-9));
  CHECK(t2 > t1);  // GJ 9 × smaller
  CHECK(number(campaign_test::verdict(s, "deck_twist"), "value") == t2);
  CHECK((*campaign_test::verdict(s, "bridge/deck2/deck_twist"))["limit"] == 3.0);  // t2, 120 < V <= 200 km/h

  // n_T per deck against 1.2 × its own n0: (1/2L)·√(GJ/I_p), 6 and 2.5 Hz.
  const json* f1 = campaign_test::verdict(s, "bridge/deck1/torsional_frequency");
  const json* f2 = campaign_test::verdict(s, "bridge/deck2/torsional_frequency");
  CHECK(number(f1, "value") == Approx(std::sqrt(tv_GJ1 / tv_Ip) / (2 * tv_L1)).epsilon(5e-3));
  CHECK(number(f2, "value") == Approx(std::sqrt(tv_GJ2 / tv_Ip) / (2 * tv_L2)).epsilon(5e-3));
  CHECK(number(f2, "limit") == Approx(1.2 * c.deck_n0_hz[1]));

  // The over-damped torsional mode of deck 2 is warned about, named with its deck, and the deck acceleration
  // cannot pass.
  bool warned = false;
  for (const auto& w : s["warnings"])
    warned = warned || w["message"].get<std::string>().find("deck 2 (alone) its torsional mode") != std::string::npos;
  CHECK(warned);
  CHECK((*campaign_test::verdict(s, "deck_acceleration"))["status"] != "pass");
}

// A track model (zhai2004) and an interaction group on a deck with torsion, which only bench rows ran: a 15 m
// deck, one coach at one speed on each track in turn, 1 m elements; about 1 s of CPU for both campaigns.
TEST_CASE("A track model and an interaction group on a deck with torsion: complete, the loaded track above the axis",
          "[campaigns][torsion][interaction]") {
  const json root = json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "interaction on a deck with torsion",
 "bridge": {"mass_includes_track": false, "spans_m": [15.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 12000, "damping_ratio": 0.01,
            "element_m": 1.0, "GJ_Nm2": 4.0e9, "torsional_inertia_kgm2_per_m": 100000,
            "tracks": [{"eccentricity_m": -2.35}, {"eccentricity_m": 2.35}], "deck_width_m": 12.0},
 "track": {"preset": "zhai2004", "approach_m": 10, "after_m": 10},
 "interaction_solver": {"dt_s": 0.0002},
 "trains": [{"name": "ia", "interaction": true, "trains": ["manchester"], "speeds": {"kmh": [150]}}],
 "checks": {"line_speed_kmh": 160},
 "convergence": false, "speed_refinement": false
})");
  const json s = campaign_test::run(root, "torsion-interaction");
  json flat_root = root;
  for (const char* k : {"GJ_Nm2", "torsional_inertia_kgm2_per_m", "tracks", "deck_width_m"}) flat_root["bridge"].erase(k);
  const json flat = campaign_test::run(flat_root, "torsion-interaction-planar");
  REQUIRE(s.is_object());
  REQUIRE(flat.is_object());
  CHECK(s["complete"] == true);
  CHECK(s["n_cases"] == 2);  // each track loaded in turn
  CHECK(s["n_finished"] == 2);
  CHECK(s["n_failed"] == 0);
  CHECK(s["n_diverged"] == 0);
  REQUIRE(s["cells"].size() == 2);
  auto stat = [](const json& cell, const std::string& name) {
    REQUIRE(cell["metrics"].contains(name));
    return cell["metrics"][name]["statistic"].get<double>();
  };
  const json& c0 = s["cells"][0];
  const json& c1 = s["cells"][1];
  REQUIRE(c0["group"] == "ia@track0");
  const double loaded = stat(c0, "a_filtered_ms2@x=7.5"), other = stat(c0, "a_filtered_ms2@x=7.5,track=1");
  const double axis = stat(flat["cells"][0], "a_filtered_ms2@x=7.5");
  INFO("under the loaded track " << loaded << ", under the other " << other << ", the planar deck's axis " << axis << " m/s2");
  CHECK(std::isfinite(loaded));
  CHECK(loaded > 0.0);
  // The axis's ẅ is the mean of the two tracks' ẅ ± e·φ̈ (tracks at ±e, a linear filter), so max |axis| is at
  // most (loaded + other)/2: the loaded track above the other one is above its own deck's axis, and above the
  // planar deck's (the same bending without the torque).
  CHECK(loaded > 1.2 * other);
  CHECK(loaded > 1.5 * axis);  // measured 0.371 against 0.128 m/s² (the other track 0.201)
  // Tracks at ±2.35 m on a symmetric deck: track 1 loaded mirrors track 0 loaded.
  REQUIRE(c1["group"] == "ia@track1");
  CHECK(stat(c1, "a_filtered_ms2@x=7.5") == Approx(loaded).epsilon(1e-9));
  CHECK(stat(c1, "a_filtered_ms2@x=7.5,track=0") == Approx(other).epsilon(1e-9));
  // The deck acceleration verdict (the largest over sections and tracks read) names its loaded track; the
  // dynamic twist is recorded.
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(v);
  CHECK((*v)["value"].get<double>() >= loaded);
  CHECK((*v)["governing"].contains("loaded_track"));
  CHECK(campaign_test::verdict(s, "deck_twist_dynamic") != nullptr);
}

// Issue 40: the uncertain runs on a deck of two tracks, each run's groups once per loaded track.
TEST_CASE("Uncertain parameters on a deck of two tracks: each run's groups per loaded track, its own polar moment",
          "[campaigns][torsion][uncertain]") {
  json root = json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "uncertain on a double-track deck",
 "bridge": {"mass_includes_track": true, "spans_m": [15.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01,
            "element_m": 1.0, "GJ_Nm2": 4.0e9, "torsional_inertia_kgm2_per_m": 150000,
            "tracks": [{"eccentricity_m": -1.0}, {"eccentricity_m": 3.0}], "deck_width_m": 12.0},
 "track": {"preset": "zhai2004", "approach_m": 10, "after_m": 10},
 "trains": [{"name": "coach", "solver": "moving_forces", "trains": [{"train": "manchester"}], "speeds": {"kmh": [150]}}],
 "checks": {"line_speed_kmh": 160},
 "convergence": false, "speed_refinement": false,
 "uncertain": {"parameters": [{"pointer": "/track/ballast_mass_kg", "distribution": "uniform", "min": 150, "max": 450}],
               "samples": 2}
})");
  const campaigns::Campaign c = campaigns::parse_campaign(root);
  REQUIRE(c.uncertain.runs.size() == 2);
  std::vector<std::string> names;
  for (const auto& g : c.groups) names.push_back(g.name);
  CHECK(names == std::vector<std::string>{"coach@track0", "coach@track1", "coach@u0@track0", "coach@u0@track1", "coach@u1@track0",
                                          "coach@u1@track1"});
  for (std::size_t r = 0; r < 2; ++r) {
    // Each run is the campaign with its values: its loaded track k's bridge is that campaign's own (the given
    // polar moment less the run's track mass × e_k², mass_includes_track), not the nominal track mass's.
    const campaigns::Campaign rc = campaigns::parse_campaign(campaigns::campaign_of_run(root, c.uncertain, r, ""));
    for (int k = 0; k < 2; ++k) {
      const campaigns::TrainGroup& g = c.groups[2 + 2 * r + static_cast<std::size_t>(k)];
      CHECK(g.run == static_cast<int>(r));
      CHECK(g.loaded_track == k);
      const BridgeInput b = campaigns::track_bridge(c, g.variant, k);
      const double e = k == 0 ? -1.0 : 3.0;
      CHECK(b.loaded_track == k);
      CHECK(b.torsional_inertia_kgm2_per_m.at(0) == Approx(150000 - rc.track_mass_on_deck_kg_per_m * e * e).epsilon(1e-12));
      CHECK(b.torsional_inertia_kgm2_per_m.at(0) == Approx(campaigns::track_bridge(rc, 0, k).torsional_inertia_kgm2_per_m.at(0)));
    }
    CHECK(rc.track_mass_on_deck_kg_per_m != c.track_mass_on_deck_kg_per_m);  // the ballast's mass was sampled
  }
}

// Its responses: each run's deck acceleration the largest over both loaded tracks, as that run's campaign alone
// (one time step for all: an uncertain study's is its stiffest run's).
TEST_CASE("Uncertain runs on a deck of two tracks: each run's deck acceleration over both loaded tracks",
          "[campaigns][torsion][uncertain]") {
  json root = json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "uncertain EI on a bare double-track deck",
 "bridge": {"spans_m": [15.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01,
            "element_m": 1.0, "GJ_Nm2": 4.0e9, "torsional_inertia_kgm2_per_m": 150000,
            "tracks": [{"eccentricity_m": -1.0}, {"eccentricity_m": 3.0}], "deck_width_m": 12.0},
 "solver": {"dt_s": 0.0001},
 "trains": [{"name": "coach", "solver": "moving_forces", "trains": [{"train": "manchester"}], "speeds": {"kmh": [150]}}],
 "checks": {"line_speed_kmh": 160},
 "convergence": false, "speed_refinement": false,
 "uncertain": {"parameters": [{"pointer": "/bridge/EI_Nm2", "distribution": "uniform", "min": 1.5e10, "max": 2.5e10}],
               "samples": 2}
})");
  const json s = campaign_test::run(root, "torsion-uncertain");
  REQUIRE(s.is_object());
  CHECK(s["complete"] == true);
  CHECK(s["n_cases"] == 6);  // 2 tracks × (nominal + 2 runs)
  const json& deck = s["uncertainty"]["checks"][0];
  REQUIRE(deck["responses"].size() == 2);
  const campaigns::Campaign c = campaigns::parse_campaign(root);
  for (std::size_t r = 0; r < 2; ++r) {
    const json alone =
        campaign_test::run(campaigns::campaign_of_run(root, c.uncertain, r, ""), "torsion-uncertain-run" + std::to_string(r));
    REQUIRE(alone.is_object());
    // Its cells' largest deck acceleration over sections and the tracks read (a response is the cases' own,
    // before any post-run rerun), each track loaded in turn: the larger with the track at e = 3 m loaded.
    double largest[2] = {0.0, 0.0};
    for (const auto& cell : alone["cells"]) {
      const int k = cell["group"] == "coach@track1" ? 1 : 0;
      for (auto it = cell["metrics"].begin(); it != cell["metrics"].end(); ++it)
        if (it.key().rfind("a_filtered_ms2@", 0) == 0) largest[k] = std::max(largest[k], it.value()["statistic"].get<double>());
    }
    INFO("run " << r << ": track 0 loaded " << largest[0] << ", track 1 loaded " << largest[1] << " m/s2");
    CHECK(largest[1] > largest[0]);
    CHECK(deck["responses"][r].get<double>() == Approx(std::max(largest[0], largest[1])).epsilon(1e-12));
  }
}
