// The time steps of a campaign (issue 38): chosen when not given — 1/(120 f_cut) for FE groups, per case speed
// for interaction groups from the rail element and the shortest rail wavelength — stated in summary.json, an
// explicit interaction step held to the wavelength rule, and the FE band limit against the modal truncation.
#include <catch2/catch.hpp>

#include <cmath>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/runner.hpp"
#include "engine/model_checks.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/trains.hpp"
#include "campaign_helpers.hpp"
#include "helpers.hpp"

using namespace viaduct;
using namespace viaduct::campaigns;
using json = nlohmann::json;

namespace {
double metric(const CaseResult& r, const std::string& name) {
  for (const auto& [k, v] : r.metrics)
    if (k == name) return v;
  FAIL("no metric " << name << " in " << r.key);
  return 0.0;
}

// A new user's first interaction campaign: the seed deck and track, ICE 2 at 300 km/h, no solver section.
json first_interaction() {
  return json::parse(R"({"schema": "viaduct-campaign/1", "name": "first interaction",
   "bridge": {"mass_includes_track": false, "spans_m": [36.0], "EI_Nm2": 1.722e11, "mass_kg_per_m": 15575, "damping_ratio": 0.005, "element_m": 0.6},
   "track": {"preset": "zhai2004", "approach_m": 30, "after_m": 30, "rail_element_m": 0.2},
   "trains": [{"name": "ice2", "interaction": true, "trains": ["ICE2"], "speeds": {"kmh": [200, 300]}}],
   "checks": {"line_speed_kmh": 250}})");
}
}  // namespace

TEST_CASE("A campaign without dt_s steps 1/(120 f_cut), says so, and re-parses to the same choice", "[campaigns][dt]") {
  json r = campaign_test::small_campaign();
  r.erase("solver");
  r.erase("interaction_solver");
  const Campaign c = parse_campaign(r);
  CHECK(c.solver.dt_auto);
  // The stiffest variant's bare deck (20 m, EI 2e10, 15 t/m: n3 = 40.8 Hz sets f_cut).
  const double f_cut = bare_deck_cutoff_hz(c.bridge);
  CHECK(f_cut == Approx(40.8).epsilon(0.01));
  CHECK(c.solver.dt_s == Approx(1.0 / (120 * f_cut)));
  CHECK(c.solver.dt_rule.find("1/(120 f_cut)") != std::string::npos);
  CHECK(c.normalised["solver"]["dt_s"] == "auto");
  CHECK(c.normalised["interaction_solver"]["dt_s"] == "auto");
  CHECK(parse_campaign(c.normalised).hash == c.hash);
  // The interaction step per speed: D1 (shortest wavelength 3 m) at 300 km/h needs 200 steps per 3 m,
  // finer than 1/(120 f_cut); at 150 km/h 1/(120 f_cut) is finer.
  CHECK(c.shortest_wavelength_m == 3.0);
  const TrainGroup& ia = c.groups[2];
  REQUIRE(ia.solver == GroupSolver::interaction);
  CHECK(case_solver(c, ia, 300 / 3.6).dt_s == Approx(3.0 / 200 / (300 / 3.6)));
  CHECK(case_solver(c, ia, 300 / 3.6).dt_rule.find("shortest rail wavelength") != std::string::npos);
  CHECK(case_solver(c, ia, 150 / 3.6).dt_s == Approx(1.0 / (120 * f_cut)));
  // "dt_s": "auto" says the same; a word that is not "auto" is refused at its pointer.
  r["solver"] = {{"dt_s", "auto"}};
  CHECK(parse_campaign(r).solver.dt_s == c.solver.dt_s);
  r["solver"] = {{"dt_s", "fine"}};
  CHECK(campaign_test::pointer_of(r) == "/solver/dt_s");
}

