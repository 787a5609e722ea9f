// A campaign on a viaduct of simply supported decks (issue 39): the FE groups run the whole chain, each
// check is made per deck and per joint or said not made, and what cannot be made per deck is refused.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "campaign_helpers.hpp"
#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/cases/cases.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/procedure/scope.hpp"
#include "campaigns/procedure/track_continuity.hpp"
#include "engine/structure.hpp"
#include "eurocode/modal_solver.hpp"
#include "helpers.hpp"
#include "model_file/model_json.hpp"

using namespace viaduct;
using json = nlohmann::json;

namespace {

using campaign_test::pointer_of;
using campaign_test::verdict;

// Two 25 m decks as tests/eurocode/test_viaduct_hslm.cpp's LM71 joint (EI 4e10, 0.1 m gap), HSLM-A1.
json two_decks() {
  const json deck = {{"spans_m", {25.0}}, {"EI_Nm2", 4.0e10}, {"mass_kg_per_m", 15000}};
  return {{"schema", "viaduct-campaign/1"},
          {"name", "two decks"},
          {"bridge", {{"decks", {deck, deck}}, {"joint_gap_m", 0.1}, {"damping_ratio", 0.01}, {"element_m", 0.5}}},
          {"trains", {{{"name", "hslm"}, {"solver", "moving_forces"}, {"trains", {"HSLM-A1"}}}}},
          {"speeds", {{"kmh", {200, 250}}}},
          {"checks", {{"deck", "ballasted"}, {"line_speed_kmh", 200}}},
          {"convergence", false}};
}

}  // namespace

TEST_CASE("A viaduct campaign: every deck's mid-span by default and the decks in its normalised bridge", "[campaigns][viaduct]") {
  const campaigns::Campaign c = campaigns::parse_campaign(two_decks());
  REQUIRE(c.bridge.n_decks() == 2);
  // The second deck starts after the first deck and the gap: its mid-span is 25.1 + 12.5 m, not 37.5. Each
  // deck's quarter points too (issue 39 item 3); a simply supported deck has no support inside it.
  REQUIRE(c.outputs.sections_m.size() == 6);
  CHECK(c.outputs.sections_m[1] == Approx(12.5));
  CHECK(c.outputs.sections_m[4] == Approx(37.6));
  CHECK(c.outputs.sections_m[3] == Approx(25.1 + 6.25));
  CHECK(c.normalised["bridge"]["decks"].size() == 2);
  CHECK(c.normalised["bridge"]["joint_gap_m"] == 0.1);
  // The normalised campaign re-parses to itself (it once filled in a determinant length a viaduct refuses).
  CHECK_FALSE(c.normalised["checks"].contains("determinant_length_m"));
  CHECK(campaigns::parse_campaign(c.normalised).hash == c.hash);
  // Each deck's own n0 predicts its resonances (the speed refinement).
  CHECK(c.deck_n0_hz.size() == 2);
  // A wider gap is another structure: another hash.
  json wider = two_decks();
  wider["bridge"]["joint_gap_m"] = 0.2;
  CHECK(campaigns::parse_campaign(wider).hash != c.hash);
}

TEST_CASE("Three decks of 20, 30 and 20 m: each deck's mid-span, its deck named from x, each deck's own n0",
          "[campaigns][viaduct]") {
  json three = two_decks();
  three["bridge"]["decks"] = {three["bridge"]["decks"][0], three["bridge"]["decks"][0], three["bridge"]["decks"][0]};
  three["bridge"]["decks"][0]["spans_m"] = {20.0};
  three["bridge"]["decks"][1]["spans_m"] = {30.0};
  three["bridge"]["decks"][2]["spans_m"] = {20.0};
  const campaigns::Campaign c = campaigns::parse_campaign(three);
  REQUIRE(c.outputs.sections_m.size() == 9);  // each deck's quarter points and mid-span
  CHECK(c.outputs.sections_m[4] == Approx(20.1 + 15.0));
  CHECK(c.outputs.sections_m[7] == Approx(50.2 + 10.0));
  CHECK(campaigns::deck_of(c.bridge, c.outputs.sections_m[1]) == 0);
  CHECK(campaigns::deck_of(c.bridge, c.outputs.sections_m[4]) == 1);
  CHECK(campaigns::deck_of(c.bridge, c.outputs.sections_m[7]) == 2);
  CHECK(campaigns::deck_of(c.bridge, c.outputs.sections_m[8]) == 2);
  // A simply supported deck's n0 = (π/2L²)·√(EI/m): the 30 m deck's, the 20 m decks' (2.25 × it).
  REQUIRE(c.deck_n0_hz.size() == 3);
  const double n30 = M_PI / (2 * 30.0 * 30.0) * std::sqrt(4.0e10 / 15000.0);
  CHECK(c.deck_n0_hz[1] == Approx(n30).epsilon(2e-3));
  CHECK(c.deck_n0_hz[0] == Approx(2.25 * n30).epsilon(2e-3));
  CHECK(c.n0_hz == Approx(c.deck_n0_hz[1]));
  CHECK(c.bare_n0_hz == Approx(c.deck_n0_hz[1]));  // a bare viaduct: the same decks
}

TEST_CASE("A viaduct refuses what it cannot check per deck: a bare interaction, one L_Phi", "[campaigns][viaduct]") {
  json modal = two_decks();
  modal["trains"][0]["solver"] = "modal";
  CHECK(pointer_of(modal) == "(accepted)");  // each deck alone (issue 39)
  json bare = two_decks();
  bare["trains"][0]["solver"] = "interaction";
  bare["trains"][0]["trains"] = {"ICE2"};
  CHECK(pointer_of(bare) == "/trains/0");  // as on one deck: the wheels run on the rail
  json lphi = two_decks();
  lphi["checks"]["determinant_length_m"] = 25.0;
  CHECK(pointer_of(lphi) == "/checks/determinant_length_m");
}

