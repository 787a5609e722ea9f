// Numerical guards in a campaign (issue 10): a diverged case is a status with its time, never a number;
// the passage warnings of engine/simulate.hpp reach summary.json and the report; the convergence check
// reruns the governing case with dt/2 and a mesh twice as fine.
#include <catch2/catch.hpp>

#include "campaigns/file/campaign.hpp"
#include "campaigns/procedure/guards.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/runner.hpp"
#include "engine/simulate.hpp"
#include "eurocode/modal_solver.hpp"

#include <cmath>
#include "campaign_helpers.hpp"
#include "helpers.hpp"
#include "prepared.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace viaduct;

namespace {

json bare_campaign() {
  return json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test: guards",
 "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0},
 "solver": {"dt_s": 0.002},
 "trains": [{"name": "forces", "trains": [{"name": "two", "axles": [{"offset_m": 0, "load_N": 170000}, {"offset_m": 3, "load_N": 170000}]}]}],
 "speeds": {"kmh": [200, 250]},
 "checks": {"line_speed_kmh": 200}
})");
}

}  // namespace

TEST_CASE("A diverged case gets the status diverged with its time, no metric, and the run exits 3", "[campaigns][guards]") {
  json c = bare_campaign();
  // 500 axles (the most a train may have, engine/model_checks.hpp) of 2 MN (the largest axle load the input
  // accepts) within 2.5 m on a 20 m deck of EI 5·10⁹ N·m²: 10⁹ N, about 33 m of static deflection, past
  // engine/divergence.hpp's 10 m bound.
  c["bridge"]["EI_Nm2"] = 5.0e9;
  json heavy = json::parse(R"({"name": "absurd", "trains": [{"name": "heavy", "axles": []}], "speeds": {"kmh": [200]}})");
  for (int k = 0; k < 500; ++k) heavy["trains"][0]["axles"].push_back({{"offset_m", 0.005 * k}, {"load_N", 2e6}});
  c["trains"].push_back(heavy);
  const fs::path dir = campaign_test::temp_dir("diverged");
  campaign_test::write_file(dir / "c.json", c.dump(1));
  CHECK(campaign_test::run_viaduct({"run", (dir / "c.json").string(), "-o", (dir / "out").string()}, dir / "log") == 3);
  const json s = json::parse(campaign_test::read_file(dir / "out/summary.json"));
  CHECK(s["n_diverged"] == 1);
  CHECK(s["n_failed"] == 1);
  REQUIRE(s["failed_cases"].size() == 1);
  CHECK(s["failed_cases"][0]["key"] == "absurd/heavy/smooth/200kmh/r0");
  CHECK(s["failed_cases"][0]["status"] == "diverged");
  const std::string msg = s["failed_cases"][0]["message"];
  CHECK(msg.find("diverged") != std::string::npos);
  CHECK(msg.find("at t = ") != std::string::npos);
  CHECK(s["passed"] == false);
  const auto csv = campaign_test::read_csv(dir / "out/cases.csv");
  REQUIRE(csv.rows.size() == 3);
  const auto& row = csv.rows[2];
  CHECK(row[csv.col("status")] == "diverged");
  CHECK(row[csv.col("a_ms2@x=10")].empty());  // no number for a diverged solve
  CHECK(csv.rows[0][csv.col("status")] == "ok");
  // In-process, the same case alone: the same status.
  const campaigns::Campaign camp = campaigns::parse_campaign(c);
  const auto prepared = campaigns::prepare(camp);
  const auto cases = campaigns::expand_cases(camp);
  const campaigns::CaseResult r = campaigns::run_case(*prepared, cases[2]);
  CHECK(r.status == "diverged");
  CHECK(r.metrics.empty());
  CHECK(r.message == msg);
}

TEST_CASE("Passage warnings reach summary.json and the report, word for word as engine/simulate.hpp gives them",
          "[campaigns][guards]") {
  json c = bare_campaign();
  c["solver"]["dt_s"] = 0.01;      // coarser than 1/(10·30 Hz)
  c["bridge"]["element_m"] = 5.0;  // four elements on 20 m
  const fs::path dir = campaign_test::temp_dir("warnings");
  campaign_test::write_file(dir / "c.json", c.dump(1));
  const int status = campaign_test::run_viaduct({"run", (dir / "c.json").string(), "-o", (dir / "out").string()}, dir / "log");
  CHECK((status == 0 || status == 1));
  const json s = json::parse(campaign_test::read_file(dir / "out/summary.json"));
  // The reference: the engine's own warnings for one passage of the same model.
  const campaigns::Campaign camp = campaigns::parse_campaign(c);
  PassageInput in;
  in.bridge = camp.bridge;
  in.axles = camp.groups[0].trains[0].axles;
  in.speed_m_per_s = camp.groups[0].speeds_m_per_s.back();
  in.solver = camp.solver;
  const StructureModel model = StructureModel::build(camp.bridge, std::nullopt);
  const std::vector<std::string> expected = passage_warnings(model, in, PassageResult{});
  REQUIRE(expected.size() == 2);  // dt and mesh
  // Each names its JSON pointer; the step's is the solver section the group steps with.
  CHECK(expected[0].rfind("/solver/dt_s = 0.01 s is coarser", 0) == 0);
  CHECK(expected[1].rfind("/bridge/element_m = 5 m is too coarse", 0) == 0);
  CHECK(passage_warnings(model, in, PassageResult{}, "/interaction_solver")[0].rfind("/interaction_solver/dt_s = ", 0) == 0);
  // The passage warnings; this coarse model also fails its convergence check, and its two speeds 50 km/h
  // apart are a coarse series for a real train (warnings of their own).
  json passage = json::array();
  for (const auto& w : s["warnings"])
    if (w["scope"].get<std::string>().rfind("convergence/", 0) != 0 && w["scope"].get<std::string>().rfind("trains/", 0) != 0)
      passage.push_back(w);
  REQUIRE(passage.size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    CHECK(passage[k]["message"] == expected[k]);
    CHECK(passage[k]["scope"] == "forces/two");
  }
  REQUIRE(campaign_test::run_viaduct({"report", (dir / "out").string()}, dir / "report.log") == 0);
  const std::string html = campaign_test::read_file(dir / "out/report.html");
  CHECK(html.find("Numerical warnings") != std::string::npos);
  CHECK(html.find("is coarser than 1/(120") != std::string::npos);
}

