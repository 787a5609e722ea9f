// The `viaduct` command line: the file contracts of issue 2 (summary.json keys, history.csv header),
// exit statuses, and bad input refused with the JSON pointer, nothing half-written.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Run {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("viaduct-cli-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Run viaduct(const std::string& args) {
  const fs::path d = scratch("run");
  const std::string cmd = std::string(VIADUCT_EXE) + " " + args + " >" + (d / "out").string() + " 2>" + (d / "err").string();
  const int raw = std::system(cmd.c_str());
  Run r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(d / "out");
  r.err = slurp(d / "err");
  return r;
}

std::string example(const std::string& name) { return std::string(VIADUCT_SOURCE_DIR) + "/examples/" + name; }

fs::path write_json(const fs::path& dir, const std::string& name, const json& j) {
  const fs::path p = dir / name;
  std::ofstream(p) << j.dump(1);
  return p;
}

}  // namespace

TEST_CASE("viaduct simulate writes summary.json and history.csv with the contracted keys", "[apps][cli]") {
  const fs::path out = scratch("bare");
  const Run r = viaduct("simulate " + example("skidtrask_bare_bridge.json") + " -o " + out.string());
  REQUIRE(r.status == 0);
  const json s = json::parse(slurp(out / "summary.json"));
  for (const char* key : {"dofs", "steps", "dt_s", "sections"}) CHECK(s.contains(key));
  CHECK(s["time_integration"]["scheme"] == "newmark");  // moving forces: the trapezoidal rule by default
  CHECK(s["time_integration"]["newmark_gamma"] == 0.5);
  REQUIRE(s["sections"].size() == 1);
  for (const char* key : {"x_m", "max_abs_displacement_m", "max_abs_acceleration_ms2", "max_abs_bending_moment_Nm"})
    CHECK(s["sections"][0].contains(key));
  // Static sanity: the deflection exceeds the one of the heaviest axle alone, P L³/48EI.
  CHECK(s["sections"][0]["max_abs_displacement_m"].get<double>() > 195e3 * std::pow(36.0, 3) / (48 * 1.722e11));
  std::ifstream h(out / "history.csv");
  std::string header;
  std::getline(h, header);
  CHECK(header.rfind("t_s,", 0) == 0);
  CHECK(header.find("a_ms2@x=18") != std::string::npos);
  // No temporary files left behind (atomic writes).
  for (const auto& e : fs::directory_iterator(out)) {
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
    CHECK(e.path().filename().string().find("viaduct-tmp") == std::string::npos);  // input/output_safety.hpp's names
  }
}

TEST_CASE("viaduct simulate with a multibody train reports the vehicles", "[apps][cli][interaction]") {
  const fs::path dir = scratch("vbi");
  json m = json::parse(slurp(example("skidtrask_ice2_interaction.json")));
  m["train"] = {{"name", "two coaches"}, {"vehicles", {{{"preset", "ICE2_coach"}, {"repeat", 2}}}}};
  m["outputs"] = {{"sections_m", {18.0}}, {"vehicles", {1}}, {"wheels", {0, 7}}};
  const Run r = viaduct("simulate " + write_json(dir, "m.json", m).string() + " -o " + (dir / "out").string());
  REQUIRE(r.status == 0);
  const json s = json::parse(slurp(dir / "out" / "summary.json"));
  CHECK(s["analysis"] == "interaction");
  REQUIRE(s["vehicles"].size() == 2);
  for (const char* key :
       {"name", "max_abs_body_acceleration_ms2", "max_abs_bogie_acceleration_ms2", "min_contact_force_N", "max_contact_force_N"})
    CHECK(s["vehicles"][0].contains(key));
  // Contact forces bracket the static wheel load of an ICE 2 coach (≈ 112 kN).
  CHECK(s["vehicles"][0]["min_contact_force_N"].get<double>() < 112e3);
  CHECK(s["vehicles"][0]["max_contact_force_N"].get<double>() > 110e3);
  CHECK(s["contact_loss"]["occurred"] == false);
  // The scheme it ran with: the interaction default, Bossak with ρ∞ = 0.9 (docs/interaction.md).
  CHECK(s["time_integration"]["scheme"] == "bossak");
  CHECK(s["time_integration"]["rho_infinity"] == 0.9);
  CHECK(s["time_integration"]["newmark_gamma"].get<double>() == Approx(0.5 + 1.0 / 19));
  std::ifstream h(dir / "out" / "history.csv");
  std::string header;
  std::getline(h, header);
  CHECK(header.find("body_a_ms2@vehicle=1") != std::string::npos);
  CHECK(header.find("contact_N@wheel=7") != std::string::npos);
}