TEST_CASE("A new user's first interaction campaign at 300 km/h runs with the chosen step", "[campaigns][dt]") {
  // Issue 38: the former default 1 ms gave nu = 0.42 at 300 km/h on 0.2 m rail elements: refused.
  json r = first_interaction();
  CHECK(campaign_test::pointer_of(r) == "(accepted)");
  json given = r;
  given["solver"] = {{"dt_s", 0.001}};
  CHECK(campaign_test::pointer_of(given) == "/solver/dt_s");
  const Campaign c = parse_campaign(r);
  const TrainGroup& g = c.groups[0];
  const SolverSettings fast = case_solver(c, g, 300 / 3.6);
  CHECK(fast.dt_s <= max_element_courant * 0.2 / (300 / 3.6) * (1 + 1e-12));  // the step rule holds
  CHECK(fast.dt_s <= fe_step_s(bare_deck_cutoff_hz(c.bridge)) * (1 + 1e-12));
  // A 1 m dip on a D1 profile: 200 steps over its metre at each speed; an explicit step that gives fewer is
  // refused at its pointer (a 1 m / 0.2 mm rail wave at 300 km/h read +54 kN minimum contact force at
  // nu = 0.2 where 200 steps per metre show the contact loss).
  r["irregularities"] = {
      {"smooth", true},    {"psd", "german_low"},
      {"bands", {"D1"}},   {"sigma_mm", 0.4},
      {"realisations", 1}, {"seed", 1},
      {"dx_m", 0.1},       {"defects", {{{"type", "dip"}, {"x_m", 18.0}, {"length_m", 1.0}, {"depth_mm", 0.2}}}}};
  const Campaign rough = parse_campaign(r);
  CHECK(rough.shortest_wavelength_m == 1.0);
  CHECK(case_solver(rough, rough.groups[0], 300 / 3.6).dt_s == Approx(1.0 / 200 / (300 / 3.6)));
  CHECK(case_solver(rough, rough.groups[0], 200 / 3.6).dt_s == Approx(1.0 / 200 / (200 / 3.6)));
  r["solver"] = {{"dt_s", 0.00048}};  // nu = 0.2 at 300 km/h: the element rule passes, 25 steps per metre do not
  CHECK(campaign_test::pointer_of(r) == "/solver/dt_s");
  CHECK(campaign_test::message_of(r).find("at least 200 are needed") != std::string::npos);
  r["solver"]["force"] = true;
  CHECK(campaign_test::pointer_of(r) == "(accepted)");
  r["solver"] = {{"dt_s", 1.0 / 200 / (300 / 3.6)}};
  CHECK(campaign_test::pointer_of(r) == "(accepted)");
}

TEST_CASE("summary.json states every group's time step and its rule", "[campaigns][dt]") {
  json r = campaign_test::small_campaign();
  r.erase("interaction_solver");
  r["solver"] = {{"dt_s", 0.002}};
  r["trains"] = json::array({r["trains"][0], r["trains"][1]});  // modal and moving forces
  r["convergence"] = false;
  r["speed_refinement"] = false;
  const json s = campaign_test::run(r, "dt-summary");
  REQUIRE(s["groups"].size() == 2);
  CHECK(s["groups"][0]["time_step"]["dt_rule"].get<std::string>().find("modal: 20 steps per period") == 0);
  CHECK(s["groups"][1]["time_step"]["dt_s"] == 0.002);
  CHECK(s["groups"][1]["time_step"]["dt_rule"] == "given");
  r["solver"].erase("dt_s");
  const json a = campaign_test::run(r, "dt-summary-auto");
  CHECK(a["groups"][1]["time_step"]["dt_rule"].get<std::string>().find("auto: 1/(120 f_cut)") == 0);
  CHECK(a["groups"][1]["time_step"]["dt_s"].get<double>() == Approx(1.0 / (120 * 40.8)).epsilon(0.01));
}

