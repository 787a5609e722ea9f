// A whole line in one campaign (issue 41, campaigns/run/line.hpp): each bridge run as alone, the line's
// summary and its outcome rule, the table's bad input named at its row and column.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "campaigns/run/line.hpp"
#include "campaigns/run/plan.hpp"
#include "helpers.hpp"
#include "input/json_input.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace viaduct::campaigns;
using viaduct::InputError;

namespace {

const fs::path source_dir = VIADUCT_SOURCE_DIR;

// The shared part: two HSLM trains on the modal solver, a few speeds (fast); no interaction group, so that
// comfort is not checked and no bridge can pass (the HSLM set is not whole either).
json shared_part() {
  return json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test line",
 "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A1", "HSLM-A4"]}],
 "speeds": {"eurocode": {"max_line_speed_kmh": 250, "step_kmh": 25, "refine_step_kmh": 5}},
 "checks": {"line_speed_kmh": 250, "statistic": "max"},
 "convergence": false
})");
}

json three_bridges() {
  return json::parse(R"([
 {"name": "A", "chainage_km": 1.5, "spans_m": 20, "EI_Nm2": 1.5e11, "mass_kg_per_m": 15000, "damping_ratio": 0.01,
  "bridge_type": "prestressed_concrete"},
 {"name": "B", "chainage_km": 4.25, "spans_m": [15], "EI_Nm2": 6.0e10, "mass_kg_per_m": 12000, "damping_ratio": 0.015},
 {"name": "C", "chainage_km": 7, "spans_m": [25], "n0_hz": 5.5, "mass_kg_per_m": 18000, "damping_ratio": 0.01,
  "line_speed_kmh": 200}
])");
}

// What an engineer would write to run one bridge of the line alone.
json alone(const json& row) {
  json c = shared_part();
  c["name"] = "test line: " + row["name"].get<std::string>();
  json b = {{"spans_m", row["spans_m"].is_array() ? row["spans_m"] : json::array({row["spans_m"]})},
            {"mass_kg_per_m", row["mass_kg_per_m"]},
            {"damping_ratio", row["damping_ratio"]}};
  if (row.contains("bridge_type")) b["bridge_type"] = row["bridge_type"];
  if (row.contains("EI_Nm2")) b["EI_Nm2"] = row["EI_Nm2"];
  else {  // a simple span: n0 = π/(2L²)·√(EI/m)
    const double L = b["spans_m"][0].get<double>(), m = row["mass_kg_per_m"].get<double>(), n0 = row["n0_hz"].get<double>();
    b["EI_Nm2"] = m * std::pow(2.0 * n0 * L * L / M_PI, 2);
  }
  c["bridge"] = b;
  if (row.contains("line_speed_kmh")) {
    c["checks"]["line_speed_kmh"] = row["line_speed_kmh"];
    c["speeds"]["eurocode"]["max_line_speed_kmh"] = row["line_speed_kmh"];
  }
  return c;
}