TEST_CASE("Bad MODEL.json exits 2 naming the JSON pointer and writes nothing", "[apps][cli][input]") {
  const fs::path dir = scratch("bad");
  json m = json::parse(slurp(example("skidtrask_bare_bridge.json")));
  m["bridge"]["EI_Nm2"] = -1;
  const fs::path out = dir / "out";
  const Run r = viaduct("simulate " + write_json(dir, "m.json", m).string() + " -o " + out.string());
  CHECK(r.status == 2);
  CHECK(r.err.find("/bridge/EI_Nm2") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "summary.json"));

  m = json::parse(slurp(example("skidtrask_bare_bridge.json")));
  m["outputs"]["sections_m"] = {40.0};  // off the 36 m bridge
  const Run off = viaduct("simulate " + write_json(dir, "m2.json", m).string() + " -o " + out.string());
  CHECK(off.status == 2);
  CHECK(off.err.find("/outputs/sections_m/0") != std::string::npos);

  std::ofstream(dir / "broken.json") << "{\"bridge\": ";
  CHECK(viaduct("simulate " + (dir / "broken.json").string() + " -o " + out.string()).status == 2);
  CHECK(viaduct("simulate /no/such/file.json -o " + out.string()).status == 2);
  CHECK(viaduct("no-such-command").status == 2);
}

TEST_CASE("viaduct simulate given a campaign says to use viaduct run with exit 2", "[apps][cli][input]") {
  // Issue 38: it said "/train: expected …".
  const fs::path dir = scratch("simulate-campaign");
  const Run r = viaduct("simulate " + example("smoke.json") + " -o " + (dir / "out").string());
  CHECK(r.status == 2);
  CHECK(r.err.find("this is a campaign, use viaduct run") != std::string::npos);
  CHECK(r.err.find("input error at /schema") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "summary.json"));
  json c = json::parse(slurp(example("smoke.json")));
  c.erase("schema");  // no schema: its "trains" array says so
  const Run t = viaduct("simulate " + write_json(dir, "c.json", c).string() + " -o " + (dir / "out").string());
  CHECK(t.status == 2);
  CHECK(t.err.find("input error at /trains: found a campaign") != std::string::npos);
}