TEST_CASE("The FE deck acceleration of a campaign is not below the modal truncation at the same cut-off", "[campaigns][dt]") {
  // Issue 38: the bare 36 m seed deck, Rayleigh at modes 1 and 3 (n3 = f_cut = 36.3 Hz), HSLM-A6 at
  // 360 km/h: the FE group read 1.078 m/s² against the modal group's 1.114 while the band limit ended at f_cut.
  const json r = json::parse(R"({"schema": "viaduct-campaign/1", "name": "band limit",
   "bridge": {"spans_m": [36.0], "EI_Nm2": 1.722e11, "mass_kg_per_m": 15575, "damping_ratio": 0.005, "element_m": 0.3,
              "rayleigh_modes": [1, 3]},
   "solver": {"dt_s": 0.00025},
   "outputs": {"sections_m": [18.0]},
   "trains": [{"name": "fe", "solver": "moving_forces", "trains": ["HSLM-A6"], "speeds": {"kmh": [360]}},
              {"name": "modal", "solver": "modal", "trains": ["HSLM-A6"], "speeds": {"kmh": [360]}, "modal": {"steps_per_period": 160}}],
   "convergence": false, "speed_refinement": false})");
  const Campaign c = parse_campaign(r);
  const auto prepared = prepare(c);
  const auto cases = expand_cases(c);
  REQUIRE(cases.size() == 2);
  const CaseResult fe = run_case(*prepared, cases[0]), modal = run_case(*prepared, cases[1]);
  REQUIRE(fe.status == "ok");
  REQUIRE(modal.status == "ok");
  const double a_fe = metric(fe, "a_filtered_ms2@x=18"), a_modal = metric(modal, "a_filtered_ms2@x=18");
  CHECK(a_modal == Approx(1.114).epsilon(0.005));
  CHECK(a_fe >= 0.99 * a_modal);
  CHECK(a_fe <= 1.03 * a_modal);
}

TEST_CASE("Converged means within 1 %, and the verdict takes the refined rerun's larger value", "[campaigns][convergence]") {
  // Issue 38: the tolerance was 5 % and a 3.0 % change under dt/2 and halved elements was "converged".
  // A 20 m deck, every node a section, the damping bracketing its kept modes: only the convergence check acts.
  json r = json::parse(R"({"schema": "viaduct-campaign/1", "name": "converged",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0,
              "rayleigh_modes": [1, 3]},
   "trains": [{"name": "forces", "trains": [{"name": "two", "axles": [{"offset_m": 0, "load_N": 170000}, {"offset_m": 3, "load_N": 170000}]}]}],
   "speeds": {"kmh": [200, 250]},
   "checks": {"line_speed_kmh": 200},
   "limits": {"deck_acceleration_ballasted_ms2": {"value": 50.0, "source": "test"},
              "deck_acceleration_direct_fastening_ms2": {"value": 50.0, "source": "test"}}})");
  r["outputs"]["sections_m"] = json::array();
  for (int x = 1; x < 20; ++x) r["outputs"]["sections_m"].push_back(x);
  // dt 3 ms: the governing case changes by 2.3 % — not converged.
  r["solver"] = {{"dt_s", 0.003}};
  int status = -1;
  const json coarse = campaign_test::run(r, "converged-coarse", &status);
  CHECK(coarse["convergence"]["tolerance"] == 0.01);
  const json& c3 = coarse["convergence"]["checks"][0];
  CHECK(c3["relative_change"].get<double>() == Approx(0.023).margin(0.003));
  CHECK(c3["converged"] == false);
  const json* v3 = campaign_test::verdict(coarse, "deck_acceleration");
  REQUIRE(v3);
  CHECK((*v3)["status"] == "unresolved");
  CHECK((*v3)["value"].get<double>() == c3["refined_value"].get<double>());  // the larger, refined value
  CHECK(status == 1);
  // dt 2 ms: 0.6 % — converged, a pass, at the refined rerun's value (it reads more).
  r["solver"]["dt_s"] = 0.002;
  const json fine = campaign_test::run(r, "converged-fine", &status);
  const json& c2 = fine["convergence"]["checks"][0];
  CHECK(c2["converged"] == true);
  REQUIRE(c2["refined_value"].get<double>() > c2["value"].get<double>());
  const json* v2 = campaign_test::verdict(fine, "deck_acceleration");
  REQUIRE(v2);
  CHECK((*v2)["status"] == "pass");
  CHECK((*v2)["value"].get<double>() == c2["refined_value"].get<double>());
  CHECK((*v2)["note"].get<std::string>().find("the value is that of the rerun with dt/2 and halved elements") !=
        std::string::npos);
}

