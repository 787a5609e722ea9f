// Issue 39 item 3: the default sections (quarter points, mid-spans, every support inside a deck) and the
// design load effects of EN 1991-2 Eq. (6.15) in summary.json, against a hand computation from the run's own
// stored dynamic and static maxima.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "campaign_helpers.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/store/store.hpp"
#include "eurocode/checks.hpp"
#include "helpers.hpp"

using namespace viaduct;
using json = nlohmann::json;

namespace {
// 2 × 25 m continuous (EI 40 GN·m², as tests/eurocode/test_static_load_models.cpp), HSLM-A1 on the modal solver.
json continuous_deck() {
  return {{"schema", "viaduct-campaign/1"},
          {"name", "design load effects"},
          {"bridge",
           {{"spans_m", {25.0, 25.0}},
            {"continuity", "continuous"},
            {"EI_Nm2", 4.0e10},
            {"mass_kg_per_m", 15000},
            {"damping_ratio", 0.01},
            {"element_m", 0.5}}},
          {"trains", {{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}, {"speeds", {{"kmh", {200, 250}}}}}}},
          {"checks", {{"deck", "ballasted"}, {"line_speed_kmh", 200}}},
          {"convergence", false}};
}

// The store campaign_test::run(…, name) left (temp_dir(name) would empty the folder).
std::filesystem::path dle_run_store(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("viaduct-campaign-tests-" + std::to_string(::getpid())) / name / "out" /
         "results.sqlite";
}