TEST_CASE("viaduct run prints a check not made with its reason and units in one spelling", "[apps][cli][run]") {
  // Issue 38: speed_range not_checked printed "limit 0"; units were m/s^2 on the terminal, m/s² in the report.
  const fs::path dir = scratch("not-checked");
  const json c = {{"schema", "viaduct-campaign/1"},
                  {"name", "no line speed"},
                  {"bridge", {{"spans_m", {25.0}}, {"EI_Nm2", 1.6e11}, {"mass_kg_per_m", 20000}, {"damping_ratio", 0.01}}},
                  {"trains", {{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A9"}}}}},
                  {"speeds", {{"kmh", {200, 250}}}},
                  {"convergence", false}};
  const Run r = viaduct("run " + write_json(dir, "c.json", c).string() + " -o " + (dir / "out").string() + " --no-report");
  INFO(r.out << r.err);
  REQUIRE(r.status != 2);
  const std::size_t at = r.out.find("  speed_range ");
  REQUIRE(at != std::string::npos);
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  CHECK(line.find("not_checked") != std::string::npos);
  CHECK(line.find("limit        -") != std::string::npos);
  CHECK(line.find("no checks.line_speed_kmh") != std::string::npos);
  CHECK(r.out.find("m/s²") != std::string::npos);
  CHECK(r.out.find("m/s^2") == std::string::npos);
}

TEST_CASE("viaduct modes prints frequencies as JSON, with a parked train and a sweep", "[apps][cli][modes]") {
  const Run r = viaduct("modes " + example("skidtrask_ice2_interaction.json") + " -n 3 --train-at-m 25 --sweep-m 0,40,20");
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["frequencies_hz"].size() == 3);
  CHECK(j["frequencies_hz"][0].get<double>() == Approx(3.86).margin(0.01));  // seed §3
  CHECK(j["bridge_alone_frequencies_hz"][0].get<double>() > j["frequencies_hz"][0].get<double>());
  // The modal groups' bridge (deck + track mass) has the track model's n0 (issue 17).
  CHECK(j["modal_groups_frequencies_hz"][0].get<double>() == Approx(j["frequencies_hz"][0].get<double>()).epsilon(0.005));
  CHECK(j["track_mass_on_deck_kg_per_m"].get<double>() > 0);
  const double parked = j["parked"]["first_bridge_frequency_hz"].get<double>();
  CHECK(parked < j["frequencies_hz"][0].get<double>());
  CHECK(parked > j["parked"]["fryba_concentrated_mass_hz"].get<double>());
  CHECK(j["sweep"].size() == 3);
}

// Issue 40: on a deck with torsion and a track model the modal groups' modes are listed too, bending and
// torsional each labelled, per loaded track; the same from MODEL.json and from a campaign of the same deck.
TEST_CASE("viaduct modes lists the modal groups' bending and torsional modes on a deck with torsion",
          "[apps][cli][modes][torsion]") {
  const fs::path dir = scratch("modes-torsion");
  const double L = 25.0, EI = 3.8e10, mu = 15000, GJ = 1.35e10, Ip = 150000;
  const std::vector<double> e = {-2.35, 1.0};  // unequal: each loaded track's m·e² differs
  const json bridge = {{"spans_m", {L}},
                       {"EI_Nm2", EI},
                       {"mass_kg_per_m", mu},
                       {"damping_ratio", 0.01},
                       {"element_m", 0.5},
                       {"mass_includes_track", false},
                       {"GJ_Nm2", GJ},
                       {"torsional_inertia_kgm2_per_m", Ip},
                       {"tracks", {{{"eccentricity_m", e[0]}}, {{"eccentricity_m", e[1]}}}}};
  json model = {{"bridge", bridge}, {"track", {{"preset", "zhai2004"}}}};
  model["bridge"]["loaded_track"] = 1;
  const Run m = viaduct("modes " + write_json(dir, "model.json", model).string() + " -n 4");
  INFO(m.err);
  REQUIRE(m.status == 0);
  const json jm = json::parse(m.out);
  // The modal deck of track k (campaigns::modal_track_bridge): mass μ + m_track, polar moment I_p + m_track·e_k²,
  // bending and torsion uncoupled on it: f_1 = (π/2L²)·√(EI/μ'), f_T,j = (j/2L)·√(GJ/I_p') (simply supported,
  // fork supports), the torsional ones on the 0.5 m mesh of linear elements with a consistent mass exactly
  // ω_h² = (6/h²)(GJ/I_p')(1 − cos κ)/(2 + cos κ), κ = jπh/L (tests/engine/test_torsion.cpp), the bending
  // ones (Hermite elements) within 1e-3 of the continuous j²·f_1 up to the cut-off.
  const double mt = jm["track_mass_on_deck_kg_per_m"].get<double>();
  REQUIRE(mt > 0);
  const double f_bending = M_PI / (2 * L * L) * std::sqrt(EI / (mu + mt)), h = 0.5;
  auto f_torsion = [&](int j, double ek) {
    const double kappa = j * M_PI * h / L;
    return std::sqrt(6 / (h * h) * GJ / (Ip + mt * ek * ek) * (1 - std::cos(kappa)) / (2 + std::cos(kappa))) / (2 * M_PI);
  };
  // The loaded track's (1) n lowest, labelled: f_1, f_T1, f_T2, then the second bending mode 4·f_1.
  REQUIRE(jm["modal_groups_frequencies_hz"].size() == 4);
  CHECK(jm["modal_groups_mode_kinds"] == json::array({"bending", "torsional", "torsional", "bending"}));
  CHECK(jm["modal_groups_frequencies_hz"][0].get<double>() == Approx(f_bending).epsilon(1e-4));
  CHECK(jm["modal_groups_frequencies_hz"][1].get<double>() == Approx(f_torsion(1, e[1])).epsilon(1e-8));
  CHECK(jm["modal_groups_frequencies_hz"][2].get<double>() == Approx(f_torsion(2, e[1])).epsilon(1e-8));
  CHECK(jm["modal_groups_frequencies_hz"][3].get<double>() == Approx(4 * f_bending).epsilon(1e-3));
  // Per track, what its modal basis keeps up to the EN cut-off max(30 Hz, 1.5 n0, max(n3, n3,T)).
  REQUIRE(jm["modal_groups_tracks"].size() == 2);
  for (int k = 0; k < 2; ++k) {
    const json& t = jm["modal_groups_tracks"][k];
    INFO("track " << k);
    CHECK(t["eccentricity_m"].get<double>() == e[k]);
    const double cutoff = std::max({30.0, 1.5 * f_bending, 9 * f_bending, f_torsion(3, e[k])});
    CHECK(t["en_cutoff_hz"].get<double>() == Approx(cutoff).epsilon(1e-3));
    REQUIRE(t["frequencies_hz"].size() == t["mode_kinds"].size());
    int bending = 0, torsional = 0;
    for (std::size_t i = 0; i < t["frequencies_hz"].size(); ++i) {
      const double f = t["frequencies_hz"][i].get<double>();
      CHECK(f <= t["en_cutoff_hz"].get<double>() * (1 + 1e-12));
      if (t["mode_kinds"][i] == "bending") {
        ++bending;
        CHECK(f == Approx(bending * bending * f_bending).epsilon(1e-3));
      } else {
        ++torsional;
        CHECK(f == Approx(f_torsion(torsional, e[k])).epsilon(1e-8));
      }
    }
    CHECK(bending == 3);  // 1, 4, 9 f_1 ≤ 9 f_1
    int below = 0;        // every torsional mode up to the cut-off kept
    while (f_torsion(below + 1, e[k]) <= t["en_cutoff_hz"].get<double>() * (1 + 1e-9)) ++below;
    CHECK(torsional == below);
  }
  CHECK(jm["modal_groups_tracks"][0]["frequencies_hz"][1].get<double>() <
        jm["modal_groups_tracks"][1]["frequencies_hz"][1].get<double>());  // |e_0| > |e_1|: more polar moment
  // A campaign of the same deck (deck_width_m, its key, read there): the campaign's own modal decks, the same
  // lists bit for bit; its modal groups' track 0 first.
  json campaign = {{"schema", "viaduct-campaign/1"},
                   {"name", "modes of a deck with torsion"},
                   {"bridge", bridge},
                   {"track", {{"preset", "zhai2004"}}},
                   {"trains", {{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}}}},
                   {"speeds", {{"kmh", {200}}}}};
  campaign["bridge"]["deck_width_m"] = 12.0;
  campaign["bridge"]["bridge_type"] = "prestressed_concrete";
  const Run c = viaduct("modes " + write_json(dir, "campaign.json", campaign).string() + " -n 4");
  INFO(c.err);
  REQUIRE(c.status == 0);
  const json jc = json::parse(c.out);
  CHECK(jc["modal_groups_tracks"] == jm["modal_groups_tracks"]);
  CHECK(jc["modal_groups_frequencies_hz"][1].get<double>() == Approx(f_torsion(1, e[0])).epsilon(1e-8));
  CHECK(jc["frequencies_hz"] != jm["frequencies_hz"]);  // the track model's: track 0 loaded, not track 1
  // The campaign's deck checked as the campaign is: a track off the deck refused at its pointer.
  campaign["bridge"]["deck_width_m"] = 5.0;
  const Run off = viaduct("modes " + write_json(dir, "off.json", campaign).string() + " -n 4");
  CHECK(off.status == 2);
  CHECK(off.err.find("input error at /bridge/tracks/0/eccentricity_m") != std::string::npos);
  // The bare example (no track: no modal-group list) is read too, as its campaign reads it: n_T = 6 Hz; a
  // campaign's deck width on a planar deck refused as the campaign refuses it.
  const Run bare = viaduct("modes " + example("double_track_torsion.json") + " -n 2");
  INFO(bare.err);
  REQUIRE(bare.status == 0);
  CHECK(json::parse(bare.out)["torsional_frequencies_hz"][0].get<double>() == Approx(6.0).epsilon(1e-3));
  json flat = json::parse(slurp(example("hslm_design_check.json")));
  flat["bridge"]["deck_width_m"] = 12.0;
  const Run width = viaduct("modes " + write_json(dir, "flat.json", flat).string() + " -n 2");
  CHECK(width.status == 2);
  CHECK(width.err.find("input error at /bridge/deck_width_m") != std::string::npos);
  // A planar deck: no labels, no per-track lists (its output as before).
  const Run planar = viaduct("modes " + example("skidtrask_ice2_interaction.json") + " -n 2");
  REQUIRE(planar.status == 0);
  const json jp = json::parse(planar.out);
  CHECK(jp.contains("modal_groups_frequencies_hz"));
  CHECK_FALSE(jp.contains("modal_groups_mode_kinds"));
  CHECK_FALSE(jp.contains("modal_groups_tracks"));
}

TEST_CASE("viaduct demo runs the embedded default campaign end to end", "[apps][cli][demo]") {
  const fs::path out = scratch("demo");
  const Run r = viaduct("demo -o " + out.string() + " --threads 2");
  REQUIRE(r.status == 0);  // every check of the default campaign passes
  for (const char* f : {"summary.json", "cases.csv", "results.sqlite", "campaign.json", "report.html"})
    CHECK(fs::exists(out / f));
  const json s = json::parse(slurp(out / "summary.json"));
  bool deck = false;
  for (const auto& v : s["verdicts"]) deck = deck || v["id"] == "deck_acceleration";
  CHECK(deck);
  CHECK(r.out.find("deck_acceleration") != std::string::npos);
  // Running it again continues the same campaign: nothing to do, the same summary.
  REQUIRE(viaduct("demo -o " + out.string() + " --threads 1").status == 0);
  json again = json::parse(slurp(out / "summary.json")), first = s;
  REQUIRE(again.contains("provenance"));
  CHECK(again["provenance"]["threads"] == 1);  // the second run's own provenance
  again.erase("provenance");
  first.erase("provenance");
  CHECK(again == first);
}

TEST_CASE("viaduct trains lists the HSLM-A trains and the multibody presets", "[apps][cli][trains]") {
  const Run r = viaduct("trains --json");
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out);
  int hslm = 0;
  for (const auto& t : j["trains"])
    if (t["name"].get<std::string>().rfind("HSLM-A", 0) == 0) ++hslm;
  CHECK(hslm == 10);
  bool ice2 = false;
  for (const auto& t : j["multibody_trains"]) ice2 = ice2 || (t["name"] == "ICE2" && t["axles"] == 56);
  CHECK(ice2);
  for (const auto& t : j["trains"]) CHECK(t.contains("source_status"));
  // The table lists ICE2 once, with both its models, and says each source's status in words.
  const Run table = viaduct("trains");
  REQUIRE(table.status == 0);
  std::size_t n_ice2 = 0;
  for (std::size_t at = table.out.find("\nICE2 "); at != std::string::npos; at = table.out.find("\nICE2 ", at + 1)) ++n_ice2;
  CHECK(n_ice2 == 1);
  CHECK(table.out.find("axles + multibody") != std::string::npos);
  CHECK(table.out.find("confirmed by two independent sources") != std::string::npos);
}