TEST_CASE("A modal group on elastic bearings steps 160 per period of its highest mode, 20 on rigid supports", "[campaigns][dt]") {
  // Issue 38 (docs/engine.md "Time step"): the modal acceleration jumps when an axle arrives over an elastic
  // bearing and its sampled peak converges at first order: 20 steps per period read up to 5.6 % off.
  json r = json::parse(R"({"schema": "viaduct-campaign/1", "name": "modal steps",
   "bridge": {"spans_m": [20.0], "EI_Nm2": 1.52e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 0.25},
   "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A"], "speeds": {"kmh": [200]}}]})");
  CHECK(parse_campaign(r).groups[0].modal.steps_per_period == 20.0);
  r["bridge"]["supports"] = {{{"x_m", 0.0}, {"vertical", 1e9}, {"rotational", "free"}},
                             {{"x_m", 20.0}, {"vertical", 1e9}, {"rotational", "free"}}};
  const Campaign c = parse_campaign(r);
  REQUIRE(c.groups[0].modal.steps_per_period == 160.0);
  const auto prepared = prepare(c);
  const eurocode::ModalBasis& basis = *prepared->modal[0];
  double worst20 = 0, worst160 = 0;
  for (int t = 1; t <= 10; ++t)
    for (double kmh : {210.0, 300.0, 390.0}) {
      eurocode::ModalRunOptions o = modal_run_options(c, c.groups[0]);
      o.sections_m = {5.0, 10.0, 17.5};
      auto peak = [&](double n) {
        o.steps_per_period = n;
        double a = 0;
        for (const auto& s : eurocode::run_modal_passage(basis, eurocode::hslm_a_axles(t), kmh / 3.6, o).sections)
          a = std::max(a, s.max_abs_acceleration_ms2);
        return a;
      };
      const double ref = peak(2560);
      worst20 = std::max(worst20, std::abs(peak(20) / ref - 1));
      worst160 = std::max(worst160, std::abs(peak(160) / ref - 1));
    }
  CHECK(worst160 <= 0.01);
  CHECK(worst20 > 0.02);
}

TEST_CASE("The verdict takes the rerun over every deck node where it reads more than the sections", "[campaigns][convergence]") {
  // Issue 38: a 25 m / 8 Hz span, mid-span section only: HSLM-A9 at 249.6 km/h peaks at x = 11 m, 4.9 % above
  // mid-span — within the section check's own 5 %, so resolved, and the verdict is the deck's peak.
  const double L = 25.0, mu = 20000.0, EI = mu * std::pow(8.0 * 2 * L * L / M_PI, 2);
  json r = {{"schema", "viaduct-campaign/1"},
            {"name", "sections"},
            {"bridge", {{"spans_m", {L}}, {"EI_Nm2", EI}, {"mass_kg_per_m", mu}, {"damping_ratio", 0.01}, {"element_m", 1.0}}},
            {"trains", {{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A9"}}, {"speeds", {{"kmh", {249.6}}}}}}},
            {"convergence", false},
            {"speed_refinement", false}};
  const json s = campaign_test::run(r, "sections-larger");
  const json& sc = s.at("section_check");
  REQUIRE(sc["cases"].size() == 1);
  const json& e = sc["cases"][0];
  CHECK(sc["tolerance"] == 0.05);
  CHECK(e["relative_change"].get<double>() == Approx(0.049).margin(0.005));
  CHECK(e["resolved"] == true);
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  REQUIRE(v);
  CHECK((*v)["value"].get<double>() == e["refined_value"].get<double>());
  CHECK((*v)["value"].get<double>() > e["value"].get<double>());
  CHECK((*v)["note"].get<std::string>().find("the value is that of the rerun over every deck node") != std::string::npos);
}