// [slow]: 47 s under the sanitizers (2026-12-25, -d yes; CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("A viaduct's moving-force campaign names the deck and checks theta1 + theta2 at its joint",
          "[campaigns][viaduct][slow]") {
  int status = -1;
  const json s = campaign_test::run(two_decks(), "viaduct-two-decks", &status);
  REQUIRE(s.is_object());
  // The deck acceleration over both decks' sections, the governing deck named.
  const json* acc = verdict(s, "deck_acceleration");
  REQUIRE(acc);
  CHECK((*acc)["note"].get<std::string>().find("governs on deck") != std::string::npos);
  // theta1 + theta2 under LM71 (static, rigid bearings) × Phi3 of a 25 m deck, EN 1991-2 Eq. (6.5):
  // 2.16/(√25 − 0.2) + 0.73 = 1.18. The static value is lm71_deck_end_effects', which
  // tests/eurocode/test_viaduct_hslm.cpp holds to the hand influence-line value (1e-5).
  BridgeInput b;
  b.spans_m = {25.0, 25.0};
  b.EI_Nm2 = {4.0e10, 4.0e10};
  b.mass_kg_per_m = {15000.0, 15000.0};
  b.deck_spans = {1, 1};
  b.joint_gap_m = 0.1;
  b.element_m = 0.5;
  const auto e = eurocode::lm71_deck_end_effects(StructureModel::build(b, std::nullopt));
  REQUIRE(e.size() == 3);
  const double phi3 = 2.16 / (std::sqrt(25.0) - 0.2) + 0.73;
  const json* joint = verdict(s, "bridge/joint1-2/end_rotation_between_decks");
  REQUIRE(joint);
  CHECK((*joint)["value"].get<double>() == Approx(phi3 * e[1].rotation_rad).epsilon(1e-9));
  CHECK((*joint)["value"].get<double>() == Approx(1.18 * 3.083e-3).epsilon(5e-4));           // docs/eurocode.md's hand value
  CHECK((*joint)["value"].get<double>() > phi3 * 80e3 * std::pow(25.0, 3) / (12 * 4.0e10));  // more than q alone
  CHECK((*joint)["limit"].get<double>() == Approx(10e-3));
  CHECK((*joint)["status"] == "pass");
  // The joint's step has no limit without the campaign's: not made, the run incomplete.
  const json* step = verdict(s, "bridge/joint1-2/deck_end_displacement_between_decks");
  REQUIRE(step);
  CHECK((*step)["status"] == "not_checked");
  // Each deck's L/600 under its own Phi; the abutment rotation only at the viaduct's two ends.
  CHECK(verdict(s, "bridge/deck1/vertical_deflection"));
  CHECK(verdict(s, "bridge/deck2/vertical_deflection"));
  CHECK(verdict(s, "bridge/deck1/end_rotation_abutment"));
  CHECK(verdict(s, "bridge/deck2/end_rotation_abutment"));
  CHECK_FALSE(verdict(s, "bridge/vertical_deflection"));  // never the chain as one deck
  int abutments = 0;
  for (const auto& v : s["verdicts"]) abutments += v["id"].get<std::string>().find("end_rotation_abutment") != std::string::npos;
  CHECK(abutments == 2);
  // The FE group's dynamic factors per deck (Eq. 6.15): the train's static reference over the whole chain,
  // LM71 on each deck alone with its own Φ3 (25 m: 1.18 × the closed-form 8 935.2 kN·m at mid-span), each
  // deck's own n0; never the chain as one deck.
  CHECK_FALSE(verdict(s, "hslm/dynamic_factor"));
  CHECK_FALSE(verdict(s, "hslm/dynamic_factor_eq_6_15_moment"));
  const json& df = s["dynamic_factors"][0];
  REQUIRE(df["deck_n0_hz"].size() == 2);
  const campaigns::Campaign c = campaigns::parse_campaign(two_decks());
  for (int d = 0; d < 2; ++d) {
    CHECK(df["deck_n0_hz"][d].get<double>() == Approx(c.deck_n0_hz[static_cast<std::size_t>(d)]).epsilon(1e-9));
    const json* m = verdict(s, "hslm/deck" + std::to_string(d + 1) + "/dynamic_factor_eq_6_15_moment");
    REQUIRE(m);
    CHECK((*m)["status"] == "info");
    CHECK((*m)["limit"].get<double>() == Approx(phi3 * 8935.2e3).epsilon(1e-3));
    const double x = (*m)["governing"]["x_m"].get<double>();
    CHECK(campaigns::deck_of(c.bridge, x) == d);
    // Its value by hand from the stored φ'dyn and static moment: (1 + φ'dyn + φ''/2)·M_stat, φ'' of EN 1991-2
    // Annex C with L = 25 m and the deck's n0 at the governing speed.
    const double v = (*m)["governing"]["speed_kmh"].get<double>() / 3.6, L = 25.0, n0 = c.deck_n0_hz[static_cast<std::size_t>(d)];
    const double pp =
        std::max(0.0, std::min(v / 22.0, 1.0) / 100 *
                          (56 * std::exp(-(L / 10) * (L / 10)) + 50 * (L * n0 / 80 - 1) * std::exp(-(L / 20) * (L / 20))));
    bool found = false;
    for (const json& sec : df["trains"][0]["sections"])
      for (std::size_t k = 0; k < df["speeds_kmh"].size(); ++k)
        if (std::abs(sec["x_m"].get<double>() - x) < 1e-9 && std::abs(df["speeds_kmh"][k].get<double>() - v * 3.6) < 1e-6) {
          CHECK(sec["deck"] == d + 1);
          CHECK((*m)["value"].get<double>() ==
                Approx((1 + sec["phi_dyn_M"][k].get<double>() + pp / 2) * sec["static_M_Nm"].get<double>()).epsilon(1e-9));
          found = true;
        }
    CHECK(found);
    CHECK(verdict(s, "hslm/deck" + std::to_string(d + 1) + "/dynamic_factor_eq_6_15_displacement"));
  }
  // Two bare decks share no DOF: deck 2's static reference is deck 1's (the chain's own FE model).
  const json& secs = df["trains"][0]["sections"];
  REQUIRE(secs.size() == 6);
  CHECK(secs[4]["static_M_Nm"].get<double>() == Approx(secs[1]["static_M_Nm"].get<double>()).epsilon(1e-9));
  // Every section's design moment formed (the FE group's, each deck's own n0 and L_Phi).
  for (const json& deck : s["design_load_effects"]["decks"])
    for (const json& sec : deck["sections"]) {
      CHECK(sec["status"] == "info");
      CHECK(sec["trains"]["group"] == "hslm");
      CHECK(sec["design"]["moment_Nm"].is_number());
      CHECK(sec["design"]["shear_N"].is_number());  // the shear and reactions too (the chain's FE entries)
    }
  for (const json& deck : s["design_load_effects"]["decks"]) {
    REQUIRE(deck["supports"].size() == 2);
    for (const json& sup : deck["supports"]) {
      REQUIRE(sup["design"].is_object());
      CHECK(sup["trains_max"]["group"] == "hslm");
      CHECK(sup["design"]["reaction_max_N"].get<double>() >= sup["trains_max"]["reaction_N"].get<double>());
    }
  }
  // Track continuity (summary.json): bare decks share no DOF, so each deck in the chain reads as alone.
  REQUIRE(s["track_continuity"]["decks"].size() == 2);
  for (const json& d : s["track_continuity"]["decks"])
    CHECK(d["ratio_in_chain_to_alone"].get<double>() == Approx(1.0).epsilon(1e-5));
  // Fig. 6.10 / 6.9 per deck, each with its own n0 and span (two equal decks: alike).
  REQUIRE(s["screening"]["decks"].size() == 2);
  CHECK(s["screening"]["decks"][1]["deck"] == 2);
  CHECK(s["screening"]["decks"][0]["figure_6_10"] == s["screening"]["decks"][1]["figure_6_10"]);
  CHECK(s["screening"]["decks"][0].contains("figure_6_9"));  // the campaign gives its line speed
  CHECK(s["outcome"] != "passed");
  CHECK(status != 0);
  // No warning that the between-decks limit is unused: a viaduct uses it.
  for (const auto& w : s["warnings"])
    CHECK(w["message"].get<std::string>().find("end_rotation_between_decks_rad is given but") == std::string::npos);
}