std::string pointer_of(const json& root, const std::string& base_dir = "") {
  try {
    validate_line(line_bridges(root, base_dir), RunOptions{});
  } catch (const InputError& e) {
    return e.pointer();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("A line's bridges give the bytes of each bridge run alone, the line is no pass, --resume resumes each",
          "[campaigns][line]") {
  const fs::path out = campaign_test::temp_dir("line");
  json line = shared_part();
  line["bridges"] = three_bridges();
  campaign_test::write_file(out / "line.json", line.dump(1));
  const fs::path dir = out / "line-out";
  CHECK(campaign_test::run_viaduct({"run", (out / "line.json").string(), "-o", dir.string(), "--threads", "2"},
                                   out / "line.log") == 1);
  INFO(campaign_test::read_file(out / "line.log"));
  for (const json& row : three_bridges()) {
    const std::string name = row["name"].get<std::string>();
    INFO(name);
    campaign_test::write_file(out / (name + ".json"), alone(row).dump(1));
    const fs::path solo = out / ("alone-" + name);
    CHECK(campaign_test::run_viaduct({"run", (out / (name + ".json")).string(), "-o", solo.string(), "--threads", "1"},
                                     out / (name + ".log")) == 1);
    const fs::path in_line = dir / "bridges" / name;
    REQUIRE(fs::exists(in_line / "cases.csv"));
    CHECK(campaign_test::read_file(in_line / "cases.csv") == campaign_test::read_file(solo / "cases.csv"));
    CHECK(campaign_test::summary_results(in_line / "summary.json") == campaign_test::summary_results(solo / "summary.json"));
    CHECK(campaign_test::read_file(in_line / "campaign.json") == campaign_test::read_file(solo / "campaign.json"));
  }
  // The row's own line speed reached the bridge's checks.
  const json c = json::parse(campaign_test::read_file(dir / "bridges/C/campaign.json"));
  CHECK(c["checks"]["line_speed_kmh"] == 200);
  const json s = json::parse(campaign_test::read_file(dir / "line_summary.json"));
  CHECK(s["schema"] == line_summary_schema);
  CHECK(s["outcome"] == "incomplete");  // comfort not checked, HSLM set not whole: no bridge passes
  CHECK(s["passed"] == false);
  REQUIRE(s["bridges"].size() == 3);
  CHECK(s["bridges"][1]["name"] == "B");
  CHECK(s["bridges"][1]["chainage_km"] == 4.25);
  CHECK(s["bridges"][1]["outcome"] == "incomplete");
  CHECK(s["bridges"][1]["governing_check"] == "deck_acceleration");  // not the speed range's coverage
  CHECK(s["bridges"][1]["utilisation"].is_number());
  const std::string csv = campaign_test::read_file(dir / "line.csv");
  CHECK(csv.rfind("name,chainage_km,outcome,exit_status,governing_check,utilisation,", 0) == 0);
  CHECK(csv.find("\nB,4.25,incomplete,1,") != std::string::npos);
  // The line report (reports/line_report.hpp; the tests' runs pass --no-report): `viaduct report DIR` on a
  // line's folder writes line_report.html and .pdf from line_summary.json, as report.html and report.pdf.
  CHECK_FALSE(fs::exists(dir / "line_report.html"));
  CHECK(campaign_test::run_viaduct({"report", dir.string(), "-q"}, out / "report.log") == 0);
  const std::string html = campaign_test::read_file(dir / "line_report.html");
  CHECK(html.find("<a href=\"bridges/C/report.html\">") != std::string::npos);  // each bridge's own report
  CHECK(html.find("<figure id=\"utilisation\">\n<img") != std::string::npos);   // utilisation against chainage
  CHECK(html.find("<td>incomplete</td>") != std::string::npos);
  REQUIRE(fs::exists(dir / "line_report.pdf"));
  CHECK(campaign_test::read_file(dir / "line_report.pdf").rfind("%PDF", 0) == 0);

  // --resume: a bridge's folder lost, the line resumed — the bridge runs again, every output as before.
  const std::string before = campaign_test::read_file(dir / "bridges/B/cases.csv");
  const std::string line_before = campaign_test::read_file(dir / "line.csv");
  fs::remove_all(dir / "bridges/B");
  CHECK(campaign_test::run_viaduct({"run", (out / "line.json").string(), "-o", dir.string(), "--resume", "-q"},
                                   out / "resume.log") == 1);
  CHECK(campaign_test::read_file(dir / "bridges/B/cases.csv") == before);
  CHECK(campaign_test::read_file(dir / "line.csv") == line_before);
  // A changed line into the same folder: refused before any bridge runs, every file left as it was.
  json changed = line;
  changed["checks"]["statistic"] = "mean";
  campaign_test::write_file(out / "changed.json", changed.dump(1));
  CHECK(campaign_test::run_viaduct({"run", (out / "changed.json").string(), "-o", dir.string(), "-q"}, out / "changed.log") == 2);
  CHECK(campaign_test::read_file(out / "changed.log").find("holding another campaign") != std::string::npos);
  CHECK(campaign_test::read_file(dir / "line.csv") == line_before);
  // validate: the line and each bridge.
  CHECK(campaign_test::run_viaduct({"validate", (out / "line.json").string()}, out / "validate.log") == 0);
  CHECK(campaign_test::read_file(out / "validate.log").find("valid line of 3 bridges") != std::string::npos);
}

TEST_CASE("A bridge that fails a check makes the line fail, the line passes only if every bridge does", "[campaigns][line]") {
  const fs::path out = campaign_test::temp_dir("line-fail");
  json line = shared_part();
  // A soft 20 m deck (n0 ≈ 3 Hz, v = n0·D at 194–290 km/h): HSLM-A resonances far above 3.5 m/s².
  line["bridges"] = json::parse(R"([
 {"name": "stiff", "chainage_km": 1, "spans_m": 20, "EI_Nm2": 1.5e11, "mass_kg_per_m": 15000, "damping_ratio": 0.01},
 {"name": "soft", "chainage_km": 2, "spans_m": 20, "EI_Nm2": 8.75e9, "mass_kg_per_m": 15000, "damping_ratio": 0.005}
])");
  campaign_test::write_file(out / "line.json", line.dump(1));
  CHECK(campaign_test::run_viaduct({"run", (out / "line.json").string(), "-o", (out / "o").string(), "-q"}, out / "log") == 1);
  const json s = json::parse(campaign_test::read_file(out / "o/line_summary.json"));
  CHECK(s["bridges"][1]["outcome"] == "fail");
  CHECK(s["outcome"] == "fail");
  CHECK(s["governing"]["name"] == "soft");

  // The rule itself, on folders made by hand: pass only when every bridge passed with exit 0.
  const fs::path d = out / "rule";
  std::vector<LineBridge> bridges;
  for (const char* n : {"p1", "p2", "p3"}) {
    bridges.push_back({n, 1.0, "/bridges/0", json::object(), json::object(), "", 0, {}});
    fs::create_directories(d / "bridges" / n);
    campaign_test::write_file(d / "bridges" / n / "summary.json",
                              R"({"outcome": "pass", "verdicts": [{"id": "deck_acceleration", "status": "pass",
                                 "utilisation": 0.5, "value": 1.75, "limit": 3.5, "unit": "m/s^2",
                                 "governing": {"train": "HSLM-A1", "speed_kmh": 200}}]})");
  }
  CHECK(line_summary(json::object(), bridges, {0, 0, 0}, d.string())["outcome"] == "pass");
  CHECK(line_summary(json::object(), bridges, {0, 0, 3}, d.string())["outcome"] == "incomplete");   // a run failed
  CHECK(line_summary(json::object(), bridges, {0, 0, -1}, d.string())["outcome"] == "incomplete");  // not run
  CHECK(line_summary(json::object(), bridges, {0, 1, 0}, d.string())["outcome"] == "incomplete");   // exit 1 is no pass
  const json one = line_summary(json::object(), bridges, {0, 0, 0}, d.string());
  CHECK(one["bridges"][0]["governing_check"] == "deck_acceleration");
  CHECK(one["bridges"][0]["train"] == "HSLM-A1");
  CHECK(one["bridges"][0]["speed_kmh"] == 200);
}