TEST_CASE("The convergence check reruns the governing case with dt/2 and halved elements", "[campaigns][guards]") {
  json c = bare_campaign();  // on by default (issue 19)
  const fs::path dir = campaign_test::temp_dir("convergence");
  campaign_test::write_file(dir / "c.json", c.dump(1));
  const int status = campaign_test::run_viaduct({"run", (dir / "c.json").string(), "-o", (dir / "out").string()}, dir / "log");
  CHECK((status == 0 || status == 1));
  const json s = json::parse(campaign_test::read_file(dir / "out/summary.json"));
  REQUIRE(s.contains("convergence"));
  const json& k = s["convergence"];
  CHECK(k["case"] == s["governing"]["overall"]["case"]);
  REQUIRE(k["checks"].size() >= 1);
  CHECK(k["checks"][0]["check"] == "deck_acceleration");
  CHECK(k["checks"][0]["case"] == k["case"]);
  CHECK(k["dt_s"] == 0.002);
  CHECK(k["refined_dt_s"] == 0.001);
  CHECK(k["refined_element_m"] == 0.5);
  // The value is the stored metric of the governing case …
  const auto csv = campaign_test::read_csv(dir / "out/cases.csv");
  const std::string metric = k["metric"];
  for (const auto& row : csv.rows)
    if (row[csv.col("key")] == k["case"].get<std::string>()) CHECK(std::stod(row[csv.col(metric)]) == k["value"].get<double>());
  // … and the refined value that of the same campaign written with dt/2 and halved elements.
  json fine = bare_campaign();
  fine["solver"]["dt_s"] = 0.001;
  fine["bridge"]["element_m"] = 0.5;
  // The check keeps the deck-acceleration filter's cut-off of the campaign (the checked quantity's
  // definition); a campaign written fine would take it from its own, finer n0.
  fine["outputs"]["acceleration_cutoff_hz"] = s["bridge"]["acceleration_cutoff_hz"];
  campaign_test::write_file(dir / "fine.json", fine.dump(1));
  campaign_test::run_viaduct({"run", (dir / "fine.json").string(), "-o", (dir / "fine").string()}, dir / "fine.log");
  const auto fcsv = campaign_test::read_csv(dir / "fine/cases.csv");
  bool found = false;
  for (const auto& row : fcsv.rows)
    if (row[fcsv.col("key")] == k["case"].get<std::string>()) {
      CHECK(std::stod(row[fcsv.col(metric)]) == k["refined_value"].get<double>());
      found = true;
    }
  CHECK(found);
  const double v = k["value"], f = k["refined_value"];
  CHECK(k["relative_change"].get<double>() == Approx((f - v) / std::abs(v)).epsilon(1e-12));
  CHECK(k["converged"] == (std::abs((f - v) / v) <= 0.05));
  // The report says so.
  REQUIRE(campaign_test::run_viaduct({"report", (dir / "out").string()}, dir / "report.log") == 0);
  CHECK(campaign_test::read_file(dir / "out/report.html").find("Convergence: each verdict's governing case rerun") !=
        std::string::npos);
}

TEST_CASE("A governing case that its refinement changes beyond the tolerance is a warning on the title page",
          "[campaigns][guards]") {
  // dt = 0.03 s: inside the dt <= 1/(4 n0) refusal (n0 ≈ 2.9 Hz here: 0.086 s) but about 11 steps per
  // period of n0 and far from the 30 Hz band: halving it moves the peak acceleration by more than 5 %.
  json c = bare_campaign();
  c["solver"]["dt_s"] = 0.03;
  const fs::path dir = campaign_test::temp_dir("not-converged");
  campaign_test::write_file(dir / "c.json", c.dump(1));
  const int status = campaign_test::run_viaduct({"run", (dir / "c.json").string(), "-o", (dir / "out").string()}, dir / "log");
  INFO(campaign_test::read_file(dir / "log"));
  REQUIRE((status == 0 || status == 1));
  const json s = json::parse(campaign_test::read_file(dir / "out/summary.json"));
  const json& k = s["convergence"]["checks"][0];
  INFO(k.dump());
  REQUIRE(k["converged"] == false);  // the premise: this step does not resolve the check
  bool warned = false;
  for (const auto& w : s["warnings"])
    warned = warned || (w["scope"] == "convergence/deck_acceleration" &&
                        w["message"].get<std::string>().find("does not resolve it") != std::string::npos);
  CHECK(warned);
  CHECK(s["provenance"]["n_warnings"] == s["warnings"].size());
  // No pass the step cannot stand behind: the check is "unresolved" (a fail would stay a fail), the run
  // exits 1 and says it did not pass.
  const json* deck = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(deck);
  INFO(deck->dump());
  CHECK(((*deck)["status"] == "unresolved" || (*deck)["status"] == "fail"));
  if ((*deck)["status"] == "unresolved") {
    CHECK((*deck)["value"].get<double>() <= (*deck)["limit"].get<double>());  // it would have passed
    CHECK((*deck)["note"].get<std::string>().find("not converged") != std::string::npos);
  }
  CHECK(status == 1);
  CHECK(s["passed"] == false);
  REQUIRE(campaign_test::run_viaduct({"report", (dir / "out").string()}, dir / "report.log") == 0);
  const std::string html = campaign_test::read_file(dir / "out/report.html");
  CHECK(html.find("NOT converged") != std::string::npos);
  if ((*deck)["status"] == "unresolved") CHECK(html.find("UNRESOLVED") != std::string::npos);
}