namespace {

// A 25 m and a 20 m deck under HSLM-A1 at 200 km/h and at the 25 m deck's resonance (n0·D = 4.10 × 18 m).
json modal_viaduct() {
  json v = two_decks();
  v["bridge"]["decks"][1]["spans_m"] = {20.0};
  v["trains"][0]["solver"] = "modal";
  v["speeds"] = {{"kmh", {200, 266}}};
  return v;
}

// Deck d of modal_viaduct() as a campaign of its own (the same deck keys as a single bridge).
json deck_alone_campaign(int d) {
  json one = modal_viaduct();
  json bridge = one["bridge"]["decks"][d];
  bridge["damping_ratio"] = one["bridge"]["damping_ratio"];
  bridge["element_m"] = one["bridge"]["element_m"];
  one["bridge"] = bridge;
  return one;
}

// Every case's metrics, run in process, in expansion order.
std::vector<std::vector<std::pair<std::string, double>>> case_metrics_of(const campaigns::Campaign& c) {
  const auto p = campaigns::prepare(c);
  std::vector<std::vector<std::pair<std::string, double>>> out;
  for (const campaigns::Case& cs : campaigns::expand_cases(c)) {
    const campaigns::CaseResult r = campaigns::run_case(*p, cs);
    REQUIRE(r.status == "ok");
    out.push_back(r.metrics);
  }
  return out;
}

}  // namespace

TEST_CASE("A viaduct's modal group runs each deck alone: its cases equal each deck's own campaign", "[campaigns][viaduct]") {
  const campaigns::Campaign chain = campaigns::parse_campaign(modal_viaduct());
  // Each deck's quarter points and mid-span (the default sections): 6.25, 12.5, 18.75 and 25.1 + 5, 10, 15.
  REQUIRE(chain.outputs.sections_m.size() == 6);
  const auto on_chain = case_metrics_of(chain);
  const double deck_start[2] = {0.0, 25.1};
  double worst = 0.0;
  for (int d = 0; d < 2; ++d) {
    const campaigns::Campaign one = campaigns::parse_campaign(deck_alone_campaign(d));
    REQUIRE(one.outputs.sections_m.size() == 3);
    const auto alone = case_metrics_of(one);
    REQUIRE(alone.size() == on_chain.size());
    for (const double x : one.outputs.sections_m)
      for (std::size_t k = 0; k < alone.size(); ++k)
        for (const auto q : {campaigns::metric_name::deck_acceleration, campaigns::metric_name::displacement,
                             campaigns::metric_name::bending_moment}) {
          const auto a = campaigns::stored_metric(alone[k], campaigns::metric_name::at_section(q, x));
          const auto b = campaigns::stored_metric(on_chain[k], campaigns::metric_name::at_section(q, x + deck_start[d]));
          REQUIRE(a);
          REQUIRE(b);
          CHECK(*b == Approx(*a).epsilon(3e-3));
          worst = std::max(worst, std::abs(*b / *a - 1));
        }
  }
  INFO("worst relative difference, chain vs each deck alone: " << worst);  // 1.8e-3 (docs/campaign.md)
  CHECK(worst > 0.0);                                                      // two passages, not one read twice
  // Each deck's modes up to its own EN cut-off, together: the 25 m deck's and the 20 m deck's.
  eurocode::ModalBasisOptions bo;
  const StructureModel bare = StructureModel::build(campaigns::modal_bridge(chain.bridge, chain.track), std::nullopt);
  const eurocode::ModalBasis both = eurocode::build_deck_modal_basis(bare, bo);
  int kept = 0;
  for (int d = 0; d < 2; ++d)
    kept += eurocode::build_modal_basis(StructureModel::build(deck_alone(bare.bridge_input(), d), std::nullopt), bo).n_modes();
  CHECK(both.n_modes() == kept);
  CHECK(both.n0_hz == Approx(chain.deck_n0_hz[0]));
}

TEST_CASE("A viaduct's modal group: the dynamic factors per deck, each with its own static reference, n0 and Phi",
          "[campaigns][viaduct]") {
  const json s = campaign_test::run(modal_viaduct(), "viaduct-modal");
  REQUIRE(s.is_object());
  const json* acc = verdict(s, "deck_acceleration");
  REQUIRE(acc);
  CHECK((*acc)["note"].get<std::string>().find("each deck alone in a modal one: governs on deck 1") != std::string::npos);
  CHECK_FALSE(verdict(s, "hslm/dynamic_factor"));                       // made, per deck
  CHECK_FALSE(verdict(s, "hslm/dynamic_factor_eq_6_15_displacement"));  // never the chain as one deck
  std::vector<double> deck_peaks;
  for (int d = 0; d < 2; ++d) {
    const json alone = campaign_test::run(deck_alone_campaign(d), "viaduct-modal-deck" + std::to_string(d + 1));
    for (const char* which : {"displacement", "moment"}) {
      const json* v = verdict(s, "hslm/deck" + std::to_string(d + 1) + "/dynamic_factor_eq_6_15_" + which);
      const json* a = verdict(alone, std::string("hslm/dynamic_factor_eq_6_15_") + which);
      REQUIRE(v);
      REQUIRE(a);
      CHECK((*v)["value"].get<double>() == Approx((*a)["value"].get<double>()).epsilon(3e-3));
      CHECK((*v)["limit"].get<double>() == Approx((*a)["limit"].get<double>()).epsilon(1e-9));  // the deck's own Φ × LM71
      CHECK((*v)["governing"]["x_m"].get<double>() ==
            Approx((*a)["governing"]["x_m"].get<double>() + (d == 0 ? 0.0 : 25.1)).margin(1e-9));
    }
    // Its L/600 the bridge's per deck, as for FE groups.
    CHECK(verdict(s, "bridge/deck" + std::to_string(d + 1) + "/vertical_deflection"));
    // Its deck acceleration (issue 39): the largest of the deck-alone campaign's cells over its sections, a run
    // of its own; the campaign's deck_acceleration the largest of the decks'.
    const json* acc_d = verdict(s, "bridge/deck" + std::to_string(d + 1) + "/deck_acceleration");
    REQUIRE(acc_d);
    double alone_peak = 0.0;
    for (const json& cell : alone["cells"])
      for (const auto& [name, m] : cell["metrics"].items())
        if (campaigns::parse_metric_name(name).metric == campaigns::metric_name::deck_acceleration)
          alone_peak = std::max(alone_peak, m["statistic"].get<double>());
    REQUIRE(alone_peak > 0);
    CHECK((*acc_d)["value"].get<double>() == Approx(alone_peak).epsilon(3e-3));
    CHECK((*acc_d)["limit"] == (*acc)["limit"]);
    CHECK(campaigns::deck_of(campaigns::parse_campaign(modal_viaduct()).bridge, (*acc_d)["governing"]["x_m"].get<double>()) == d);
    CHECK((*acc_d)["value"].get<double>() <= (*acc)["value"].get<double>());
    deck_peaks.push_back((*acc_d)["value"].get<double>());
    // The status: above the limit a fail on its own; the governing deck's the campaign's.
    if ((*acc_d)["value"].get<double>() > (*acc)["limit"].get<double>()) CHECK((*acc_d)["status"] == "fail");
    if (d == 0) CHECK((*acc_d)["status"] == (*acc)["status"]);  // governs on deck 1 (above)
  }
  CHECK(*std::max_element(deck_peaks.begin(), deck_peaks.end()) == (*acc)["value"].get<double>());
  // φ'dyn of every deck's sections in the group's entry, each named with its deck.
  REQUIRE(s["dynamic_factors"].size() == 1);
  const json& sections = s["dynamic_factors"][0]["trains"][0]["sections"];
  REQUIRE(sections.size() == 6);  // each deck's quarter points and mid-span
  CHECK(sections[2]["deck"] == 1);
  CHECK(sections[4]["deck"] == 2);
  CHECK(sections[4]["x_m"].get<double>() == Approx(35.1));
}