TEST_CASE("An unknown command is named as such, exit 2", "[apps][cli]") {
  const Run r = viaduct("frobnicate x");
  CHECK(r.status == 2);
  CHECK(r.err.find("viaduct: unknown command \"frobnicate\", expected one of: simulate") != std::string::npos);
}

TEST_CASE("viaduct profile writes a reproducible profile and refuses bad specs", "[apps][cli][psd]") {
  const fs::path dir = scratch("profile");
  const std::string spec = example("profile_german_D1.json");
  REQUIRE(viaduct("profile " + spec + " -o " + (dir / "a.csv").string()).status == 0);
  REQUIRE(viaduct("profile " + spec + " -o " + (dir / "b.csv").string()).status == 0);
  CHECK(slurp(dir / "a.csv") == slurp(dir / "b.csv"));  // same seed and realisation: same bytes
  CHECK(slurp(dir / "a.csv").rfind("x_m,z_m", 0) == 0);
  json bad = json::parse(slurp(spec));
  bad["length_m"] = -5;
  const Run r = viaduct("profile " + write_json(dir, "bad.json", bad).string() + " -o " + (dir / "c.csv").string());
  CHECK(r.status == 2);
  CHECK(r.err.find("/length_m") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "c.csv"));
}

TEST_CASE("viaduct init writes a valid starter campaign and refuses bad options with exit 2", "[apps][cli][init]") {
  const fs::path dir = scratch("init");
  const std::string file = (dir / "bridge.json").string();
  fs::remove(file);
  const std::string base = "init -o " + file +
                           " --spans 20,22.5 --continuity continuous --mass 18000 --bridge-type prestressed_concrete "
                           "--line-speed 250";
  const Run ok = viaduct(base + " --n0 5.2");
  INFO(ok.out + ok.err);
  REQUIRE(ok.status == 0);
  const json c = json::parse(slurp(file));
  CHECK(c["bridge"]["damping_ratio"] == 0.01);  // EN 1991-2 Table 6.6, prestressed, L >= 20 m
  CHECK(c["bridge"]["element_m"] == 0.5);       // the largest of at most 1 m dividing 20 and 22.5 m
  // Issue 38: what the bridge is and what its mass holds, said in the campaign.
  CHECK(c["bridge"]["bridge_type"] == "prestressed_concrete");
  CHECK(c["bridge"]["mass_includes_track"] == true);
  CHECK(c["bridge"]["continuity"] == "continuous");
  CHECK_FALSE(c["bridge"].contains("damping_source"));  // Table 6.6 itself: no source needed
  // EI from n0 of the actual two-span deck (its FE modes), not of the longest span alone: the continuous
  // deck is stiffer, so a smaller EI gives the same n0.
  const double L = 22.5, m = 18000, n0 = 5.2;
  const double EI_simple = m * std::pow(2 * n0 * L * L / M_PI, 2);
  CHECK(c["bridge"]["EI_Nm2"].get<double>() < 0.95 * EI_simple);
  CHECK(ok.out.find("first bending mode (its FE modes) is n0 = 5.2 Hz") != std::string::npos);
  const json deck = c["bridge"];  // as init wrote it: viaduct modes reads a campaign's bridge
  const Run modes = viaduct("modes " + write_json(dir, "deck.json", json{{"bridge", deck}}).string() + " -n 1");
  INFO(modes.err);
  REQUIRE(modes.status == 0);
  CHECK(json::parse(modes.out)["frequencies_hz"][0].get<double>() == Approx(n0).epsilon(1e-4));
  // Damping in one place: the modal group takes the bridge's.
  for (const auto& g : c["trains"]) CHECK_FALSE(g.contains("modal"));
  // Complete: a line speed, and a comfort group — a library train with passenger coaches, with interaction,
  // on a track model, from the line speed to 1.2 × it, its passenger coaches recorded.
  CHECK(c["checks"]["line_speed_kmh"] == 250.0);
  REQUIRE(c["trains"].size() == 2);
  const json& comfort = c["trains"][1];
  CHECK(comfort["interaction"] == true);
  CHECK(comfort["trains"] == json::array({"ICE2"}));
  CHECK(comfort["speeds"]["kmh"].front() == 250.0);
  CHECK(comfort["speeds"]["kmh"].back() == 300.0);
  CHECK(c["track"]["preset"] == "zhai2004");
  CHECK(c["outputs"]["vehicles"] == json::array({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));  // not the power cars 0, 13
  CHECK(c["interaction_solver"]["dt_s"].get<double>() <= 0.2 * 0.2 / (300 / 3.6));          // ν ≤ 0.2 on 0.2 m rail elements
  // An existing file, both EI and n0, an unknown bridge type: refused, the file unchanged.
  const std::string before = slurp(file);
  const Run exists = viaduct(base + " --n0 5.2");
  CHECK(exists.status == 2);
  CHECK(exists.err.find("input error at -o: found an existing") != std::string::npos);
  const Run both = viaduct(base + " --n0 5.2 --EI 1e10 --force");
  CHECK(both.status == 2);
  CHECK(both.err.find("input error at --EI: expected exactly one of --EI") != std::string::npos);
  const Run type = viaduct("init -o " + file + " --spans 20 --mass 18000 --n0 5 --bridge-type timber --line-speed 250 --force");
  CHECK(type.status == 2);
  CHECK(type.err.find("input error at --bridge-type") != std::string::npos);
  // Several spans without a stated continuity: one continuous deck or a viaduct of simple decks is never
  // guessed (issue 39: the continuous 2 × 25 m deck passed at 3.07 m/s² where each 25 m deck fails at 5.69).
  const Run chain = viaduct("init -o " + file +
                            " --spans 25,25 --mass 18000 --n0 5 --bridge-type prestressed_concrete --line-speed 250 --force");
  CHECK(chain.status == 2);
  CHECK(chain.err.find("input error at --continuity: missing with 2 spans, expected --continuity continuous (one deck "
                       "continuous over its piers) or --continuity simply_supported (a viaduct") != std::string::npos);
  CHECK(slurp(file) == before);
  // --continuity simply_supported: a viaduct of a deck per span, the joint gap at the piers, each deck's own
  // L_Φ (no determinant_length_m), EI from n0 of a simple span; a campaign that parses.
  const Run decks = viaduct("init -o " + file +
                            " --spans 25,25 --continuity simply_supported --joint-gap 0.05 --mass 18000 --n0 5 "
                            "--bridge-type prestressed_concrete --line-speed 250 --force");
  INFO(decks.out + decks.err);
  REQUIRE(decks.status == 0);
  const json v = json::parse(slurp(file));
  REQUIRE(v["bridge"]["decks"].size() == 2);
  CHECK(v["bridge"]["joint_gap_m"] == 0.05);
  CHECK_FALSE(v["bridge"].contains("spans_m"));
  CHECK_FALSE(v["checks"].contains("determinant_length_m"));
  CHECK(v["bridge"]["decks"][0]["EI_Nm2"].get<double>() == Approx(18000 * std::pow(2 * 5.0 * 25 * 25 / M_PI, 2)));
  CHECK(decks.out.find("deck_end_displacement_m") != std::string::npos);  // what it cannot pass, said
  fs::remove(file);
  const Run gap = viaduct("init -o " + file +
                          " --spans 25,25 --continuity simply_supported --joint-gap 2 --mass 18000 --n0 5 "
                          "--bridge-type prestressed_concrete --line-speed 250");
  CHECK(gap.status == 2);
  CHECK(gap.err.find("input error at --joint-gap") != std::string::npos);
  CHECK_FALSE(fs::exists(file));
  (void)viaduct(base + " --n0 5.2");  // the file as before, for what follows
  // A single span under 7 m: EN 1991-2 Table 6.4 asks for HSLM-B, not in the library: refused.
  const Run short_span =
      viaduct("init -o " + file + " --spans 5 --mass 18000 --n0 20 --bridge-type prestressed_concrete --line-speed 250 --force");
  CHECK(short_span.status == 2);
  CHECK(short_span.err.find("EN 1991-2 Table 6.4") != std::string::npos);
  CHECK(short_span.err.find("HSLM-B") != std::string::npos);
  // A mass typed in t/m (18 for 18 000 kg/m): refused, saying kg/m.
  const Run tonnes =
      viaduct("init -o " + file + " --spans 20 --mass 18 --n0 5 --bridge-type prestressed_concrete --line-speed 250 --force");
  CHECK(tonnes.status == 2);
  CHECK(tonnes.err.find("input error at --mass: found 18, expected the deck's mass per metre in kg/m (not t/m)") !=
        std::string::npos);
  CHECK(slurp(file) == before);
  // --deck direct_fastening (and the older "ballastless"): the campaign's word, the 5 m/s² limit, no ballast
  // on the deck in the track model.
  for (const char* deck : {"direct_fastening", "ballastless"}) {
    const Run bl = viaduct(base + " --n0 5.2 --deck " + deck + " --force");
    INFO(bl.err);
    REQUIRE(bl.status == 0);
    const json d = json::parse(slurp(file));
    CHECK(d["checks"]["deck"] == "direct_fastening");
    CHECK(d["track"]["ballast_on_bridge"] == false);
  }
  // The bounds as init prints them are the campaign's accepted spelling.
  CHECK(ok.out.find("\"bounds\": {\"preset\": \"en1991-2\"}") != std::string::npos);
}

// init's output validates as written, with the bridge keys of issue 38 (bridge_type, mass_includes_track,
// continuity).
TEST_CASE("viaduct init's campaigns validate as written", "[apps][cli][init]") {
  const fs::path dir = scratch("init-validate");
  const std::string file = (dir / "bridge.json").string();
  for (const std::string opts : {"--spans 25 --n0 4.5", "--spans 20,22.5 --continuity continuous --n0 5.2",
                                 "--spans 15 --n0 8 --deck direct_fastening", "--spans 40 --EI 2e11"}) {
    const Run ok =
        viaduct("init -o " + file + " " + opts + " --mass 20000 --bridge-type prestressed_concrete --line-speed 250 --force");
    INFO(opts << "\n" << ok.out << ok.err);
    REQUIRE(ok.status == 0);
    const Run v = viaduct("validate " + file);
    INFO(v.out << v.err);
    CHECK(v.status == 0);
    // The bounds as init suggests them for a ballasted deck validate too.
    if (opts.find("direct_fastening") == std::string::npos) {
      json c = json::parse(slurp(file));
      c["bounds"] = {{"preset", "en1991-2"}};
      const Run b = viaduct("validate " + write_json(dir, "bounds.json", c).string());
      INFO(b.out << b.err);
      CHECK(b.status == 0);
    }
  }
}

TEST_CASE("viaduct run exits 3 when its report could not draw the figures, never 0", "[apps][cli][hostile]") {
  // Issue 38: a report without its figures (plots.py failed) left `viaduct run` at exit 0.
  const fs::path dir = scratch("plots-fail");
  const fs::path fake = dir / "python-that-cannot-plot";
  std::ofstream(fake)
      << "#!/bin/sh\nif [ \"$1\" = \"-c\" ]; then exec /usr/bin/python3 \"$@\"; fi\necho 'drawing failed' >&2\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  std::ofstream(dir / "c.json") << R"({"schema": "viaduct-campaign/1", "name": "test: plots fail",
    "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0},
    "outputs": {"sections_m": [10.0]},
    "trains": [{"name": "g", "solver": "modal", "modal": {"n_modes": 1}, "trains": [{"name": "t", "axles": [{"offset_m": 0,
      "load_N": 170000}]}], "speeds": {"kmh": [200, 250]}}], "checks": {"line_speed_kmh": 200}, "convergence": false})";
  const Run r = viaduct("run " + (dir / "c.json").string() + " -o " + (dir / "out").string() + " -q --no-report");
  REQUIRE((r.status == 0 || r.status == 1));
  const std::string cmd = "VIADUCT_PYTHON=" + fake.string() + " " + std::string(VIADUCT_EXE) + " run " +
                          (dir / "c.json").string() + " -o " + (dir / "out").string() + " -q > " + (dir / "log").string() +
                          " 2>&1";
  const int raw = std::system(cmd.c_str());
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 3);
  const std::string log = slurp(dir / "log");
  INFO(log);
  CHECK(log.find("the figures could not be drawn") != std::string::npos);
}