TEST_CASE("A line's bad table is refused at its row and column, exit 2, nothing written", "[campaigns][line][input]") {
  const fs::path out = campaign_test::temp_dir("line-bad");
  const auto with = [](const json& rows) {
    json l = shared_part();
    l["bridges"] = rows;
    return l;
  };
  json rows = three_bridges();
  rows[1].erase("mass_kg_per_m");
  CHECK(pointer_of(with(rows)) == "/bridges/1/mass_kg_per_m");  // a missing column
  rows = three_bridges();
  rows[2]["mass_kg_per_m"] = "heavy";
  CHECK(pointer_of(with(rows)) == "/bridges/2/mass_kg_per_m");  // not a number
  rows = three_bridges();
  rows[2]["name"] = "a";  // the same folder as "A" on a case-blind file system
  CHECK(pointer_of(with(rows)) == "/bridges/2/name");
  rows = three_bridges();
  rows[0]["colour"] = "red";
  CHECK(pointer_of(with(rows)) == "/bridges/0/colour");  // an unknown column
  CHECK(pointer_of(with(json::array())) == "/bridges");  // an empty table
  rows = three_bridges();
  rows[1]["mass_kg_per_m"] = -5;  // refused by the bridge's own parser, named at the row
  CHECK(pointer_of(with(rows)) == "/bridges/1/mass_kg_per_m");
  rows = three_bridges();
  rows[1]["name"] = "../B";
  CHECK(pointer_of(with(rows)) == "/bridges/1/name");  // a name is a folder, never a path
  rows = three_bridges();
  rows[1]["n0_hz"] = 4.0;  // both EI and n0
  CHECK(pointer_of(with(rows)) == "/bridges/1/n0_hz");
  rows = three_bridges();
  rows[2]["line_speed_kmh"] = -200;
  CHECK(pointer_of(with(rows)) == "/bridges/2/line_speed_kmh");

  // A CSV: the file's row (data rows from 1) and column.
  const auto csv_line = [&](const std::string& text) {
    campaign_test::write_file(out / "bridges.csv", text);
    json l = shared_part();
    l["bridges"] = {{"csv", "bridges.csv"}};
    return pointer_of(l, out.string());
  };
  const std::string header = "name,chainage_km,spans_m,EI_Nm2,mass_kg_per_m,damping_ratio\n";
  CHECK(csv_line(header + "A,1,20,2e10,15000,0.01\nB,2,15;15,9e9,12x,0.01\n") == "bridges.csv row 2, column mass_kg_per_m");
  CHECK(csv_line(header + "A,1,20,2e10,15000,0.01\nB,2,15,9e9,,0.01\n") == "bridges.csv row 2, column mass_kg_per_m");
  CHECK(csv_line(header + "A,1,20,2e10,15000,0.01\nA,2,15,9e9,12000,0.01\n") == "bridges.csv row 2, column name");
  CHECK(csv_line("name,chainage_km,spans_m,EI_Nm2,mass_kg_per_m,damping_ratio,colour\n") == "bridges.csv header, column 7");
  CHECK(csv_line("name,chainage_km,spans_m,EI_Nm2,damping_ratio\nA,1,20,2e10,0.01\n") == "bridges.csv header");
  CHECK(csv_line(header) == "bridges.csv");
  CHECK(csv_line(header + "A,1,20,2e10,15000\n") == "bridges.csv row 1");  // a cell short
  CHECK(csv_line(header + "A,1,20,2e10,15000,0.01\n") == "(accepted)");

  // Through the program: exit 2, the message names the place, and the output folder is never made.
  rows = three_bridges();
  rows[2]["mass_kg_per_m"] = "heavy";
  campaign_test::write_file(out / "bad.json", with(rows).dump(1));
  CHECK(campaign_test::run_viaduct({"run", (out / "bad.json").string(), "-o", (out / "o").string()}, out / "log") == 2);
  CHECK(campaign_test::read_file(out / "log").rfind("viaduct: input error at /bridges/2/mass_kg_per_m: found \"heavy\"", 0) == 0);
  CHECK(!fs::exists(out / "o"));
  CHECK(campaign_test::run_viaduct({"validate", (out / "bad.json").string()}, out / "log") == 2);
}