// [slow]: 253 s under the sanitizers (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("A viaduct's joint step: checked against limits.deck_end_displacement_m with its source, not_checked without",
          "[campaigns][viaduct][slow]") {
  // Elastic bearings of 2 GN/m at every deck end: the step under LM71 is 0.753 mm (tests/eurocode/
  // test_viaduct_hslm.cpp, by hand), × Φ3(25 m) = 1.18 here.
  json soft = two_decks();
  for (json& d : soft["bridge"]["decks"]) d["supports"] = {{{"x_m", 0.0}, {"vertical", 2e9}}, {{"x_m", 25.0}, {"vertical", 2e9}}};
  const campaigns::Campaign c = campaigns::parse_campaign(soft);
  const auto e = eurocode::lm71_deck_end_effects(StructureModel::build(c.bridge, std::nullopt));
  REQUIRE(e.size() == 3);
  const double phi3 = 2.16 / (std::sqrt(25.0) - 0.2) + 0.73;
  const double step = phi3 * e[1].displacement_m;
  CHECK(step == Approx(1.18 * 0.753e-3).epsilon(2e-3));
  const std::string id = "bridge/joint1-2/deck_end_displacement_between_decks";
  // The abutments (EN 1991-2 6.5.4.5.2 at a deck end next to the embankment as at a joint): the deck end's own
  // w = R_max / k by hand, R_max = LM71 with its first axle over the bearing, the 80 kN/m from 0.8 m past
  // the fourth axle to the far end (simply supported 25 m: 1 506.2 kN), × Φ3.
  const double L = 25.0, a_sum = 0.0 + 1.6 + 3.2 + 4.8, u0 = 4.8 + 0.8;
  const double R_max = 250e3 * (4 - a_sum / L) + 80e3 * ((L - u0) - (L * L - u0 * u0) / (2 * L));
  CHECK(R_max == Approx(1506.2e3).epsilon(1e-4));
  const double abut = phi3 * R_max / 2e9;
  CHECK(phi3 * e[0].displacement_m == Approx(abut).epsilon(2e-3));
  const std::vector<std::string> abutments{"bridge/deck1/deck_end_displacement_abutment",
                                           "bridge/deck2/deck_end_displacement_abutment"};
  {  // without the limit: its value, not_checked (the clause's 3 mm / 2 mm are not confirmed)
    const json s = campaign_test::run(soft, "viaduct-step-none");
    const json* v = verdict(s, id);
    REQUIRE(v);
    CHECK((*v)["status"] == "not_checked");
    CHECK((*v)["value"].get<double>() == Approx(step).epsilon(1e-9));
    for (const std::string& a : abutments) {
      INFO(a);
      const json* va = verdict(s, a);
      REQUIRE(va);
      CHECK((*va)["status"] == "not_checked");
      // Within 4e-3: LM71 is placed every 0.05 m (checks.static_step_m); at the far end (x = 50.1 m) that
      // misses the first-axle-over-the-bearing position by a part of a step (0.34 % low, seen), never above.
      CHECK((*va)["value"].get<double>() == Approx(abut).epsilon(4e-3));
      CHECK((*va)["value"].get<double>() <= abut * (1 + 1e-9));
      CHECK((*va)["note"].get<std::string>().find("limits.deck_end_displacement_m") != std::string::npos);
      CHECK((*va)["clause"] == "EN 1991-2 6.5.4.5.2");
    }
    // At the first and the last deck end only (the deck ends at the joint are the joint's step).
    CHECK((*verdict(s, abutments[0]))["governing"]["x_m"].get<double>() == Approx(0.0).margin(1e-9));
    CHECK((*verdict(s, abutments[1]))["governing"]["x_m"].get<double>() == Approx(50.1));
  }
  for (const double limit : {2e-3, 0.5e-3}) {  // 2 mm passes the 0.89 mm step, 0.5 mm fails it
    json given = soft;
    given["limits"]["deck_end_displacement_m"] = {{"value", limit}, {"source", "the railway's rule for this line (test)"}};
    const json s = campaign_test::run(given, "viaduct-step-" + std::to_string(static_cast<int>(limit * 1e4)));
    const json* v = verdict(s, id);
    REQUIRE(v);
    CHECK((*v)["status"] == (limit > step ? "pass" : "fail"));
    CHECK((*v)["value"].get<double>() == Approx(step).epsilon(1e-9));
    CHECK((*v)["limit"].get<double>() == limit);
    CHECK((*v)["limit_source"] == "the railway's rule for this line (test)");
    CHECK(s["limits"]["deck_end_displacement_m"]["value"] == limit);
    for (const std::string& a : abutments) {  // the abutments against the same limit
      INFO(a);
      const json* va = verdict(s, a);
      REQUIRE(va);
      CHECK((*va)["status"] == (limit > abut ? "pass" : "fail"));
      CHECK((*va)["value"].get<double>() == Approx(abut).epsilon(4e-3));
      CHECK((*va)["limit"].get<double>() == limit);
    }
  }
  // Its source is mandatory, as every limit's; a value in mm is refused at its pointer.
  json unsourced = soft;
  unsourced["limits"]["deck_end_displacement_m"] = {{"value", 2e-3}};
  CHECK(pointer_of(unsourced) == "/limits/deck_end_displacement_m/source");
  json in_mm = soft;
  in_mm["limits"]["deck_end_displacement_m"] = {{"value", 2.0}, {"source", "2 mm typed as 2"}};
  CHECK(pointer_of(in_mm) == "/limits/deck_end_displacement_m/value");
}

TEST_CASE(
    "A single deck's end displacement at its abutments: checked against the limit, not_checked without, none on rigid bearings",
    "[campaigns][viaduct][deck_end]") {
  // One 25 m deck on 2 GN/m bearings, HSLM-A1 on the modal solver at one speed (a second of CPU).
  json one = {{"schema", "viaduct-campaign/1"},
              {"name", "one deck on bearings"},
              {"bridge",
               {{"spans_m", {25.0}},
                {"EI_Nm2", 4.0e10},
                {"mass_kg_per_m", 15000},
                {"damping_ratio", 0.01},
                {"element_m", 0.5},
                {"supports", {{{"x_m", 0.0}, {"vertical", 2e9}}, {{"x_m", 25.0}, {"vertical", 2e9}}}}}},
              {"trains", {{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}, {"speeds", {{"kmh", {200}}}}}}},
              {"checks", {{"deck", "ballasted"}, {"line_speed_kmh", 160}}},
              {"convergence", false}};
  // By hand (as the joint-step test): R_max = 1 506.2 kN at either bearing, w = R_max / k, × Φ3(25 m).
  const double L = 25.0, u0 = 5.6, phi3 = 2.16 / (std::sqrt(L) - 0.2) + 0.73;
  const double R_max = 250e3 * (4 - 9.6 / L) + 80e3 * ((L - u0) - (L * L - u0 * u0) / (2 * L));
  const double w = phi3 * R_max / 2e9;
  auto abutment_verdicts = [](const json& s) {
    std::vector<json> out;
    for (const json& v : s["verdicts"])
      if (v["id"].get<std::string>().rfind("bridge/deck_end_displacement_abutment", 0) == 0) out.push_back(v);
    return out;
  };
  {  // without the limit (the clause's values are unconfirmed: no default): not_checked at both ends, naming
     // the key, so the run is incomplete, never a pass that skipped the check
    const json s = campaign_test::run(one, "single-deck-end-none");
    const std::vector<json> v = abutment_verdicts(s);
    REQUIRE(v.size() == 2);
    for (const json& a : v) {
      CHECK(a["status"] == "not_checked");
      CHECK(a["value"].get<double>() == Approx(w).epsilon(4e-3));
      CHECK(a["note"].get<std::string>().find("limits.deck_end_displacement_m") != std::string::npos);
    }
    CHECK(s["outcome"] != "pass");
  }
  {  // on rigid bearings the deck's ends do not move: nothing to check, no verdict
    json rigid = one;
    rigid["bridge"].erase("supports");
    CHECK(abutment_verdicts(campaign_test::run(rigid, "single-deck-end-rigid")).empty());
  }
  one["limits"]["deck_end_displacement_m"] = {{"value", 0.8e-3}, {"source", "the railway's rule for this line (test)"}};
  const json s = campaign_test::run(one, "single-deck-end-limit");
  const std::vector<json> v = abutment_verdicts(s);
  REQUIRE(v.size() == 2);  // both ends, ids made unique by their x
  CHECK(v[0]["id"] != v[1]["id"]);
  for (const json& a : v) {
    INFO(a.dump());
    // Within 4e-3: the LM71 positions are scanned every 0.05 m (checks.static_step_m), which at x = 25 m
    // misses the exact first-axle-over-the-bearing position by a part of a step (0.34 % low, seen).
    CHECK(a["value"].get<double>() == Approx(w).epsilon(4e-3));
    CHECK(a["value"].get<double>() <= w * (1 + 1e-9));     // a scan never exceeds the true maximum
    CHECK(a["status"] == (w < 0.8e-3 ? "pass" : "fail"));  // 0.89 mm against 0.8 mm: fails
    CHECK(a["limit_source"] == "the railway's rule for this line (test)");
  }
  CHECK(w > 0.8e-3);
  CHECK(s["outcome"] == "fail");
}