// Issue 40: a deck with torsion and several tracks from init's options; the HSLM group on the FE model.
TEST_CASE("viaduct init takes a deck with torsion and its tracks", "[apps][cli][init][torsion]") {
  const fs::path dir = scratch("init-torsion");
  const std::string file = (dir / "bridge.json").string();
  fs::remove(file);
  const std::string base = "init -o " + file +
                           " --spans 25 --mass 15000 --EI 3.8e10 --bridge-type prestressed_concrete --line-speed 180 "
                           "--GJ 1.35e10 --torsional-inertia 150000";
  const Run ok = viaduct(base + " --deck-width 12 --tracks=-2.35,2.35");
  INFO(ok.out + ok.err);
  REQUIRE(ok.status == 0);
  const json c = json::parse(slurp(file));
  CHECK(c["bridge"]["GJ_Nm2"] == 1.35e10);
  CHECK(c["bridge"]["torsional_inertia_kgm2_per_m"] == 150000.0);
  CHECK(c["bridge"]["deck_width_m"] == 12.0);
  CHECK(c["bridge"]["tracks"] == json::parse(R"([{"eccentricity_m": -2.35}, {"eccentricity_m": 2.35}])"));
  CHECK(c["trains"][0]["solver"] == "moving_forces");
  CHECK_FALSE(c["bridge"].contains("EI_lateral_Nm2"));
  // Why the FE group (issue 40: the modal groups run on a deck with torsion now): its cases record the dynamic
  // twist under HSLM, a modal group's do not; the modal group it names for the higher lumped-deck reading
  // is a valid group of this campaign. The stale reasons are gone.
  CHECK(ok.out.find("trains: the ten HSLM-A (EN 1991-2 6.4.6.1.1) as moving forces on the FE model") != std::string::npos);
  CHECK(ok.out.find("HSLM-A as moving forces on the FE model, whose cases record the dynamic twist under HSLM (a modal "
                    "group does not)") != std::string::npos);
  CHECK(ok.out.find("reads the deck acceleration lower than a modal group") != std::string::npos);
  CHECK(ok.out.find("on the modal solver") == std::string::npos);
  CHECK(ok.out.find("axis only") == std::string::npos);
  const std::size_t add = ok.out.find("add {\"name\": \"hslm_modal\"");
  REQUIRE(add != std::string::npos);
  const std::size_t from = add + 4, to = ok.out.find('}', from);
  json both = c;
  both["trains"].push_back(json::parse(ok.out.substr(from, to + 1 - from)));
  CHECK(both["trains"].back()["solver"] == "modal");
  const Run one = viaduct("validate " + file), two = viaduct("validate " + write_json(dir, "both.json", both).string());
  INFO(one.out << two.out << two.err);
  REQUIRE(two.status == 0);
  auto cases_of = [](const std::string& out) {
    const std::size_t end = out.find(" cases"), start = out.rfind(", ", end) + 2;
    return std::stol(out.substr(start, end - start));
  };
  // The modal group runs the FE group's cases again: those of all but the comfort group (its speeds on 2 tracks).
  const long comfort = 2 * static_cast<long>(c["trains"][1]["speeds"]["kmh"].size());
  CHECK(cases_of(two.out) - cases_of(one.out) == cases_of(one.out) - comfort);
  // The lateral bending stiffness beside them (EN 1990 A2.4.4.2.4's checks); a negative one refused at its option.
  fs::remove(file);
  const Run lateral = viaduct(base + " --deck-width 12 --tracks=-2.35,2.35 --EI-lateral 5e11");
  INFO(lateral.out + lateral.err);
  REQUIRE(lateral.status == 0);
  CHECK(json::parse(slurp(file))["bridge"]["EI_lateral_Nm2"] == 5e11);
  fs::remove(file);
  const Run bad_lateral = viaduct(base + " --deck-width 12 --EI-lateral -5e11");
  CHECK(bad_lateral.status == 2);
  CHECK(bad_lateral.err.find("input error at --EI-lateral") != std::string::npos);
  CHECK_FALSE(fs::exists(file));
  // Without the width, or tracks without GJ: refused at the option, nothing written.
  const Run no_width = viaduct(base);
  CHECK(no_width.status == 2);
  CHECK(no_width.err.find("input error at --deck-width") != std::string::npos);
  const Run no_gj = viaduct("init -o " + file +
                            " --spans 25 --mass 15000 --EI 3.8e10 --bridge-type prestressed_concrete --line-speed 180 "
                            "--tracks=-2.35,2.35");
  CHECK(no_gj.status == 2);
  CHECK(no_gj.err.find("input error at --GJ") != std::string::npos);
  CHECK_FALSE(fs::exists(file));
}