TEST_CASE("A pass whose governing case is not converged is unresolved, and exits 1", "[campaigns][guards]") {
  // The same coarse step with a limit the check passes: its pass is what the refinement must confirm.
  json c = bare_campaign();
  c["solver"]["dt_s"] = 0.03;
  c["limits"] = {{"deck_acceleration_ballasted_ms2", {{"value", 20.0}, {"source", "test: a limit the check passes"}}},
                 {"deck_acceleration_direct_fastening_ms2", {{"value", 20.0}, {"source", "test: a limit the check passes"}}}};
  const fs::path dir = campaign_test::temp_dir("unresolved");
  campaign_test::write_file(dir / "c.json", c.dump(1));
  const int status = campaign_test::run_viaduct(
      {"run", (dir / "c.json").string(), "-o", (dir / "out").string(), "--junit", (dir / "checks.xml").string()}, dir / "log");
  INFO(campaign_test::read_file(dir / "log"));
  const json s = json::parse(campaign_test::read_file(dir / "out/summary.json"));
  REQUIRE(s["convergence"]["checks"][0]["converged"] == false);
  const json* deck = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(deck);
  CHECK((*deck)["status"] == "unresolved");
  CHECK(status == 1);
  CHECK(s["passed"] == false);
  // JUnit: a failure that says why; the report: the status and the title page's reason.
  CHECK(campaign_test::read_file(dir / "checks.xml").find("<failure message=\"unresolved: ") != std::string::npos);
  REQUIRE(campaign_test::run_viaduct({"report", (dir / "out").string(), "--no-pdf"}, dir / "report.log") == 0);
  const std::string html = campaign_test::read_file(dir / "out/report.html");
  CHECK(html.find("UNRESOLVED (not resolved by the checks of §3.4") != std::string::npos);
  // No interaction group: comfort is not checked, so the run is incomplete; the title names the
  // unresolved deck acceleration among what is missing, with how to make it.
  CHECK(html.find("INCOMPLETE: required checks were not made") != std::string::npos);
  CHECK(html.find("deck_acceleration (unresolved)") != std::string::npos);
  CHECK(s["outcome"] == "incomplete");
  // The same campaign with the check turned off passes: the status is the convergence check's doing (with
  // sections on every node: at 0.03 s the deck's largest acceleration is at 7 m, which the coverage check
  // would otherwise leave unresolved).
  c["convergence"] = false;
  c["bridge"]["rayleigh_modes"] = {1, 3};  // the damping bracket (2.9 % more at modes 1 and 3) would too, at 1 %
  c["outputs"]["sections_m"] = json::array();
  for (int x = 1; x < 20; ++x) c["outputs"]["sections_m"].push_back(x);
  campaign_test::write_file(dir / "off.json", c.dump(1));
  const int off = campaign_test::run_viaduct({"run", (dir / "off.json").string(), "-o", (dir / "off").string()}, dir / "off.log");
  const json so = json::parse(campaign_test::read_file(dir / "off/summary.json"));
  const json* deck_off = campaign_test::verdict(so, "deck_acceleration");
  REQUIRE(deck_off);
  CHECK((*deck_off)["status"] == "pass");
  CHECK(off == 1);  // comfort is not checked (no interaction group): no PASS (issue 38)
}