TEST_CASE("A campaign's deck of segments: normalised with them, the track's mass on each, its own hash",
          "[campaigns][viaduct][segments]") {
  json haunched = two_decks();
  haunched["bridge"]["decks"][1] = {{"spans_m", {25.0}},
                                    {"segments",
                                     {{{{"length_m", 3.0}, {"EI_Nm2", 8.0e10}, {"mass_kg_per_m", 17000}},
                                       {{"length_m", 19.0}, {"EI_Nm2", 4.0e10}, {"mass_kg_per_m", 15000}},
                                       {{"length_m", 3.0}, {"EI_Nm2", 8.0e10}, {"mass_kg_per_m", 17000}}}}}};
  const campaigns::Campaign c = campaigns::parse_campaign(haunched);
  REQUIRE(c.bridge.segments.size() == 2);
  CHECK(c.bridge.segments[0].empty());
  REQUIRE(c.bridge.segments[1].size() == 3);
  CHECK(c.bridge.mass_kg_per_m[1] == Approx((6 * 17000.0 + 19 * 15000.0) / 25));  // the span's mean
  CHECK(c.normalised["bridge"]["decks"][1]["segments"][0].size() == 3);
  CHECK_FALSE(c.normalised["bridge"]["decks"][1].contains("EI_Nm2"));
  CHECK(campaigns::parse_campaign(c.normalised).hash == c.hash);  // re-parses to itself
  CHECK(c.hash != campaigns::parse_campaign(two_decks()).hash);
  // The stiffer ends raise deck 2's own n0 a little (0.4 %: the first mode bends little near the bearings).
  REQUIRE(c.deck_n0_hz.size() == 2);
  CHECK(c.deck_n0_hz[1] / c.deck_n0_hz[0] - 1 > 2e-3);
  // The modal groups' bridge carries the track's mass on every segment, as on every uniform span.
  const std::optional<TrackInput> track = parse_track("zhai2004", "/track");
  const BridgeInput mb = campaigns::modal_bridge(c.bridge, track);
  const double mt = track_mass_on_deck_kg_per_m(track);
  CHECK(mb.segments[1][0].mass_kg_per_m == Approx(17000 + mt));
  CHECK(mb.segments[1][1].mass_kg_per_m == Approx(15000 + mt));
  CHECK(mb.mass_kg_per_m[0] == Approx(15000 + mt));
  // Segments that miss the span: refused at the deck's span, with the span's length.
  json short_one = haunched;
  short_one["bridge"]["decks"][1]["segments"][0][1]["length_m"] = 18.0;
  CHECK(pointer_of(short_one) == "/bridge/decks/1/segments/0");
  CHECK(campaign_test::message_of(short_one).find("found segments of 24 m in all, expected the span's 25 m") !=
        std::string::npos);
  // An uncertain EI of a bridge of segments is refused at its pointer, not sampled on the span's mean.
  json one = two_decks();
  one["bridge"] = haunched["bridge"]["decks"][1];
  one["bridge"]["damping_ratio"] = 0.01;
  one["bridge"]["element_m"] = 0.5;
  one["uncertain"] = {{"parameters",
                       {{{"pointer", "/bridge/EI_Nm2"},
                         {"name", "EI"},
                         {"distribution", "normal"},
                         {"mean", 4e10},
                         {"cov", 0.1},
                         {"lower", 3e10},
                         {"upper", 5e10},
                         {"source", "test"}}}},
                      {"samples", 8}};
  CHECK(pointer_of(one) == "/uncertain/parameters/0/pointer");
  CHECK(campaign_test::message_of(one).find("given as \"segments\"") != std::string::npos);
}

// [slow]: 39 s under the sanitizers (2026-12-25, -d yes; CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("Track continuity: each deck's peak in the chain beside the same case over the deck alone",
          "[campaigns][viaduct][continuity][slow]") {
  // Issue 39: the report shows what the track's continuity over the joint does. Two 25 m decks on the
  // zhai2004 ballasted track, six coaches of 18 m on two 170 kN axles (HSLM-A1's, a short train: a short passage)
  // at 250 km/h as moving forces over the chain; one case.
  json tracked = two_decks();
  tracked["track"] = "zhai2004";
  tracked["bridge"]["mass_includes_track"] = false;
  tracked["speeds"] = {{"kmh", {250}}};
  json axles = json::array();
  for (int coach = 0; coach < 6; ++coach)
    for (const double x : {0.0, 2.0}) axles.push_back({{"offset_m", 18.0 * coach + x}, {"load_N", 170e3}});
  tracked["trains"][0]["trains"] = {{{"name", "bogies"}, {"axles", axles}}};
  const campaigns::Campaign c = campaigns::parse_campaign(tracked);
  const auto p = campaigns::prepare(c);
  const std::vector<campaigns::Case> cases = campaigns::expand_cases(c);
  REQUIRE(cases.size() == 1);
  const std::vector<campaigns::CaseResult> results{campaigns::run_case(*p, cases[0])};
  REQUIRE(results[0].status == "ok");
  const json tc = campaigns::track_continuity_rerun(*p, cases, results);
  REQUIRE(tc["decks"].size() == 2);
  // The same case as a campaign of deck 1 alone (the deck keys as a single bridge, the same track): its
  // peak at the deck's sections is the "alone" side.
  json one = tracked;
  one["bridge"] = two_decks()["bridge"]["decks"][0];
  for (const char* k : {"damping_ratio", "element_m", "mass_includes_track"}) one["bridge"][k] = tracked["bridge"][k];
  const campaigns::Campaign oc = campaigns::parse_campaign(one);
  const campaigns::CaseResult alone = campaigns::run_case(*campaigns::prepare(oc), campaigns::expand_cases(oc)[0]);
  double a_alone = 0.0, a_chain = 0.0;
  for (const double x : oc.outputs.sections_m) {
    a_alone = std::max(a_alone, *campaigns::stored_metric(alone.metrics, campaigns::metric_name::at_section(
                                                                             campaigns::metric_name::deck_acceleration, x)));
    a_chain = std::max(a_chain, *campaigns::stored_metric(results[0].metrics, campaigns::metric_name::at_section(
                                                                                  campaigns::metric_name::deck_acceleration, x)));
  }
  const json& d1 = tc["decks"][0];
  CHECK(d1["status"] == "info");
  CHECK(d1["case"] == cases[0].key);
  CHECK(d1["in_chain"]["deck_acceleration_ms2"].get<double>() == a_chain);  // the stored case
  CHECK(d1["alone"]["deck_acceleration_ms2"].get<double>() == Approx(a_alone).epsilon(1e-9));
  INFO("deck 1: in the chain " << a_chain << " m/s2, alone " << a_alone);  // 1.970 against 1.9615
  // The track couples the decks: deck 1 +0.43 %, deck 2 -0.48 % (bare decks: below 1e-6).
  CHECK(d1["ratio_in_chain_to_alone"].get<double>() > 1.002);
  CHECK(tc["decks"][1]["ratio_in_chain_to_alone"].get<double>() < 0.998);
  CHECK(tc["decks"][1]["alone"]["x_m"].get<double>() > 25.1);  // deck 2's sections along the line
  // (Without the track the decks share no DOF: in the chain = alone, test `A viaduct's moving-force campaign …`.)
  // One deck: nothing to compare.
  json single = one;
  const campaigns::Campaign sc = campaigns::parse_campaign(single);
  CHECK(campaigns::track_continuity_rerun(*campaigns::prepare(sc), campaigns::expand_cases(sc), {}).is_null());
}