TEST_CASE("The example line validates: at least 20 bridges from its CSV", "[campaigns][line][examples]") {
  const fs::path file = source_dir / "examples/line_hslm_check.json";
  const json root = json::parse(campaign_test::read_file(file));
  REQUIRE(is_line_campaign(root));
  const std::vector<LineBridge> bridges = line_bridges(root, (source_dir / "examples").string());
  CHECK(bridges.size() >= 20);
  RunOptions o;
  o.base_dir = (source_dir / "examples").string();
  CHECK_NOTHROW(validate_line(bridges, o));
  // viaduct plan's line: each bridge planned as it runs alone, the line the sum (one bridge after another).
  o.threads = 2;
  const LinePlan plan = plan_line(root, bridges, o);
  REQUIRE(plan.bridges.size() == bridges.size());
  std::size_t cases = 0;
  double cpu = 0.0, wall = 0.0;
  for (std::size_t i = 0; i < bridges.size(); ++i) {
    CHECK(plan.bridges[i].first == bridges[i].name);
    const CampaignPlan alone = plan_campaign(parse_campaign(bridges[i].campaign, o.base_dir), 2, "");
    CHECK(plan.bridges[i].second.cpu_s == alone.cpu_s);
    cases += alone.n_cases, cpu += alone.cpu_s, wall += alone.wall_s;
  }
  CHECK(plan.n_cases == cases);
  CHECK(plan.cpu_s == Approx(cpu).epsilon(1e-12));
  CHECK(plan.wall_s == Approx(wall).epsilon(1e-12));
  const json j = plan.to_json();
  CHECK(j["schema"] == "viaduct-line-plan/1");
  CHECK(j["bridges"].size() == bridges.size());
  CHECK(line_plan_text(plan).find("(the longest)") != std::string::npos);
}