TEST_CASE("Deck sections only near the supports are warned about and only over rigid supports refused", "[campaigns][guards]") {
  json c = bare_campaign();
  c["outputs"] = {{"sections_m", {2.0, 18.5}}};  // within the outer quarters of the 20 m span
  const fs::path dir = campaign_test::temp_dir("sections-near-supports");
  campaign_test::write_file(dir / "c.json", c.dump(1));
  campaign_test::run_viaduct({"run", (dir / "c.json").string(), "-o", (dir / "out").string(), "-q", "--no-report"}, dir / "log");
  const json s = json::parse(campaign_test::read_file(dir / "out/summary.json"));
  bool warned = false;
  for (const auto& w : s["warnings"])
    warned = warned || w["message"].get<std::string>().rfind(
                           "/outputs/sections_m: no section lies in the middle half of span 1 (0 to 20 m)", 0) == 0;
  CHECK(warned);
  // ... and the deck acceleration cannot pass on them.
  for (const auto& v : s["verdicts"])
    if (v["id"] == "deck_acceleration") CHECK(v["status"] != "pass");
  // Two spans, sections in the second only: the first is named, the check is incomplete (it passed).
  json two = c;
  two["bridge"]["spans_m"] = {20.0, 12.0};
  two["bridge"]["continuity"] = "continuous";
  two["outputs"]["sections_m"] = {23.0, 26.0, 29.0};
  const std::vector<int> unseen = campaigns::spans_without_middle_section(campaigns::parse_campaign(two));
  CHECK(unseen == std::vector<int>{0});
  two["outputs"]["sections_m"] = {5.0, 26.0};  // 5 m is the first span's quarter point: in its middle half
  CHECK(campaigns::spans_without_middle_section(campaigns::parse_campaign(two)).empty());
  // With mid-span among them, no such warning.
  c["outputs"]["sections_m"] = {2.0, 10.0};
  CHECK(campaigns::campaign_warnings(*campaign_test::parse_and_prepare(c), {}, {}).dump().find("middle half") ==
        std::string::npos);
  // Over the rigid bearings alone every response is exactly zero: refused, naming the key.
  c["outputs"]["sections_m"] = {0.0, 20.0};
  CHECK(campaign_test::pointer_of(c) == "/outputs/sections_m");
  // On elastic bearings the deck moves there: accepted.
  c["bridge"]["supports"] = {{{"x_m", 0.0}, {"vertical", 2.0e9}, {"rotational", "free"}},
                             {{"x_m", 20.0}, {"vertical", 2.0e9}, {"rotational", "free"}}};
  CHECK(campaign_test::pointer_of(c) == "(accepted)");
}

TEST_CASE("The report tabulates the speed refinement, the unresolved peaks first", "[campaigns][guards][report][slow]") {
  const json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "coarse speeds in the report",
   "bridge": {"continuity": "continuous", "spans_m": [20, 20, 20], "EI_Nm2": 4.48e10, "mass_kg_per_m": 11200, "damping_ratio": 0.01, "element_m": 0.5},
   "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A3", "HSLM-A6"]}],
   "speeds": {"from_kmh": 140, "to_kmh": 300, "step_kmh": 20},
   "limits": {"deck_acceleration_ballasted_ms2": {"value": 4.0, "source": "test"}}})");
  const fs::path dir = campaign_test::temp_dir("speed-refinement-report");
  campaign_test::write_file(dir / "c.json", c.dump(1));
  const int status = campaign_test::run_viaduct({"run", (dir / "c.json").string(), "-o", (dir / "out").string()}, dir / "log");
  INFO(campaign_test::read_file(dir / "log"));
  CHECK(status == 1);
  CHECK(campaign_test::run_viaduct({"report", (dir / "out").string()}, dir / "report-log") <= 1);
  const std::string html = campaign_test::read_file(dir / "out/report.html");
  const auto table = html.find("Speed refinement (EN 1991-2 6.4.6.2");
  REQUIRE(table != std::string::npos);
  const auto first = html.find("NOT resolved", table), ok = html.find(">resolved<", table);
  CHECK(first != std::string::npos);
  if (ok != std::string::npos) CHECK(first < ok);
  CHECK(html.find("UNRESOLVED") != std::string::npos);
}

TEST_CASE("A coarse series of speeds for real trains is warned about", "[campaigns][guards][speeds]") {
  json c = campaign_test::small_campaign();
  c["trains"] = json::array({c["trains"][0], c["trains"][1]});  // hslm every 25 km/h, manchester at 150 and 250
  auto says = [](const json& w) {
    return w.dump().find("/trains/1/speeds: steps up to 100 km/h for real trains") != std::string::npos;
  };
  const json w = campaigns::campaign_warnings(*campaign_test::parse_and_prepare(c), {}, {});
  CHECK(says(w));
  CHECK(w.dump().find("/trains/0/speeds") == std::string::npos);  // HSLM: its resonances are predicted and searched
  c["trains"][1]["speeds"] = {{"from_kmh", 150}, {"to_kmh", 250}, {"step_kmh", 5}};
  CHECK_FALSE(says(campaigns::campaign_warnings(*campaign_test::parse_and_prepare(c), {}, {})));
  CHECK(campaigns::campaign_warnings(*campaign_test::parse_and_prepare(c), {}, {}).dump().find("/trains/1/speeds") ==
        std::string::npos);
}