// Issue 39: each deck its own damping ratio, Table 6.6 row and damping source.
TEST_CASE("A viaduct's decks each damped at their own ratio: each deck's modal cases equal its own campaign's",
          "[campaigns][viaduct]") {
  json v = modal_viaduct();
  v["bridge"]["decks"][1]["damping_ratio"] = 0.025;  // deck 1 takes the bridge's 1 %
  const campaigns::Campaign chain = campaigns::parse_campaign(v);
  REQUIRE(chain.bridge.deck_damping_ratio == std::vector<double>{0.01, 0.025});
  CHECK(chain.normalised["bridge"]["decks"][1]["damping_ratio"] == 0.025);
  CHECK(campaigns::parse_campaign(chain.normalised).hash == chain.hash);  // the normalised form re-parses alike
  CHECK(chain.hash != campaigns::parse_campaign(modal_viaduct()).hash);
  const auto on_chain = case_metrics_of(chain);
  const double deck_start[2] = {0.0, 25.1};
  for (int d = 0; d < 2; ++d) {
    json alone = deck_alone_campaign(d);
    alone["bridge"]["damping_ratio"] = d == 0 ? 0.01 : 0.025;
    const campaigns::Campaign one = campaigns::parse_campaign(alone);
    const auto metrics = case_metrics_of(one);
    REQUIRE(metrics.size() == on_chain.size());
    for (const double x : one.outputs.sections_m)
      for (std::size_t k = 0; k < metrics.size(); ++k) {
        const auto a = campaigns::stored_metric(metrics[k],
                                                campaigns::metric_name::at_section(campaigns::metric_name::deck_acceleration, x));
        const auto b = campaigns::stored_metric(
            on_chain[k], campaigns::metric_name::at_section(campaigns::metric_name::deck_acceleration, x + deck_start[d]));
        REQUIRE(a);
        REQUIRE(b);
        CHECK(*b == Approx(*a).epsilon(3e-3));
      }
  }
  // Deck 2 at the bridge's 1 % instead reads another (larger) acceleration: the ratio reached its deck.
  const auto at_one = case_metrics_of(campaigns::parse_campaign(modal_viaduct()));
  const auto mid2 = campaigns::metric_name::at_section(campaigns::metric_name::deck_acceleration, 25.1 + 10.0);
  double ratio = 0.0;
  for (std::size_t k = 0; k < at_one.size(); ++k)
    ratio = std::max(ratio, *campaigns::stored_metric(at_one[k], mid2) / *campaigns::stored_metric(on_chain[k], mid2));
  CHECK(ratio > 1.05);
}

TEST_CASE("A viaduct's damping above Table 6.6 is judged deck by deck, each with its own row, span and source",
          "[campaigns][viaduct]") {
  json v = modal_viaduct();  // deck 1 25 m, deck 2 20 m, the bridge's 1.05 % on both
  v["bridge"]["damping_ratio"] = 0.0105;
  v["bridge"]["bridge_type"] = "prestressed_concrete";
  // EN 1991-2 Table 6.6 + Eq. (6.13): prestressed 25 m 1 % + Δζ 0.0675/1.1319 = 0.06 % = 1.06 % (1.05 % within
  // it); steel or composite 20 m 0.5 % + Δζ 0.118/0.398 = 0.30 % = 0.80 % (1.05 % above it).
  CHECK(campaigns::damping_above_table_6_6(campaigns::parse_campaign(v)).empty());
  v["bridge"]["decks"][1]["bridge_type"] = "steel_or_composite";
  const campaigns::Campaign steel = campaigns::parse_campaign(v);
  CHECK(steel.normalised["bridge"]["decks"][1]["bridge_type"] == "steel_or_composite");
  CHECK_FALSE(steel.normalised["bridge"]["decks"][0].contains("bridge_type"));
  const std::string above = campaigns::damping_above_table_6_6(steel);
  INFO(above);
  CHECK(above.find("hslm deck 2 ζ = 1.05 % > 0.79") != std::string::npos);
  CHECK(above.find("deck 1") == std::string::npos);
  bool named = false;
  for (const std::string& s : campaigns::checks_it_cannot_make(steel))
    named = named || s.find("hslm deck 2") != std::string::npos;
  CHECK(named);
  // Its own ratio within the row, or its own source: nothing without a source.
  json own = v;
  own["bridge"]["decks"][1]["damping_ratio"] = 0.007;
  CHECK(campaigns::damping_above_table_6_6(campaigns::parse_campaign(own)).empty());
  json sourced = v;
  sourced["bridge"]["decks"][1]["damping_source"] = "measured on the deck, report 12";
  const campaigns::Campaign s = campaigns::parse_campaign(sourced);
  CHECK_FALSE(campaigns::damping_above_table_6_6(s).empty());
  CHECK(campaigns::damping_above_table_6_6(s, nullptr, true).empty());
  // A deck's row spelled wrong is refused at its pointer; the Rayleigh modes stay one pair for all.
  json bad = v;
  bad["bridge"]["decks"][1]["bridge_type"] = "timber";
  CHECK(pointer_of(bad) == "/bridge/decks/1/bridge_type");
  bad = v;
  bad["bridge"]["decks"][0]["rayleigh_modes"] = {1, 3};
  CHECK(pointer_of(bad) == "/bridge/decks/0/rayleigh_modes");
  bad = v;
  bad["bridge"]["decks"][0]["damping_ratio"] = 0.6;
  CHECK(pointer_of(bad) == "/bridge/decks/0/damping_ratio");
}