TEST_CASE("viaduct plan on a line names a bad bridge's row", "[campaigns][line][plan]") {
  const fs::path out = campaign_test::temp_dir("line-plan");
  json line = shared_part();
  line["bridges"] = three_bridges();
  line["bridges"][1]["damping_ratio"] = 0.9;
  campaign_test::write_file(out / "line.json", line.dump(1));
  CHECK(campaign_test::run_viaduct({"plan", (out / "line.json").string()}, out / "plan.log") == 2);
  CHECK(campaign_test::read_file(out / "plan.log").find("/bridges/1/damping_ratio") != std::string::npos);
  line["bridges"][1]["damping_ratio"] = 0.01;
  campaign_test::write_file(out / "line.json", line.dump(1));
  CHECK(campaign_test::run_viaduct({"plan", (out / "line.json").string(), "--json"}, out / "ok.log") == 0);
  CHECK(json::parse(campaign_test::read_file(out / "ok.log"))["n_bridges"] == 3);
}

// [slow]: 156 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("viaduct init --line writes a starter line campaign over a CSV that validates, and a bad row writes nothing",
          "[campaigns][line][init][slow]") {
  const fs::path out = campaign_test::temp_dir("line-init");
  campaign_test::write_file(out / "bridges.csv",
                            "name,chainage_km,spans_m,n0_hz,mass_kg_per_m,mass_includes_track,bridge_type,damping_ratio,"
                            "line_speed_kmh\nB1,1.2,20,6,18000,true,prestressed_concrete,0.01,\n"
                            "B2,3.4,15,8,15000,true,prestressed_concrete,0.0135,160\n");
  const std::string line = (out / "line.json").string();
  CHECK(campaign_test::run_viaduct({"init", "--line", (out / "bridges.csv").string(), "-o", line, "--line-speed", "200"},
                                   out / "init.log") == 0);
  const json l = json::parse(campaign_test::read_file(line));
  CHECK(l["bridges"]["csv"] == "bridges.csv");  // beside the line file
  CHECK(l["trains"][0]["trains"] == json::array({"HSLM-A"}));
  CHECK(l["trains"][0]["solver"] == "modal");               // no row with torsion
  CHECK(l["trains"][1]["interaction"] == true);             // the comfort group, as for one bridge
  CHECK(l["trains"][1]["speeds"]["kmh"].front() == 160.0);  // the lowest line speed of the line (B2's)
  CHECK(l["trains"][1]["speeds"]["kmh"].back() == 240.0);   // to 1.2 × the highest
  CHECK(campaign_test::run_viaduct({"validate", line}, out / "validate.log") == 0);
  // A row with torsion (issue 40): its HSLM-A as moving forces, whose FE cases record the dynamic twist under HSLM
  // (a modal group records none: deck_twist_dynamic would be incomplete), as `init` does for one bridge; the
  // other rows' stays modal ("for_bridges", a line's group for some bridges).
  campaign_test::write_file(
      out / "torsion.csv",
      "name,chainage_km,spans_m,n0_hz,mass_kg_per_m,mass_includes_track,bridge_type,damping_ratio,"
      "GJ_Nm2,torsional_inertia_kgm2_per_m,deck_width_m\nB1,1.2,20,6,18000,true,prestressed_concrete,0.01,,,\n"
      "B2,3.4,25,4,20000,true,prestressed_concrete,0.01,1.35e10,2.5e5,12\n");
  const std::string line_t = (out / "line_torsion.json").string();
  CHECK(campaign_test::run_viaduct({"init", "--line", (out / "torsion.csv").string(), "-o", line_t, "--line-speed", "200"},
                                   out / "init_t.log") == 0);
  const json lt = json::parse(campaign_test::read_file(line_t));
  CHECK(campaign_test::read_file(out / "init_t.log").find("B2 has a deck with torsion") != std::string::npos);
  const std::vector<LineBridge> tb = line_bridges(lt, out.string());
  REQUIRE(tb.size() == 2);
  auto solvers = [](const json& c) {
    std::vector<std::string> s;
    for (const json& g : c["trains"]) s.push_back(g.value("solver", g.value("interaction", false) ? "interaction" : ""));
    CHECK_FALSE(c["trains"].dump().find("for_bridges") != std::string::npos);  // a line's key, not a campaign's
    return s;
  };
  CHECK(solvers(tb[0].campaign) == std::vector<std::string>{"modal", "interaction"});          // B1: no torsion
  CHECK(solvers(tb[1].campaign) == std::vector<std::string>{"moving_forces", "interaction"});  // B2
  CHECK(campaign_test::run_viaduct({"validate", line_t}, out / "validate_t.log") == 0);
  // A value for_bridges does not know: named at its pointer, exit 2.
  json bad = lt;
  bad["trains"][0]["for_bridges"] = "with_piers";
  bad["bridges"]["csv"] = (out / "torsion.csv").string();
  campaign_test::write_file(out / "bad_for.json", bad.dump(1));
  CHECK(campaign_test::run_viaduct({"validate", (out / "bad_for.json").string()}, out / "bad_for.log") == 2);
  CHECK(campaign_test::read_file(out / "bad_for.log").find("/trains/0/for_bridges") != std::string::npos);
  // A fault in a group after one that for_bridges left out is named at the line file's group (the comfort group,
  // /trains/2, is B1's second group), not at the bridge's campaign's.
  json later = lt;
  later["trains"][2]["zzz"] = 1;
  later["bridges"]["csv"] = (out / "torsion.csv").string();
  campaign_test::write_file(out / "bad_later.json", later.dump(1));
  CHECK(campaign_test::run_viaduct({"validate", (out / "bad_later.json").string()}, out / "bad_later.log") == 2);
  INFO(campaign_test::read_file(out / "bad_later.log"));
  CHECK(campaign_test::read_file(out / "bad_later.log").find("/trains/2/zzz") != std::string::npos);
  // A row without mass_includes_track (the track model needs it): named, exit 2, no file.
  campaign_test::write_file(out / "short.csv",
                            "name,chainage_km,spans_m,EI_Nm2,mass_kg_per_m,damping_ratio\nB1,1,20,2e10,18000,0.01\n");
  CHECK(campaign_test::run_viaduct(
            {"init", "--line", (out / "short.csv").string(), "-o", (out / "l2.json").string(), "--line-speed", "200"},
            out / "bad.log") == 2);
  CHECK(campaign_test::read_file(out / "bad.log")
            .rfind("viaduct: input error at short.csv row 1, column mass_includes_track:", 0) == 0);
  CHECK(!fs::exists(out / "l2.json"));
}