TEST_CASE("Every case runs at least a period of the lowest mode of free vibration after its last axle",
          "[campaigns][guards][free_vibration]") {
  // 45 m, n0 = 2.2 Hz, ζ 0.5 %: HSLM-A1 at 168 km/h leaves the deck swinging harder than while on it.
  const double L = 45.0, n0 = 2.2, m = 45000.0;
  const double EI = std::pow(2.0 * n0 * L * L / M_PI, 2) * m;  // n0 = π/(2L²)·√(EI/m)
  json c = {{"schema", "viaduct-campaign/1"},
            {"name", "test: free vibration"},
            {"bridge", {{"spans_m", {L}}, {"EI_Nm2", EI}, {"mass_kg_per_m", m}, {"damping_ratio", 0.005}, {"element_m", L / 40}}},
            {"outputs", {{"sections_m", {L / 4, L / 2, 3 * L / 4}}}},
            {"solver", {{"dt_s", 0.002}}},
            {"trains", json::array()},
            {"speeds", {{"kmh", {168}}}},
            {"checks", {{"line_speed_kmh", 140}}},
            {"speed_refinement", false},
            {"convergence", false}};
  auto modal = [&](const std::string& name, double fv) {
    return json{{"name", name}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}, {"modal", {{"free_vibration_s", fv}}}};
  };
  c["trains"] = {
      modal("stop", 0.0), modal("long", 10.0 / n0), {{"name", "fe"}, {"solver", "moving_forces"}, {"trains", {"HSLM-A1"}}}};
  json c_long = c;
  c_long["solver"]["free_vibration_s"] = 10.0 / n0;

  auto results = [](const json& cj) {
    const campaigns::Campaign camp = campaigns::parse_campaign(cj);
    const auto prepared = campaigns::prepare(camp);
    std::vector<campaigns::CaseResult> r;
    for (const auto& cs : campaigns::expand_cases(camp)) r.push_back(campaigns::run_case(*prepared, cs));
    return r;
  };
  const auto r = results(c), r_long = results(c_long);
  REQUIRE(r.size() == 3);
  auto metric = [](const campaigns::CaseResult& cr, const std::string& name) {
    for (const auto& [k, v] : cr.metrics)
      if (k == name) return v;
    FAIL("no metric " << name);
    return 0.0;
  };
  // The modal case asked for no free vibration reads what ten periods read; so does the FE case.
  for (const auto& [k, v] : r[1].metrics) {
    INFO(k);
    CHECK(metric(r[0], k) == Approx(v).epsilon(0.005));
  }
  for (const auto& [k, v] : r_long[2].metrics) {
    INFO(k);
    CHECK(metric(r[2], k) == Approx(v).epsilon(0.005));
  }
  // What the floor keeps: the same passage stopped with its last axle reads far lower.
  const campaigns::Campaign camp = campaigns::parse_campaign(c);
  const auto prepared = campaigns::prepare(camp);
  eurocode::ModalRunOptions mo = campaigns::modal_run_options(camp, camp.groups[0]);
  CHECK(mo.free_vibration_s == Approx(1.0 / camp.n0_hz));
  mo.free_vibration_s = 0.0;
  const auto& train = camp.groups[0].trains[0];
  const auto stopped = eurocode::run_modal_passage(*prepared->modal[0], train.axles, 168.0 / 3.6, mo);
  double a_stopped = 0.0;
  for (const auto& s : stopped.sections) a_stopped = std::max(a_stopped, s.max_abs_acceleration_ms2);
  double a_long = 0.0;
  for (const auto& [k, v] : r[1].metrics)
    if (k.rfind("a_", 0) == 0) a_long = std::max(a_long, v);
  CHECK(a_long > 1.15 * a_stopped);
}

TEST_CASE("An FE deck acceleration the Rayleigh fit under-reads is rerun with the damping bracketing the kept modes",
          "[campaigns][guards][damping]") {
  // 20 m on elastic bearings (2·10⁹ N/m), ζ 2 %: modes 8.4 (bending), 23.6 (pitching on the bearings) and
  // 39.4 Hz (bending, at the cut-off, largest at the deck ends). Fitted at modes 1 and 2 the third gets
  // 3.7 %: HSLM-A2 at 270 km/h reads 8.28 m/s² at the exit end; fitted at modes 1 and 3 (no kept mode
  // above 2 %) 11.58, and the modal solver with 2 % on every mode 10.66 (160 steps per period of its highest
  // mode, the default on elastic bearings; 10.80 with the former 20). (Before issue 38 the band limit
  // stopped at 1.2 f_cut: 7.33 and 10.69. Passing to 1.2 f_cut it keeps more of the forced response at
  // 40–59 Hz of the 69 Hz mode, which is large at the deck end: 14.3 with it in the modal sum. Conservative.)
  json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "test: damping fit",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 1.2e11, "mass_kg_per_m": 20000, "damping_ratio": 0.02, "element_m": 0.5,
     "supports": [{"x_m": 0.0, "vertical": 2.0e9, "rotational": "free"}, {"x_m": 20.0, "vertical": 2.0e9, "rotational": "free"}]},
   "outputs": {"sections_m": [10.0, 17.5, 20.0]},
   "limits": {"deck_acceleration_ballasted_ms2": {"value": 12.0, "source": "test: above both fits"}},
   "trains": [{"name": "g", "solver": "moving_forces", "trains": ["HSLM-A2"]}],
   "speeds": {"kmh": [270]}, "solver": {"dt_s": 0.0005},
   "checks": {"deck": "ballasted", "statistic": "max"}, "convergence": false, "speed_refinement": false})");
  int status = -1;
  const json s = campaign_test::run(c, "damping-default", &status);
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(v);
  // The case reads 8.28 with the default fit; the verdict takes the bracketed rerun's larger value (issue 38).
  CHECK(s.at("damping_check")["value"].get<double>() == Approx(8.28).epsilon(3e-3));
  CHECK((*v)["value"].get<double>() == s.at("damping_check")["refined_value"].get<double>());
  CHECK((*v)["status"] == "unresolved");
  CHECK(status == 1);
  const json& d = s.at("damping_check");
  CHECK(d["rayleigh_modes"] == json::array({1, 2}));
  CHECK(d["bracketing_rayleigh_modes"] == json::array({1, 3}));
  CHECK(d["resolved"] == false);
  const double bracketed = d["refined_value"].get<double>();
  CHECK(bracketed > 1.3 * d["value"].get<double>());
  bool warned = false;
  for (const auto& w : s["warnings"]) warned = warned || w["scope"] == "damping/deck_acceleration";
  CHECK(warned);
  // The fit the check suggests: the same value as the rerun, a pass, nothing more to rerun.
  c["bridge"]["rayleigh_modes"] = {1, 3};
  const json fit = campaign_test::run(c, "damping-bracketed", &status);
  CHECK((*campaign_test::verdict(fit, "deck_acceleration"))["value"].get<double>() == Approx(bracketed).epsilon(1e-12));
  CHECK(campaign_test::pass_but_for_hslm_set(*campaign_test::verdict(fit, "deck_acceleration")));  // HSLM-A2 alone
  CHECK_FALSE(fit.contains("damping_check"));
  CHECK(status == 1);
  // The independent side: the modal solver, ζ on every mode, agrees with the bracketed fit, which reads at
  // most 9 % more (what the band limit keeps between f_cut and 1.5 f_cut), never less.
  c["trains"][0]["solver"] = "modal";
  const json modal = campaign_test::run(c, "damping-modal", &status);
  const double a_modal = (*campaign_test::verdict(modal, "deck_acceleration"))["value"].get<double>();
  CHECK(a_modal == Approx(10.66).epsilon(3e-3));
  CHECK(bracketed >= 0.99 * a_modal);
  CHECK(bracketed <= 1.09 * a_modal);
  CHECK_FALSE(modal.contains("damping_check"));
}