TEST_CASE("A viaduct run: the deck damped above its row without a source is incomplete on its own account",
          "[campaigns][viaduct][slow]") {
  json v = modal_viaduct();
  v["bridge"]["damping_ratio"] = 0.0105;
  v["bridge"]["bridge_type"] = "prestressed_concrete";
  v["bridge"]["decks"][1]["bridge_type"] = "steel_or_composite";
  const json s = campaign_test::run(v, "viaduct-deck-damping");
  REQUIRE(s.is_object());
  const json& rule = s["damping_rule"];
  REQUIRE(rule["decks"].size() == 2);
  CHECK(rule["decks"][1]["bridge_type"] == "steel_or_composite");
  CHECK(rule["decks"][0]["bridge_type"] == "prestressed_concrete");
  const json* deck2 = verdict(s, "bridge/deck2/deck_acceleration");
  const json* deck1 = verdict(s, "bridge/deck1/deck_acceleration");
  const json* all = verdict(s, "deck_acceleration");
  REQUIRE(deck1);
  REQUIRE(deck2);
  REQUIRE(all);
  CHECK((*deck2)["status"] != "pass");
  CHECK((*deck2)["note"].get<std::string>().find("for this deck (hslm deck 2") != std::string::npos);
  CHECK((*deck1)["note"].get<std::string>().find("for this deck") == std::string::npos);
  CHECK((*all)["status"] != "pass");
}

// Issue 39: the mass and stiffness bounds (EN 1991-2 6.4.6.3.2) on a viaduct, every deck's checks on every
// variant. A variant scales K by EI_factor and M by mass_factor: each deck's n0 by √(EI/m) exactly, its static
// LM71 effects by 1/EI exactly.
TEST_CASE("A viaduct's bounds: each deck's n0 and static checks on every variant, scaled as EI and mass are",
          "[campaigns][viaduct][slow]") {
  json v = modal_viaduct();
  v["bounds"] = {{"variants", {{{"name", "soft"}, {"mass_factor", 1.1}, {"EI_factor", 0.9}, {"source", "a test bound"}}}}};
  v["limits"] = {{"deck_end_displacement_m", {{"value", 2e-3}, {"source", "the railway's rule for this line (test)"}}}};
  const campaigns::Campaign c = campaigns::parse_campaign(v);
  REQUIRE(c.variants.size() == 2);
  REQUIRE(c.variant_deck_n0_hz.size() == 2);
  for (std::size_t d = 0; d < 2; ++d)
    CHECK(c.variant_deck_n0_hz[1][d] == Approx(c.variant_deck_n0_hz[0][d] * std::sqrt(0.9 / 1.1)).epsilon(1e-9));
  CHECK(c.variant_deck_n0_hz[0] == c.deck_n0_hz);
  const json s = campaign_test::run(v, "viaduct-bounds");
  REQUIRE(s.is_object());
  for (const std::string id : {"deck1/vertical_deflection", "deck2/vertical_deflection", "joint1-2/end_rotation_between_decks",
                               "deck1/end_rotation_abutment"}) {
    const json* nominal = verdict(s, "bridge/" + id);
    const json* soft = verdict(s, "bridge@soft/" + id);
    INFO(id);
    REQUIRE(nominal);
    REQUIRE(soft);
    CHECK((*soft)["value"].get<double>() == Approx((*nominal)["value"].get<double>() / 0.9).epsilon(1e-6));
    CHECK((*soft)["governing"]["variant"] == "soft");
  }
  // The bound's groups ran on each deck (their deck accelerations count in every deck's verdict).
  bool soft_group = false;
  for (const json& g : s["dynamic_factors"]) soft_group = soft_group || g["group"] == "hslm@soft";
  CHECK(soft_group);
  CHECK(verdict(s, "hslm@soft/deck2/dynamic_factor_eq_6_15_displacement"));
}

// Issue 39: an uncertain parameter of one deck of a viaduct (/bridge/decks/<d>/…). Each run's deck 2 has the
// sampled EI and deck 1 the nominal one: each run's deck n0 is the nominal's × √(EI_run / EI), deck 1's equal.
TEST_CASE("A viaduct's uncertain deck: each run's sampled EI on its own deck, its n0 scaled as the square root",
          "[campaigns][viaduct][uncertain]") {
  json v = modal_viaduct();
  v["uncertain"] = {{"parameters",
                     {{{"pointer", "/bridge/decks/1/EI_Nm2"},
                       {"name", "EI2"},
                       {"distribution", "normal"},
                       {"mean", 4.0e10},
                       {"cov", 0.1},
                       {"lower", 3.2e10},
                       {"upper", 4.8e10}}}},
                    {"samples", 4}};
  const campaigns::Campaign c = campaigns::parse_campaign(v);
  REQUIRE(c.uncertain.runs.size() == 4);
  REQUIRE(c.variant_deck_n0_hz.size() == 5);
  for (std::size_t r = 0; r < 4; ++r) {
    const double ei = c.uncertain.runs[r].values[0];
    const BridgeInput b = campaigns::variant_bridge(c, static_cast<int>(r) + 1);
    CHECK(b.EI_Nm2 == std::vector<double>{4.0e10, ei});
    CHECK(c.variant_deck_n0_hz[r + 1][0] == Approx(c.deck_n0_hz[0]).epsilon(1e-12));
    CHECK(c.variant_deck_n0_hz[r + 1][1] == Approx(c.deck_n0_hz[1] * std::sqrt(ei / 4.0e10)).epsilon(1e-9));
  }
  // A deck's geometry cannot be uncertain; a deck that is not there is refused.
  json bad = v;
  bad["uncertain"]["parameters"][0]["pointer"] = "/bridge/decks/1/spans_m";
  CHECK(pointer_of(bad) == "/uncertain/parameters/0/pointer");
  bad["uncertain"]["parameters"][0]["pointer"] = "/bridge/decks/5/EI_Nm2";
  CHECK(pointer_of(bad) == "/uncertain/parameters/0/pointer");
  // The run: complete, the static checks the nominal bridge's only (a run is a sample, not a bridge to verify).
  const json s = campaign_test::run(v, "viaduct-uncertain");
  REQUIRE(s.is_object());
  CHECK(verdict(s, "bridge/deck2/vertical_deflection"));
  for (const json& vd : s["verdicts"]) CHECK(vd["id"].get<std::string>().find("@u") == std::string::npos);
  REQUIRE(s.contains("uncertainty"));
}

// Issue 39, a review's findings: what a viaduct's per-deck checks must not lose.
TEST_CASE("A viaduct's normalised campaign keeps each deck's damping: it re-parses to it and hashes apart",
          "[campaigns][viaduct]") {
  json v = modal_viaduct();
  v["bridge"]["decks"][1]["damping_ratio"] = 0.03;
  const campaigns::Campaign c = campaigns::parse_campaign(v);
  REQUIRE(c.groups[0].modal.deck_damping_ratios == std::vector<double>{0.01, 0.03});
  const campaigns::Campaign again = campaigns::parse_campaign(c.normalised);  // as a merge or --resume reads it
  CHECK(again.hash == c.hash);
  CHECK(again.groups[0].modal.deck_damping_ratios == std::vector<double>{0.01, 0.03});
  json named = v;  // the group names one ratio for every deck: another campaign
  named["trains"][0]["modal"] = {{"damping_ratio", 0.01}};
  const campaigns::Campaign one = campaigns::parse_campaign(named);
  CHECK(one.groups[0].modal.deck_damping_ratios.empty());
  CHECK(one.hash != c.hash);
  // The bridge's damping source vouches for the bridge's ratio, not for a deck's own other one.
  json sourced = v;
  sourced["bridge"]["damping_source"] = "measured, report 7 (1 %)";
  const campaigns::Campaign s = campaigns::parse_campaign(sourced);
  CHECK(campaigns::damping_source_of_deck(s, 0) == "measured, report 7 (1 %)");
  CHECK(campaigns::damping_source_of_deck(s, 1).empty());
  CHECK(campaigns::parse_campaign(s.normalised).hash == s.hash);
  CHECK(campaigns::damping_above_table_6_6(s, nullptr, true).find("hslm deck 2") != std::string::npos);
}