// Every row of a store's design_load_effects table (issue 39: the SQLite side of Eq. 6.15), keyed by
// "kind deck x_m", each column as SQLite returns it (a number, a text or null).
std::map<std::string, json> stored_design_rows(const std::filesystem::path& db) {
  std::map<std::string, json> rows;
  sqlite3* h = nullptr;
  REQUIRE(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  REQUIRE(sqlite3_prepare_v2(h, "SELECT * FROM design_load_effects", -1, &st, nullptr) == SQLITE_OK);
  while (sqlite3_step(st) == SQLITE_ROW) {
    json r = json::object();
    for (int i = 0; i < sqlite3_column_count(st); ++i) {
      const std::string name = sqlite3_column_name(st, i);
      switch (sqlite3_column_type(st, i)) {
        case SQLITE_INTEGER: r[name] = static_cast<long long>(sqlite3_column_int64(st, i)); break;
        case SQLITE_FLOAT: r[name] = sqlite3_column_double(st, i); break;
        case SQLITE_NULL: r[name] = nullptr; break;
        default: r[name] = reinterpret_cast<const char*>(sqlite3_column_text(st, i)); break;
      }
    }
    const std::string key = r["kind"].get<std::string>() + " " + std::to_string(r["deck"].get<long long>()) + " " +
                            json(r["x_m"].get<double>()).dump();
    CHECK(rows.count(key) == 0);  // one row per deck and section / support
    rows[key] = r;
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return rows;
}

// The store's design_load_effects rows are summary.json's values, member for member (the doubles exactly,
// as both are written from the same numbers), one row for each section and support of every deck.
void check_store_design_rows(const std::filesystem::path& db, const json& dle) {
  const std::map<std::string, json> rows = stored_design_rows(db);
  std::size_t n = 0;
  auto same = [](const json& stored, const json& o, const char* k) {
    INFO(k);
    const json want = o.is_object() && o.contains(k) ? o[k] : json();
    if (want.is_boolean()) CHECK(stored == (want.get<bool>() ? 1 : 0));
    else if (want.is_number()) CHECK(stored.get<double>() == want.get<double>());
    else CHECK(stored == want);
  };
  for (const json& deck : dle["decks"]) {
    const std::string d = std::to_string(deck["deck"].get<int>());
    for (const json& sec : deck["sections"]) {
      const std::string key = "section " + d + " " + json(sec["x_m"].get<double>()).dump();
      INFO(key);
      REQUIRE(rows.count(key) == 1);
      const json& r = rows.at(key);
      same(r["design_moment_Nm"], sec["design"], "moment_Nm");
      same(r["moment_governed_by"], sec["design"], "moment_governed_by");
      same(r["design_shear_N"], sec["design"], "shear_N");
      same(r["shear_governed_by"], sec["design"], "shear_governed_by");
      same(r["models_moment_Nm"], sec, "static_moment_Nm");
      same(r["models_shear_N"], sec["design"], "shear_static_models_N");
      same(r["status"], sec, "status");
      CHECK(r["design_reaction_max_N"].is_null());
      CHECK(r["design_moment_Nm"].is_number());  // these campaigns' groups record every section
      ++n;
    }
    for (const json& sup : deck["supports"]) {
      const std::string key = "support " + d + " " + json(sup["x_m"].get<double>()).dump();
      INFO(key);
      REQUIRE(rows.count(key) == 1);
      const json& r = rows.at(key);
      same(r["design_reaction_max_N"], sup["design"], "reaction_max_N");
      same(r["reaction_max_governed_by"], sup["design"], "reaction_max_governed_by");
      same(r["design_reaction_min_N"], sup["design"], "reaction_min_N");
      same(r["reaction_min_governed_by"], sup["design"], "reaction_min_governed_by");
      same(r["uplift"], sup["design"], "uplift");
      same(r["models_reaction_max_N"], sup, "reaction_max_N");
      same(r["models_reaction_min_N"], sup, "reaction_min_N");
      same(r["permanent_reaction_N"], sup, "permanent_reaction_N");
      same(r["bearing_net_min_N"], sup["bearing_uplift"], "net_min_N");
      same(r["bearing_uplift"], sup["bearing_uplift"], "uplift");
      CHECK(r["status"] == "info");
      CHECK(r["design_moment_Nm"].is_null());
      ++n;
    }
  }
  CHECK(rows.size() == n);
  CHECK(campaigns::store_damage(db).empty());  // every row sealed
}
}  // namespace

TEST_CASE("Default sections: quarter points, mid-spans and the pier of a continuous deck, user sections as given",
          "[campaigns][sections][design_load_effects]") {
  const campaigns::Campaign c = campaigns::parse_campaign(continuous_deck());
  const std::vector<double> expected{6.25, 12.5, 18.75, 25.0, 31.25, 37.5, 43.75};
  REQUIRE(c.outputs.sections_m.size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(c.outputs.sections_m[k] == Approx(expected[k]));
  // A simple span: no support inside it.
  json simple = continuous_deck();
  simple["bridge"]["spans_m"] = {20.0};
  simple["bridge"].erase("continuity");
  CHECK(campaigns::parse_campaign(simple).outputs.sections_m == std::vector<double>{5.0, 10.0, 15.0});
  // An intermediate elastic bearing the user gave is a section; the end bearings are not.
  json bearing = continuous_deck();
  bearing["bridge"]["supports"] = {{{"x_m", 0.0}, {"vertical", "rigid"}, {"rotational", "free"}},
                                   {{"x_m", 25.0}, {"vertical", 2e9}, {"rotational", "free"}},
                                   {{"x_m", 50.0}, {"vertical", "rigid"}, {"rotational", "free"}}};
  const campaigns::Campaign cb = campaigns::parse_campaign(bearing);
  CHECK(std::count(cb.outputs.sections_m.begin(), cb.outputs.sections_m.end(), 25.0) == 1);
  CHECK(std::count(cb.outputs.sections_m.begin(), cb.outputs.sections_m.end(), 0.0) == 0);
  // Given sections stay as given.
  json given = continuous_deck();
  given["outputs"] = {{"sections_m", {12.5}}};
  CHECK(campaigns::parse_campaign(given).outputs.sections_m == std::vector<double>{12.5});
}

TEST_CASE("Eq. 6.15 design moments of a small campaign against a hand computation from its own stored maxima",
          "[campaigns][design_load_effects][eq615]") {
  const json s = campaign_test::run(continuous_deck(), "design-load-effects");
  REQUIRE(s.contains("design_load_effects"));
  const json& dle = s["design_load_effects"];
  CHECK(dle["status"] == "info");
  REQUIRE(dle["decks"].size() == 1);
  const json& d = dle["decks"][0];
  CHECK(d["load_models"] == json({"LM71", "SW/0"}));  // a continuous deck: SW/0; no heavy traffic: no SW/2
  const double L = 25.0, Phi = eurocode::phi_3(L);    // the campaign's L_Φ: the longest span; standard maintenance
  CHECK(d["Phi"].get<double>() == Approx(Phi));
  REQUIRE(d["sections"].size() == 7);
  // The pier: Φ3 × the closed-form characteristic hogging moments (tests/eurocode/test_static_load_models.cpp).
  const json& pier = d["sections"][3];
  CHECK(pier["x_m"].get<double>() == Approx(25.0));
  CHECK(pier["static"]["LM71"]["hogging_moment_Nm"].get<double>() == Approx(Phi * 7398.88e3).epsilon(2e-3));
  CHECK(pier["static"]["SW/0"]["hogging_moment_Nm"].get<double>() == Approx(Phi * 8253.20e3).epsilon(2e-3));
  CHECK(pier["static_moment_from"] == "SW/0");
  // The trains' side by hand from summary.json dynamic_factors: (1 + φ'dyn + φ''/2)·M_stat, φ'' of EN 1991-2
  // Annex C: α = min(v/22, 1), φ'' = α/100·(56 e^{−(L/10)²} + 50 (L n0/80 − 1) e^{−(L/20)²}), at least 0.
  const json& df = s["dynamic_factors"][0];
  const double n0 = df["n0_hz"].get<double>();
  auto phi2 = [&](std::size_t k) {
    const double v = df["speeds_kmh"][k].get<double>() / 3.6, a = std::min(v / 22.0, 1.0);
    return std::max(0.0,
                    a / 100 * (56 * std::exp(-(L / 10) * (L / 10)) + 50 * (L * n0 / 80 - 1) * std::exp(-(L / 20) * (L / 20))));
  };
  for (const json& sec : d["sections"]) {
    const double x = sec["x_m"].get<double>();
    double trains = 0.0, trains_V = 0.0;
    for (const json& t : df["trains"])
      for (const json& ts : t["sections"]) {
        if (std::abs(ts["x_m"].get<double>() - x) > 1e-9) continue;
        for (std::size_t k = 0; k < df["speeds_kmh"].size(); ++k) {
          if (!ts["phi_dyn_M"][k].is_number()) continue;
          const double pp = phi2(k);
          trains = std::max(trains, (1 + ts["phi_dyn_M"][k].get<double>() + pp / 2) * ts["static_M_Nm"].get<double>());
          // Issue 39 item 3: the shear as the moment, from phi_dyn_V and static_V_N.
          REQUIRE(ts["phi_dyn_V"][k].is_number());
          trains_V = std::max(trains_V, (1 + ts["phi_dyn_V"][k].get<double>() + pp / 2) * ts["static_V_N"].get<double>());
        }
      }
    REQUIRE(sec["trains_shear"].is_object());
    CHECK(sec["trains_shear"]["shear_N"].get<double>() == Approx(trains_V).epsilon(1e-9));
    CHECK(sec["design"]["shear_N"].get<double>() ==
          Approx(std::max(trains_V, sec["design"]["shear_static_models_N"].get<double>())).epsilon(1e-12));
    REQUIRE(sec["trains"].is_object());
    CHECK(sec["trains"]["moment_Nm"].get<double>() == Approx(trains).epsilon(1e-9));
    double statics = 0.0;
    for (const json& m : sec["static"])
      statics = std::max({statics, m["sagging_moment_Nm"].get<double>(), m["hogging_moment_Nm"].get<double>()});
    CHECK(sec["design"]["moment_Nm"].get<double>() == Approx(std::max(trains, statics)).epsilon(1e-12));
    CHECK(sec["status"] == "info");
  }
  // The end bearings lift under LM71 on the far span: Φ3 × 171.0 kN (closed form).
  REQUIRE(d["supports"].size() == 3);
  CHECK(d["supports"][0]["static"]["LM71"]["reaction_min_N"].get<double>() == Approx(-Phi * 170.955e3).epsilon(2e-3));
  CHECK(d["supports"][0]["uplift"] == true);
  // Issue 39 item 3: the design reactions by hand from dynamic_factors' supports: the largest, and the
  // smallest where the train's static reaction is an uplift (the end bearings: HSLM-A1 on the far span).
  for (std::size_t j = 0; j < 3; ++j) {
    const json& sup = d["supports"][j];
    double R_max = 0.0, R_min = 0.0;
    for (const json& t : df["trains"]) {
      const json& ts = t["supports"][j];
      CHECK(ts["x_m"].get<double>() == Approx(sup["x_m"].get<double>()));
      for (std::size_t k = 0; k < df["speeds_kmh"].size(); ++k) {
        REQUIRE(ts["phi_dyn_R_max"][k].is_number());
        CHECK(std::abs(ts["phi_dyn_R_max"][k].get<double>()) < 1.0);
        R_max = std::max(R_max, (1 + ts["phi_dyn_R_max"][k].get<double>() + phi2(k) / 2) * ts["static_R_max_N"].get<double>());
        if (ts["phi_dyn_R_min"][k].is_number())
          R_min = std::min(R_min, (1 + ts["phi_dyn_R_min"][k].get<double>() + phi2(k) / 2) * ts["static_R_min_N"].get<double>());
      }
      if (j != 1) CHECK(ts["static_R_min_N"].get<double>() < 0);  // the end bearings lift under the train
    }
    REQUIRE(sup["design"].is_object());
    CHECK(sup["trains_max"]["reaction_N"].get<double>() == Approx(R_max).epsilon(1e-9));
    CHECK(sup["design"]["reaction_max_N"].get<double>() ==
          Approx(std::max(R_max, sup["reaction_max_N"].get<double>())).epsilon(1e-12));
    CHECK(sup["design"]["reaction_min_N"].get<double>() ==
          Approx(std::min(R_min, sup["reaction_min_N"].get<double>())).epsilon(1e-12));
    CHECK(sup["design"]["uplift"] == (j != 1));
    // The bearing uplift against the permanent load: g × 15 000 kg/m on 2 × 25 m continuous, 3/8 qL at the ends,
    // 10/8 qL at the pier (closed form), plus the most unfavourable traffic minimum (design or dynamic).
    const double q = 15000 * 9.81, R_g = (j == 1 ? 10.0 / 8 : 3.0 / 8) * q * 25.0;
    CHECK(sup["permanent_reaction_N"].get<double>() == Approx(R_g).epsilon(1e-6));
    double traffic = std::min(0.0, sup["design"]["reaction_min_N"].get<double>());
    for (const json& t : df["trains"])
      for (const json& m : t["supports"][j]["dynamic_R_min_N"]) traffic = std::min(traffic, m.get<double>());
    const json& up = sup["bearing_uplift"];
    CHECK(up["traffic_min_N"].get<double>() == Approx(traffic).epsilon(1e-12));
    CHECK(up["net_min_N"].get<double>() == Approx(sup["permanent_reaction_N"].get<double>() + traffic).epsilon(1e-12));
    CHECK(up["uplift"] == false);  // the end bearings' −Φ·171 kN against 3/8 qL = 1 380 kN
  }
  CHECK(dle["bearing_uplift"]["status"] == "info");
  CHECK(dle["bearing_uplift"]["uplift"] == false);
  CHECK(dle["bearing_uplift"]["worst"]["x_m"].get<double>() != Approx(25.0));  // an end bearing, not the pier
  // The Eq. 6.15 verdict stays informative (.ci/run's contract).
  const json* eq = campaign_test::verdict(s, "hslm/dynamic_factor_eq_6_15_moment");
  REQUIRE(eq);
  CHECK((*eq)["status"] == "info");
  // The design values in results.sqlite (issue 39 item 3): summary.json's, row for row.
  check_store_design_rows(dle_run_store("design-load-effects"), dle);
}

TEST_CASE("checks.heavy_traffic adds SW/2 (not x alpha) and leaves every other campaign's hash alone",
          "[campaigns][design_load_effects]") {
  const campaigns::Campaign plain = campaigns::parse_campaign(continuous_deck());
  json heavy = continuous_deck();
  heavy["checks"]["heavy_traffic"] = true;
  const campaigns::Campaign h = campaigns::parse_campaign(heavy);
  CHECK(h.checks.heavy_traffic);
  CHECK(h.hash != plain.hash);
  heavy["checks"]["heavy_traffic"] = false;
  CHECK(campaigns::parse_campaign(heavy).hash == plain.hash);
  heavy["checks"]["heavy_traffic"] = "yes";
  CHECK(campaign_test::pointer_of(heavy) == "/checks/heavy_traffic");
}

namespace {
// A 25 m and a 20 m simply supported deck (0.1 m joint) under HSLM-A1 on the modal solver (each deck alone).
json two_deck_viaduct() {
  const json deck = {{"spans_m", {25.0}}, {"EI_Nm2", 4.0e10}, {"mass_kg_per_m", 15000}};
  json v = continuous_deck();
  v["bridge"] = {{"decks", {deck, deck}}, {"joint_gap_m", 0.1}, {"damping_ratio", 0.01}, {"element_m", 0.5}};
  v["bridge"]["decks"][1]["spans_m"] = {20.0};
  v["trains"][0]["speeds"] = {{"kmh", {200, 266}}};
  return v;
}

// The trains' side of Eq. (6.15) at x by hand from one summary.json dynamic_factors entry: the largest
// (1 + φ'dyn + φ''/2)·M_stat over its trains and speeds, φ'' of EN 1991-2 Annex C with L and n0; 0 if none.
double trains_moment_by_hand(const json& df, double x, double L, double n0) {
  double trains = 0.0;
  for (const json& t : df["trains"])
    for (const json& ts : t["sections"]) {
      if (std::abs(ts["x_m"].get<double>() - x) > 1e-9) continue;
      for (std::size_t k = 0; k < df["speeds_kmh"].size(); ++k) {
        if (!ts["phi_dyn_M"][k].is_number()) continue;
        const double v = df["speeds_kmh"][k].get<double>() / 3.6, a = std::min(v / 22.0, 1.0);
        const double pp = std::max(
            0.0, a / 100 * (56 * std::exp(-(L / 10) * (L / 10)) + 50 * (L * n0 / 80 - 1) * std::exp(-(L / 20) * (L / 20))));
        trains = std::max(trains, (1 + ts["phi_dyn_M"][k].get<double>() + pp / 2) * ts["static_M_Nm"].get<double>());
      }
    }
  return trains;
}
// The same for any effect of a train entry's list ("sections" or "supports"): the most unfavourable
// (1 + φ'dyn + φ''/2)·S_stat (the largest; `smallest`: the most negative where S_stat < 0); 0 if none.
double trains_effect_by_hand(const json& df, const char* list, const char* phi_key, const char* stat_key, double x, double L,
                             double n0, bool smallest) {
  double best = 0.0;
  for (const json& t : df["trains"])
    for (const json& ts : t[list]) {
      if (std::abs(ts["x_m"].get<double>() - x) > 1e-9) continue;
      const double stat = ts[stat_key].get<double>();
      if (smallest ? !(stat < 0) : !(stat > 0)) continue;
      for (std::size_t k = 0; k < df["speeds_kmh"].size(); ++k) {
        if (!ts[phi_key][k].is_number()) continue;
        const double v = df["speeds_kmh"][k].get<double>() / 3.6, a = std::min(v / 22.0, 1.0);
        const double pp = std::max(
            0.0, a / 100 * (56 * std::exp(-(L / 10) * (L / 10)) + 50 * (L * n0 / 80 - 1) * std::exp(-(L / 20) * (L / 20))));
        const double value = (1 + ts[phi_key][k].get<double>() + pp / 2) * stat;
        best = smallest ? std::min(best, value) : std::max(best, value);
      }
    }
  return best;
}
}  // namespace

TEST_CASE("A viaduct's design moments, shear and reactions per deck: its own sections, supports, L_Phi and n0, by hand",
          "[campaigns][design_load_effects][eq615][viaduct]") {
  const campaigns::Campaign c = campaigns::parse_campaign(two_deck_viaduct());
  const json s = campaign_test::run(two_deck_viaduct(), "design-load-effects-viaduct");
  const json& df = s["dynamic_factors"][0];
  // Each deck's own n0 (its φ''), as the campaign's deck_n0_hz: the 20 m deck's is 1.56 × the 25 m deck's.
  REQUIRE(df["deck_n0_hz"].size() == 2);
  CHECK(df["deck_n0_hz"][0].get<double>() == Approx(c.deck_n0_hz[0]).epsilon(1e-9));
  CHECK(df["deck_n0_hz"][1].get<double>() == Approx(c.deck_n0_hz[1]).epsilon(1e-9));
  const json& decks = s["design_load_effects"]["decks"];
  REQUIRE(decks.size() == 2);
  int formed = 0;
  for (int d = 0; d < 2; ++d) {
    const double L = d == 0 ? 25.0 : 20.0, n0 = c.deck_n0_hz[static_cast<std::size_t>(d)];
    CHECK(decks[d]["Phi"].get<double>() == Approx(eurocode::phi_3(L)));  // the deck's own L_Φ
    REQUIRE(decks[d]["sections"].size() == 3);
    for (const json& sec : decks[d]["sections"]) {
      const double x = sec["x_m"].get<double>();
      CHECK(campaigns::deck_of(c.bridge, x) == d);
      const double trains = trains_moment_by_hand(df, x, L, n0);
      REQUIRE(trains > 0);
      REQUIRE(sec["trains"].is_object());
      CHECK(sec["trains"]["moment_Nm"].get<double>() == Approx(trains).epsilon(1e-9));
      // The other deck's n0 gives another φ'' (it is the deck's own that is taken).
      CHECK(trains_moment_by_hand(df, x, L, c.deck_n0_hz[static_cast<std::size_t>(1 - d)]) != Approx(trains).epsilon(1e-6));
      double statics = 0.0;
      for (const json& m : sec["static"])
        statics = std::max({statics, m["sagging_moment_Nm"].get<double>(), m["hogging_moment_Nm"].get<double>()});
      CHECK(sec["design"]["moment_Nm"].get<double>() == Approx(std::max(trains, statics)).epsilon(1e-12));
      CHECK(sec["status"] == "info");
      // The design shear as the moment, from phi_dyn_V with the deck's own L_Φ and n0.
      const double trains_V = trains_effect_by_hand(df, "sections", "phi_dyn_V", "static_V_N", x, L, n0, false);
      REQUIRE(trains_V > 0);
      REQUIRE(sec["trains_shear"].is_object());
      CHECK(sec["trains_shear"]["shear_N"].get<double>() == Approx(trains_V).epsilon(1e-9));
      CHECK(sec["design"]["shear_N"].get<double>() ==
            Approx(std::max(trains_V, sec["design"]["shear_static_models_N"].get<double>())).epsilon(1e-12));
      ++formed;
    }
    // Each deck's two bearings: the chain's supports 2d and 2d + 1 (the cases store the chain's index),
    // their design reactions by hand from the deck's own entries.
    REQUIRE(decks[d]["supports"].size() == 2);
    for (const json& sup : decks[d]["supports"]) {
      const double x = sup["x_m"].get<double>();
      const double R_max = trains_effect_by_hand(df, "supports", "phi_dyn_R_max", "static_R_max_N", x, L, n0, false);
      REQUIRE(R_max > 0);
      REQUIRE(sup["design"].is_object());
      CHECK(sup["trains_max"]["reaction_N"].get<double>() == Approx(R_max).epsilon(1e-9));
      CHECK(sup["design"]["reaction_max_N"].get<double>() ==
            Approx(std::max(R_max, sup["reaction_max_N"].get<double>())).epsilon(1e-12));
      // A simply supported deck: no static uplift, the design minimum is the models' (none: 0).
      CHECK(sup["trains_min"].is_null());
      CHECK(sup["design"]["uplift"] == false);
      // Its bearing uplift: g·m·L/2 against the trains' dynamic minimum (the free vibration after the train).
      CHECK(sup["permanent_reaction_N"].get<double>() == Approx(15000 * 9.81 * L / 2).epsilon(1e-9));
      double traffic = 0.0;
      for (const json& t : df["trains"])
        for (const json& ts : t["supports"])
          if (std::abs(ts["x_m"].get<double>() - x) < 1e-9)
            for (const json& m : ts["dynamic_R_min_N"]) traffic = std::min(traffic, m.get<double>());
      CHECK(traffic < 0);  // the deck rebounds: the live load's reaction turns negative
      CHECK(sup["bearing_uplift"]["traffic_min_N"].get<double>() == Approx(traffic).epsilon(1e-12));
      CHECK(sup["bearing_uplift"]["net_min_N"].get<double>() == Approx(15000 * 9.81 * L / 2 + traffic).epsilon(1e-9));
      ++formed;
    }
  }
  CHECK(formed == 10);
  // The deck's support entries read the chain's stored reactions: (1 + φ'dyn)·R_stat is the cell's R_max_N at
  // that support and speed (deck 2's first bearing is the chain's support 2, not the deck's own 0).
  int read = 0;
  for (const json& sup : df["trains"][0]["supports"]) {
    const int k = sup["support"].get<int>();
    CHECK(campaigns::deck_of(c.bridge, sup["x_m"].get<double>()) == sup["deck"].get<int>() - 1);
    for (const json& cell : s["cells"])
      for (std::size_t v = 0; v < df["speeds_kmh"].size(); ++v)
        if (cell["band"] == "smooth" && cell["speed_kmh"] == df["speeds_kmh"][v]) {
          const double stored = cell["metrics"]["R_max_N@support=" + std::to_string(k)]["statistic"].get<double>();
          CHECK((1 + sup["phi_dyn_R_max"][v].get<double>()) * sup["static_R_max_N"].get<double>() ==
                Approx(stored).epsilon(1e-9));
          ++read;
        }
  }
  CHECK(read == 4 * 2);
  // The design values in results.sqlite, per deck (issue 39 item 3): summary.json's, row for row.
  check_store_design_rows(dle_run_store("design-load-effects-viaduct"), s["design_load_effects"]);
}

TEST_CASE("The design_load_effects table is rewritten at every export, never appended, and its rows are sealed",
          "[campaigns][design_load_effects][store]") {
  const campaigns::Campaign c = campaigns::parse_campaign(continuous_deck());
  const std::filesystem::path dir = campaign_test::temp_dir("design-load-effects-store");
  const json sec = {{"x_m", 12.5},
                    {"static_moment_Nm", 2.0e6},
                    {"design",
                     {{"moment_Nm", 3.0e6},
                      {"moment_governed_by", "hslm/A1"},
                      {"shear_N", 4.0e5},
                      {"shear_governed_by", "LM71 x Phi"},
                      {"shear_static_models_N", 3.5e5}}},
                    {"status", "info"}};
  const json sup = {{"x_m", 0.0},
                    {"reaction_max_N", 9.0e5},
                    {"reaction_min_N", -1.0e5},
                    {"permanent_reaction_N", 1.4e6},
                    {"bearing_uplift", {{"net_min_N", 1.3e6}, {"uplift", false}}},
                    {"design", nullptr},
                    {"note", "n"}};
  json dle = {{"decks", {{{"deck", 1}, {"sections", {sec}}, {"supports", {sup}}}}}};
  {
    campaigns::Store store(dir, c, 0, false);
    store.record_export(json::object(), json::array(), json(), dle);
    store.record_export(json::object(), json::array(), json(), dle);  // a resume's or a merge's export again
  }
  const std::filesystem::path db = dir / "results.sqlite";
  CHECK(campaign_test::sqlite_text(db, "SELECT COUNT(*) FROM design_load_effects") == "2");
  CHECK(campaign_test::sqlite_double(db, "SELECT design_moment_Nm FROM design_load_effects WHERE kind = 'section'") == 3.0e6);
  CHECK(campaign_test::sqlite_text(db, "SELECT status FROM design_load_effects WHERE kind = 'support'") == "not_checked");
  CHECK(campaign_test::sqlite_text(db, "SELECT design_reaction_max_N IS NULL FROM design_load_effects WHERE kind = 'support'") ==
        "1");
  CHECK(campaign_test::sqlite_double(db, "SELECT bearing_net_min_N FROM design_load_effects WHERE kind = 'support'") == 1.3e6);
  CHECK(campaigns::store_damage(db).empty());
  // A changed design value is damage, named by its row.
  CHECK(campaign_test::exec_sql(db, "UPDATE design_load_effects SET design_moment_Nm = 3.1e6 WHERE kind = 'section'").empty());
  CHECK(campaigns::store_damage(db).find("table design_load_effects, row section, 1, 12.5: wrong checksum") != std::string::npos);
  // An export without the design values (a stopped run) leaves no stale rows.
  CHECK(campaign_test::exec_sql(db, "DELETE FROM design_load_effects").empty());
  {
    campaigns::Store store(dir, c, 0, false);
    store.record_export(json::object(), json::array(), json(), dle);
    store.record_export(json::object(), json::array());
  }
  CHECK(campaign_test::sqlite_text(db, "SELECT COUNT(*) FROM design_load_effects") == "0");
}

TEST_CASE("Issue 39 item 3: FE and modal groups record the same dynamic shear and reactions, and both reach Eq. 6.15",
          "[campaigns][design_load_effects][shear]") {
  json c = continuous_deck();
  c["trains"].push_back(
      {{"name", "fe"}, {"solver", "moving_forces"}, {"trains", {"HSLM-A1"}}, {"speeds", {{"kmh", {200, 250}}}}});
  const json s = campaign_test::run(c, "design-shear-fe");
  // The same cases by two formulations (FE nodal equilibrium with inertia and damping; the modal solver's
  // influence lines plus its modal series), the same bare deck: within 3 % (the modal truncation at the
  // EN cut-off, the FE time step).
  std::map<std::string, double> modal, fe;
  for (const json& cell : s["cells"])
    for (const auto& [name, m] : cell["metrics"].items())
      if (name.rfind("V_N@", 0) == 0 || name.rfind("R_max_N@", 0) == 0)
        (cell["group"] == "hslm" ? modal : fe)[name + "/" + cell["speed_kmh"].dump()] = m["statistic"].get<double>();
  REQUIRE(modal.size() == 2 * (7 + 3));
  REQUIRE(fe.size() == modal.size());
  double worst = 0.0;
  for (const auto& [key, value] : modal) {
    INFO(key);
    CHECK(fe.at(key) == Approx(value).epsilon(0.03));
    worst = std::max(worst, std::abs(fe.at(key) / value - 1));
  }
  WARN("FE against modal, V and R_max: worst difference " << worst * 100 << " %");
  // The FE group's φ'dyn over its own static references, and its design values formed.
  const json& dfe = s["dynamic_factors"][1];
  REQUIRE(dfe["group"] == "fe");
  for (const json& ts : dfe["trains"][0]["sections"]) CHECK(ts["phi_dyn_V"][0].is_number());
  for (const json& sup : dfe["trains"][0]["supports"]) CHECK(sup["phi_dyn_R_max"][0].is_number());
  for (const json& sec : s["design_load_effects"]["decks"][0]["sections"]) CHECK(sec["design"]["shear_N"].is_number());
  for (const json& sup : s["design_load_effects"]["decks"][0]["supports"]) CHECK(sup["design"].is_object());
}