TEST_CASE("A Rayleigh fit that damps a kept mode more than twice the bridge's ratio leaves the deck acceleration incomplete",
          "[campaigns][guards][damping]") {
  // A simple span fitted at modes 2 and 3 (4 n0 and 9 n0): mode 1 gets ζ (ω2ω3/ω1 + ω1)/(ω2 + ω3) = 37/13 ζ.
  json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "test: damping fit 2-3",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0,
              "rayleigh_modes": [2, 3]},
   "trains": [{"name": "forces", "trains": ["HSLM-A1"]}],
   "speeds": {"kmh": [150]}, "solver": {"dt_s": 0.001},
   "checks": {"line_speed_kmh": 120, "statistic": "max"}, "convergence": false})");
  const campaigns::Campaign camp = campaigns::parse_campaign(c);
  const auto over = campaigns::rayleigh_overdamped_modes(*campaigns::prepare(camp));
  REQUIRE(over.size() == 1);
  CHECK(over[0].mode == 1);
  CHECK(over[0].damping_ratio == Approx(0.01 * 37.0 / 13.0).epsilon(0.02));  // the FE frequencies are not exactly 4 and 9 n0
  int status = -1;
  const json s = campaign_test::run(c, "damping-overdamped", &status);
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(v);
  CHECK((*v)["status"] == "incomplete");
  CHECK(s["warnings"].dump().find("/bridge/rayleigh_modes: the FE model's Rayleigh damping gives mode 1") != std::string::npos);
  CHECK(status == 1);
  // The default fit at modes 1 and 2 damps mode 3 1.9 × (37/13 for the lowest, (4/9 + 9)/5 for the third):
  // below the factor.
  c["bridge"].erase("rayleigh_modes");
  CHECK(campaigns::rayleigh_overdamped_modes(*campaign_test::parse_and_prepare(c)).empty());
}

TEST_CASE("FE groups get Eq. 6.15 verdicts of their own, as modal groups do", "[campaigns][guards][eq615]") {
  // The same train on the same deck through both solvers: the FE group's (1 + φ'dyn + φ''/2)·S_train
  // and Φ·S_LM71 agree with the modal group's (a campaign of FE groups alone had no Eq. 6.15 entry).
  json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "test: eq 6.15 FE",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 5.1866666666666664e10, "mass_kg_per_m": 50000, "damping_ratio": 0.02, "element_m": 0.5},
   "trains": [{"name": "fe", "solver": "moving_forces", "trains": ["HSLM-A1"]},
              {"name": "modal", "solver": "modal", "trains": ["HSLM-A1"]}],
   "speeds": {"kmh": [250, 260]}, "solver": {"dt_s": 0.001},
   "checks": {"deck": "ballasted", "statistic": "max", "determinant_length_m": 20, "maintenance": "standard"},
   "convergence": false, "speed_refinement": false})");
  const json s = campaign_test::run(c, "eq615-fe");
  for (const std::string q : {"displacement", "moment"}) {
    INFO(q);
    const json* fe = campaign_test::verdict(s, "fe/dynamic_factor_eq_6_15_" + q);
    const json* modal = campaign_test::verdict(s, "modal/dynamic_factor_eq_6_15_" + q);
    REQUIRE(fe);
    REQUIRE(modal);
    CHECK((*fe)["status"] == "info");
    CHECK((*fe)["limit"].get<double>() == Approx((*modal)["limit"].get<double>()).epsilon(1e-9));
    CHECK((*fe)["value"].get<double>() == Approx((*modal)["value"].get<double>()).epsilon(0.03));
    CHECK((*fe)["governing"]["speed_kmh"] == (*modal)["governing"]["speed_kmh"]);
  }
  // FE groups alone: the entries are there.
  c["trains"] = json::array({c["trains"][0]});
  const json fe_only = campaign_test::run(c, "eq615-fe-only");
  CHECK(campaign_test::verdict(fe_only, "fe/dynamic_factor_eq_6_15_displacement"));
  CHECK(campaign_test::verdict(fe_only, "fe/dynamic_factor_eq_6_15_moment"));
}