TEST_CASE("A viaduct with torsion: its normalised campaign re-parses (each deck's GJ in the deck)", "[campaigns][viaduct]") {
  json v = modal_viaduct();
  for (int d = 0; d < 2; ++d) {
    v["bridge"]["decks"][d]["GJ_Nm2"] = 13.5e9;
    v["bridge"]["decks"][d]["torsional_inertia_kgm2_per_m"] = 150000;
  }
  v["bridge"]["tracks"] = {{{"eccentricity_m", -2.35}}, {{"eccentricity_m", 2.35}}};
  v["bridge"]["deck_width_m"] = 12.0;
  const campaigns::Campaign c = campaigns::parse_campaign(v);
  CHECK_FALSE(c.normalised["bridge"].contains("GJ_Nm2"));
  CHECK(campaigns::parse_campaign(c.normalised).hash == c.hash);
  // Modal groups only: the HSLM twist (EN 1990 A2.4.4.2.2(1)) is not recorded, so the dynamic twist is not
  // checked and the run cannot pass.
  v["speeds"] = {{"kmh", {150}}};
  const json s = campaign_test::run(v, "viaduct-torsion-modal-only");
  const json* dyn = verdict(s, "deck_twist_dynamic");
  REQUIRE(dyn);
  CHECK((*dyn)["status"] == "not_checked");
  CHECK((*dyn)["note"].get<std::string>().find("moving_forces") != std::string::npos);
}

// Each deck's own largest case rerun over its own nodes (section check), and the refined speed's deck named.
TEST_CASE("A viaduct's post-run checks per deck: another deck's peak between sections and at a refined speed",
          "[campaigns][viaduct][slow]") {
  json v = modal_viaduct();                    // 25 m (EI 4e10) and 20 m decks, HSLM-A1
  v["bridge"]["decks"][0]["EI_Nm2"] = 1.5e11;  // deck 1 stiff: deck 2 governs
  v["speeds"] = {{"kmh", {180, 200, 215}}};
  // The speed refinement finds deck 2's resonance at 208 km/h between the speeds analysed: the campaign fails
  // there, and deck 2 with it (the refined peak's section names the deck), as deck 2 alone does.
  const json s = campaign_test::run(v, "viaduct-refined-deck");
  json alone = deck_alone_campaign(1);
  alone["speeds"] = v["speeds"];
  const json a = campaign_test::run(alone, "viaduct-refined-deck2-alone");
  const json* deck2 = verdict(s, "bridge/deck2/deck_acceleration");
  const json* ref = verdict(a, "deck_acceleration");
  REQUIRE(deck2);
  REQUIRE(ref);
  INFO("deck 2 in the chain: " << (*deck2)["value"] << " " << (*deck2)["status"] << "; alone: " << (*ref)["value"] << " "
                               << (*ref)["status"]);
  CHECK((*ref)["status"] == "fail");
  CHECK((*deck2)["status"] == "fail");
  CHECK((*deck2)["value"].get<double>() == Approx((*ref)["value"].get<double>()).epsilon(5e-3));
  const json* deck1 = verdict(s, "bridge/deck1/deck_acceleration");
  REQUIRE(deck1);
  CHECK((*deck1)["status"] == "unresolved");  // below the limit, its post-run checks not made
  CHECK((*deck1)["note"].get<std::string>().find("fails on deck 2") != std::string::npos);
  // Deck 2 read at 5 m from its start only: its own largest case is rerun over its nodes (the group's largest
  // elsewhere would not show it), and the pass does not stand.
  json sparse = v;
  sparse["speeds"] = {{"kmh", {215}}};
  sparse["outputs"] = {{"sections_m", {6.25, 12.5, 18.75, 30.1}}};
  const json t = campaign_test::run(sparse, "viaduct-sections-deck2");
  bool deck2_rerun = false;
  for (const json& e : t["section_check"]["cases"]) deck2_rerun = deck2_rerun || e.value("deck", 0) == 2;
  CHECK(deck2_rerun);
  const json* d2 = verdict(t, "bridge/deck2/deck_acceleration");
  REQUIRE(d2);
  CHECK((*d2)["status"] != "pass");
}

// The damping-bracketing rerun per deck: deck 2 (20 m on 2 GN/m bearings, ζ 2 %) reads 18 % more with the fit at
// mode 1 and the highest kept mode than at modes 1 and 2, while the campaign's largest case (deck 1) does not
// move: the pass does not stand (as deck 2 alone, which is unresolved too).
TEST_CASE("A viaduct's damping bracket reruns each deck's own largest FE case", "[campaigns][viaduct][slow]") {
  const json deck1 = {{"spans_m", {25.0}}, {"EI_Nm2", 1.61e10}, {"mass_kg_per_m", 15000}, {"damping_ratio", 0.011}};
  const json deck2 = {{"spans_m", {20.0}},
                      {"EI_Nm2", 1.2e11},
                      {"mass_kg_per_m", 20000},
                      {"damping_ratio", 0.02},
                      {"damping_source", "measured deck 2 (test)"},
                      {"supports", {{{"x_m", 0.0}, {"vertical", 2e9}}, {{"x_m", 20.0}, {"vertical", 2e9}}}}};
  json v = {{"schema", "viaduct-campaign/1"},
            {"name", "bracket viaduct"},
            {"bridge", {{"decks", {deck1, deck2}}, {"joint_gap_m", 0.1}, {"damping_ratio", 0.01}, {"element_m", 0.5}}},
            {"outputs", {{"sections_m", {6.25, 12.5, 18.75, 35.1, 42.6, 45.1}}}},
            {"limits",
             {{"deck_acceleration_ballasted_ms2", {{"value", 10.0}, {"source", "test"}}},
              {"deck_end_displacement_m", {{"value", 0.002}, {"source", "test"}}}}},
            {"trains", {{{"name", "g"}, {"solver", "moving_forces"}, {"trains", {"HSLM-A2"}}}}},
            {"speeds", {{"kmh", {176, 320}}}},
            {"checks", {{"deck", "ballasted"}, {"statistic", "max"}}},
            {"convergence", false},
            {"speed_refinement", false}};
  const json s = campaign_test::run(v, "viaduct-damping-bracket-decks");
  REQUIRE(s.contains("damping_check"));
  const json& dc = s["damping_check"];
  REQUIRE(dc["decks"].size() == 2);
  const json& e2 = dc["decks"][1];
  INFO(e2.dump());
  CHECK(e2["deck"] == 2);
  CHECK(e2["refined_value"].get<double>() > 1.05 * e2["value"].get<double>());
  CHECK(e2["resolved"] == false);
  CHECK(dc["resolved"] == false);
  const json* all = verdict(s, "deck_acceleration");
  REQUIRE(all);
  CHECK((*all)["status"] == "unresolved");
  CHECK((*all)["note"].get<std::string>().find("on deck 2") != std::string::npos);
  CHECK((*verdict(s, "bridge/deck2/deck_acceleration"))["status"] != "pass");
}