// [slow]: 36 s with three bridges on the shared machine (four line runs, each merge re-judging its bridges); two here.
TEST_CASE("A line's shards merged give the whole line's bytes, and a shard folder is no line's",
          "[campaigns][line][shards][slow]") {
  const fs::path out = campaign_test::temp_dir("line-shards");
  json line = shared_part();
  line["bridges"] = three_bridges();
  line["bridges"].erase(2);
  campaign_test::write_file(out / "line.json", line.dump(1));
  const std::string file = (out / "line.json").string();
  const fs::path whole = out / "whole", s1 = out / "s1", s2 = out / "s2", merged = out / "merged";
  CHECK(campaign_test::run_viaduct({"run", file, "-o", whole.string(), "-q"}, out / "whole.log") == 1);
  CHECK(campaign_test::run_viaduct({"run", file, "-o", s1.string(), "--shard", "1/2", "-q"}, out / "s1.log") == 0);
  // A shard is not a line: no summary, and neither a whole run nor a merge of half the shards takes it.
  CHECK(fs::exists(s1 / "line_shard.json"));
  CHECK_FALSE(fs::exists(s1 / "line_summary.json"));
  CHECK(campaign_test::run_viaduct({"run", file, "-o", s1.string(), "-q"}, out / "mixed.log") == 2);
  CHECK(campaign_test::read_file(out / "mixed.log").find("a line's shard folder") != std::string::npos);
  CHECK(campaign_test::run_viaduct({"merge", s1.string(), "-o", merged.string(), "-q"}, out / "half.log") == 2);
  CHECK(campaign_test::read_file(out / "half.log").find("found 1 of the 2 shards") != std::string::npos);
  CHECK_FALSE(fs::exists(merged / "line_summary.json"));
  CHECK(campaign_test::run_viaduct({"run", file, "-o", s2.string(), "--shard", "2/2", "-q"}, out / "s2.log") == 0);
  // A bridge's shard lost in one folder: refused before the first bridge is merged, nothing written.
  const fs::path broken = out / "s2-broken";
  fs::copy(s2, broken, fs::copy_options::recursive);
  fs::remove_all(broken / "bridges" / "B");
  CHECK(campaign_test::run_viaduct({"merge", s1.string(), broken.string(), "-o", (out / "bad").string(), "-q"},
                                   out / "bad.log") == 2);
  CHECK_FALSE(fs::exists(out / "bad" / "bridges" / "A" / "results.sqlite"));
  CHECK(campaign_test::run_viaduct({"merge", s1.string(), s2.string(), "-o", merged.string(), "-q"}, out / "merge.log") == 1);
  INFO(campaign_test::read_file(out / "merge.log"));
  CHECK(campaign_test::read_file(merged / "line_summary.json") == campaign_test::read_file(whole / "line_summary.json"));
  CHECK(campaign_test::read_file(merged / "line.csv") == campaign_test::read_file(whole / "line.csv"));
  for (const char* b : {"A", "B"}) {
    INFO(b);
    const fs::path m = merged / "bridges" / b, w = whole / "bridges" / b;
    CHECK(campaign_test::read_file(m / "cases.csv") == campaign_test::read_file(w / "cases.csv"));
    CHECK(campaign_test::summary_results(m / "summary.json") == campaign_test::summary_results(w / "summary.json"));
  }
}