TEST_CASE("A section over the elastic bearing where the trains enter a bare deck is warned about", "[campaigns][guards]") {
  json c = bare_campaign();
  c["bridge"]["supports"] = json::parse(R"([{"x_m": 0.0, "vertical": 3.5e9, "rotational": "free"},
                                           {"x_m": 20.0, "vertical": 3.5e9, "rotational": "free"}])");
  c["outputs"] = {{"sections_m", {0.0, 10.0, 20.0}}};
  auto warned_at = [&](const json& cj, const std::string& x) {
    const json w = campaigns::campaign_warnings(*campaign_test::parse_and_prepare(cj), {}, {});
    return w.dump().find("the section at x = " + x + " m lies over the elastic bearing") != std::string::npos;
  };
  CHECK(warned_at(c, "0"));
  CHECK_FALSE(warned_at(c, "10"));
  CHECK_FALSE(warned_at(c, "20"));  // where the trains leave, the same model converges
  c["bridge"]["supports"][0]["vertical"] = "rigid";
  CHECK_FALSE(warned_at(c, "0"));
}

TEST_CASE("A deck mode that peaks over an elastic bearing and that no section sees leaves the deck acceleration incomplete",
          "[campaigns][guards][bearings]") {
  // 20 m, 35 t/m on 3.5·10⁹ N/m bearings, HSLM-A (modal): the mid-span section alone read 3.01 m/s², a
  // pass, where x = 17.5 m reaches 4.34 and the deck end 6.27 (the third mode, 39.4 Hz, peaks at the end).
  json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "test: bearings",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 2.1e11, "mass_kg_per_m": 35000, "damping_ratio": 0.02, "element_m": 0.5,
     "supports": [{"x_m": 0.0, "vertical": 3.5e9, "rotational": "free"}, {"x_m": 20.0, "vertical": 3.5e9, "rotational": "free"}]},
   "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A"]}],
   "speeds": {"from_kmh": 150, "to_kmh": 360, "step_kmh": 10},
   "checks": {"deck": "ballasted", "statistic": "max", "line_speed_kmh": 300}, "convergence": false, "speed_refinement": false})");
  const auto unseen = campaigns::unseen_bearing_modes(*campaign_test::parse_and_prepare(c));
  REQUIRE(unseen.size() == 1);
  CHECK(unseen[0].frequency_hz == Approx(39.44).epsilon(2e-3));
  CHECK(unseen[0].x_m == 20.0);
  int status = -1;
  const json s = campaign_test::run(c, "bearings-mid", &status);
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(v);
  CHECK((*v)["value"].get<double>() < 3.5);
  CHECK((*v)["status"] == "incomplete");
  CHECK(status == 1);
  // Sections over the span's last quarter see it: the check is made — and fails, as the end reads more.
  c["outputs"] = {{"sections_m", {2.5, 10.0, 17.5, 20.0}}};
  CHECK(campaigns::unseen_bearing_modes(*campaign_test::parse_and_prepare(c)).empty());
  const json all = campaign_test::run(c, "bearings-all", &status);
  CHECK((*campaign_test::verdict(all, "deck_acceleration"))["status"] == "fail");
  CHECK((*campaign_test::verdict(all, "deck_acceleration"))["value"].get<double>() > 3.5);
  // Rigid supports: nothing to see over them.
  c["bridge"].erase("supports");
  c["outputs"] = {{"sections_m", {10.0}}};
  CHECK(campaigns::unseen_bearing_modes(*campaign_test::parse_and_prepare(c)).empty());
}

TEST_CASE("Sections that miss the deck's largest acceleration or deflection do not pass", "[campaigns][guards][sections]") {
  // Sixth review: one section at 5.5 m of a 20 m span (n0 5 Hz, ζ 1.3 %) passed HSLM-A1 at 3.34 m/s², where
  // mid-span reads 4.02 at 162 km/h. The group's largest case is rerun with sections at every node.
  json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "test: sections",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 2.43e10, "mass_kg_per_m": 15000, "damping_ratio": 0.013, "element_m": 0.5},
   "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A1"]}],
   "speeds": {"from_kmh": 144, "to_kmh": 200, "step_kmh": 1}, "checks": {"line_speed_kmh": 160},
   "outputs": {"sections_m": [5.5]}})");
  int status = -1;
  const json s = campaign_test::run(c, "sections-quarter", &status);
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(v);
  const json& k = s.at("section_check");
  REQUIRE(k["cases"].size() == 1);
  CHECK(k["cases"][0]["value"].get<double>() == Approx(3.34).epsilon(3e-3));  // at 5.5 m
  CHECK(k["cases"][0]["refined_value"].get<double>() == Approx(4.02).epsilon(3e-3));
  CHECK(std::abs(k["cases"][0]["x_m"].get<double>() - 10.0) <= 1.0);
  CHECK((*v)["status"] == "fail");
  CHECK((*v)["value"].get<double>() == k["cases"][0]["refined_value"].get<double>());
  CHECK(status == 1);
  bool warned = false;
  for (const auto& w : s["warnings"]) warned = warned || w["scope"] == "sections/deck_acceleration";
  CHECK(warned);
  // With mid-span among the sections the campaign fails by itself, at what the rerun found.
  c["outputs"]["sections_m"] = {5.5, 10.0};
  const json mid = campaign_test::run(c, "sections-mid", &status);
  CHECK((*campaign_test::verdict(mid, "deck_acceleration"))["status"] == "fail");
  CHECK((*campaign_test::verdict(mid, "deck_acceleration"))["value"].get<double>() ==
        Approx(k["cases"][0]["refined_value"].get<double>()).epsilon(2e-3));
  CHECK_FALSE(mid.contains("section_check"));  // only a pass is rerun
  // A limit above it: the pass at 5.5 m alone is unresolved (4.02 against 3.34 at the section).
  c["outputs"]["sections_m"] = {5.5};
  c["limits"] = {{"deck_acceleration_ballasted_ms2", {{"value", 5.0}, {"source", "test: above both"}}}};
  const json above = campaign_test::run(c, "sections-unresolved", &status);
  CHECK((*campaign_test::verdict(above, "deck_acceleration"))["status"] == "unresolved");
  CHECK(above.at("section_check")["resolved"] == false);
  CHECK(status == 1);
  c.erase("limits");
  // L/600 is read at every node: a softer deck (EI 7.5e9, ζ 2 %) at 100–120 km/h passed at 28.8 mm from the
  // section at 5.5 m, where mid-span deflects 37.7 mm > 33.3.
  c["bridge"]["EI_Nm2"] = 7.5e9;
  c["bridge"]["damping_ratio"] = 0.02;
  c["speeds"] = {{"kmh", {100, 110, 120}}};
  c["checks"]["line_speed_kmh"] = 100;
  c["checks"]["maintenance"] = "careful";  // Φ2, as the 37.7 mm figure
  c["outputs"]["sections_m"] = {5.5};
  const json soft = campaign_test::run(c, "sections-deflection", &status);
  const json* d = campaign_test::verdict(soft, "hslm/vertical_deflection");
  REQUIRE(d);
  CHECK((*d)["status"] == "fail");
  CHECK((*d)["value"].get<double>() == Approx(0.0377).epsilon(3e-3));
  CHECK(std::abs((*d)["governing"]["x_m"].get<double>() - 10.0) <= 0.5);
}