TEST_CASE("A line's rows take a deck with torsion: GJ, I_p, the deck's width and the tracks (issue 40)",
          "[campaigns][line][torsion]") {
  const fs::path out = campaign_test::temp_dir("line-torsion");
  json l = shared_part();
  l["trains"][0]["solver"] = "moving_forces";  // a deck with torsion takes no modal group
  l["bridges"] = json::parse(R"([
 {"name": "T", "chainage_km": 1, "spans_m": 25, "EI_Nm2": 3.8e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01,
  "GJ_Nm2": 1.35e10, "torsional_inertia_kgm2_per_m": 150000, "deck_width_m": 12, "tracks": [-2.35, 2.35]}
])");
  const std::vector<LineBridge> b = line_bridges(l, "");
  REQUIRE(b.size() == 1);
  const json& bridge = b[0].campaign["bridge"];
  CHECK(bridge["GJ_Nm2"] == 1.35e10);
  CHECK(bridge["tracks"] == json::parse(R"([{"eccentricity_m": -2.35}, {"eccentricity_m": 2.35}])"));
  CHECK(pointer_of(l) == "(accepted)");
  CHECK(parse_campaign(b[0].campaign).groups.size() == 2);  // each track loaded in turn
  // Refused at the row's column as the campaign refuses it: tracks on one another, GJ without I_p.
  l["bridges"][0]["tracks"] = {-1.0, 1.0};
  CHECK(pointer_of(l).rfind("/bridges/0/tracks", 0) == 0);
  l["bridges"][0]["tracks"] = {-2.35, 2.35};
  l["bridges"][0].erase("torsional_inertia_kgm2_per_m");
  CHECK(pointer_of(l) == "/bridges/0/torsional_inertia_kgm2_per_m");
  // A CSV: the eccentricities as "e1;e2".
  campaign_test::write_file(out / "bridges.csv",
                            "name,chainage_km,spans_m,EI_Nm2,mass_kg_per_m,damping_ratio,GJ_Nm2,torsional_inertia_kgm2_per_m,"
                            "deck_width_m,tracks\nT,1,25,3.8e10,15000,0.01,1.35e10,150000,12,-2.35;2.35\n");
  json c = shared_part();
  c["trains"][0]["solver"] = "moving_forces";
  c["bridges"] = {{"csv", "bridges.csv"}};
  CHECK(pointer_of(c, out.string()) == "(accepted)");
  CHECK(line_bridges(c, out.string())[0].campaign["bridge"]["tracks"].size() == 2);
}