TEST_CASE("Some of HSLM-A1 ... A10 are not the HSLM check: no pass", "[campaigns][guards][hslm]") {
  // Sixth review: HSLM-A1 alone passed a 20 m / 4.3 Hz span at 2.46 m/s² that HSLM-A3 fails at 7.56
  // (EN 1991-2 Table 6.4: the ten trains; Annex E's single critical train is not implemented).
  json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "test: hslm set",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 1.8e10, "mass_kg_per_m": 15000, "damping_ratio": 0.015, "element_m": 0.5},
   "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A1"]}],
   "speeds": {"kmh": [150, 160, 170, 180, 192]}, "checks": {"line_speed_kmh": 160}, "speed_refinement": false,
   "convergence": false})");
  int status = -1;
  const json one = campaign_test::run(c, "hslm-one", &status);
  const json* v = campaign_test::verdict(one, "deck_acceleration");
  REQUIRE(v);
  CHECK((*v)["value"].get<double>() < 3.5);  // what HSLM-A1 gives at these speeds passes by itself
  CHECK(campaign_test::pass_but_for_hslm_set(*v));
  CHECK((*v)["note"].get<std::string>().find("A2, A3, A4, A5, A6, A7, A8, A9, A10") != std::string::npos);
  CHECK(status == 1);
  bool warned = false;
  for (const auto& w : one["warnings"]) warned = warned || w["scope"] == "trains";
  CHECK(warned);
  // The ten: the check is made, and HSLM-A1's pass was no answer.
  c["trains"][0]["trains"] = {"HSLM-A"};
  const json ten = campaign_test::run(c, "hslm-ten", &status);
  const json* t = campaign_test::verdict(ten, "deck_acceleration");
  REQUIRE(t);
  CHECK((*t)["note"].get<std::string>().find("HSLM-A without") == std::string::npos);
  CHECK((*t)["value"].get<double>() > (*v)["value"].get<double>());
}

TEST_CASE("A simple span under 7 m on HSLM-A is not the HSLM check: no pass", "[campaigns][guards][hslm]") {
  // Seventh review: a 5 m span (19.9 Hz) passed HSLM-A at 2.36 m/s², where an HSLM-B of 20 forces of
  // 170 kN at 2.5 m reads 6.63 — EN 1991-2 6.4.6.1.1 Table 6.4 checks L < 7 m with HSLM-B (Fig. 6.13).
  json c = json::parse(R"({"schema": "viaduct-campaign/1", "name": "test: short span",
   "bridge": {"spans_m": [5.0], "EI_Nm2": 4.0e9, "mass_kg_per_m": 40000, "damping_ratio": 0.02, "element_m": 0.25},
   "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A"]}],
   "speeds": {"eurocode": {"max_line_speed_kmh": 160}}, "checks": {"line_speed_kmh": 160}})");
  int status = -1;
  const json s = campaign_test::run(c, "hslm-short-span", &status);
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(v);
  CHECK((*v)["value"].get<double>() < 3.5);  // HSLM-A alone would pass
  CHECK((*v)["status"] == "incomplete");
  CHECK((*v)["note"].get<std::string>().find("asks for HSLM-B") != std::string::npos);
  CHECK(s["passed"] == false);
  CHECK(status == 1);
  bool warned = false;
  for (const auto& w : s["warnings"]) warned = warned || w["scope"] == "trains";
  CHECK(warned);
  // At 7 m the span is HSLM-A's: no such note.
  c["bridge"]["spans_m"] = {7.0};
  const json seven = campaign_test::run(c, "hslm-seven-m", &status);
  const json* t = campaign_test::verdict(seven, "deck_acceleration");
  REQUIRE(t);
  CHECK((*t)["note"].get<std::string>().find("HSLM-B") == std::string::npos);
}