TEST_CASE("A line's rows and CSV take the deck's lateral bending stiffness EI_lateral_Nm2 (issue 40)",
          "[campaigns][line][lateral]") {
  const fs::path out = campaign_test::temp_dir("line-lateral");
  json l = shared_part();
  l["bridges"] = json::parse(R"([
 {"name": "A", "chainage_km": 1, "spans_m": 25, "EI_Nm2": 3.8e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01,
  "EI_lateral_Nm2": 5e11},
 {"name": "B", "chainage_km": 2, "spans_m": 25, "EI_Nm2": 3.8e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01}
])");
  const std::vector<LineBridge> b = line_bridges(l, "");
  REQUIRE(b.size() == 2);
  CHECK(b[0].campaign["bridge"]["EI_lateral_Nm2"] == 5e11);
  CHECK_FALSE(b[1].campaign["bridge"].contains("EI_lateral_Nm2"));
  CHECK(parse_campaign(b[0].campaign).bridge.EI_lateral_Nm2 == std::vector<double>{5e11});
  CHECK(pointer_of(l) == "(accepted)");
  // Refused at the row's column as the campaign refuses it.
  l["bridges"][0]["EI_lateral_Nm2"] = -5e11;
  CHECK(pointer_of(l) == "/bridges/0/EI_lateral_Nm2");
  // A row deriving EI from n0_hz keeps it too (n0 is read on the bending deck alone).
  l["bridges"][0]["EI_lateral_Nm2"] = 5e11;
  l["bridges"][0].erase("EI_Nm2");
  l["bridges"][0]["n0_hz"] = 4.0;
  CHECK(line_bridges(l, "")[0].campaign["bridge"]["EI_lateral_Nm2"] == 5e11);
  campaign_test::write_file(out / "bridges.csv",
                            "name,chainage_km,spans_m,EI_Nm2,mass_kg_per_m,damping_ratio,EI_lateral_Nm2\n"
                            "A,1,25,3.8e10,15000,0.01,5e11\n");
  json c = shared_part();
  c["bridges"] = {{"csv", "bridges.csv"}};
  CHECK(pointer_of(c, out.string()) == "(accepted)");
  CHECK(line_bridges(c, out.string())[0].campaign["bridge"]["EI_lateral_Nm2"] == 5e11);
}
