// A campaign's lateral checks (issue 40, EN 1990 A2.4.4.2.4): with bridge.EI_lateral_Nm2 the planar
// model's "lateral_frequency" and "transverse_deflection" entries give way to verdicts per deck and joint
// against the limits the campaign gives with their sources (none has a default: not_checked without), under
// the lateral actions it states; without EI_lateral_Nm2 every verdict and the hash stay as before.
#include <catch2/catch.hpp>
#include <cmath>

#include "campaign_helpers.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/procedure/lateral_verdicts.hpp"
#include "campaigns/procedure/scope.hpp"
#include "campaigns/procedure/summarise.hpp"
#include "eurocode/checks.hpp"

using namespace viaduct;
using json = nlohmann::json;

namespace {

using campaign_test::pointer_of;

constexpr double L = 20.0, EI_lat = 5e11, mu = 14000.0;

json one_deck() {
  return {{"schema", "viaduct-campaign/1"},
          {"name", "lateral"},
          {"bridge", {{"spans_m", {L}}, {"EI_Nm2", 8e10}, {"mass_kg_per_m", mu}, {"damping_ratio", 0.01}, {"element_m", 0.5}}},
          {"trains", {{{"name", "hslm"}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}}}},
          {"speeds", {{"kmh", {200}}}},
          {"checks", {{"deck", "ballasted"}, {"line_speed_kmh", 250}}},
          {"convergence", false}};
}

json limits() {
  // Table A2.8's row V > 200 km/h and the 1.2 Hz as the fact sheet recalls them, given here as a project's.
  return {{"lateral_frequency_hz", {{"value", 1.2}, {"source", "project rule (test)"}}},
          {"transverse_angle_rad", {{"value", 0.0015}, {"source", "project rule (test)"}}},
          {"transverse_radius_single_deck_m", {{"value", 14000}, {"source", "project rule (test)"}}},
          {"transverse_radius_multi_deck_m", {{"value", 17500}, {"source", "project rule (test)"}}}};
}

std::vector<eurocode::Verdict> lateral_of(const campaigns::Campaign& c, json& j) {
  std::vector<eurocode::Verdict> v = eurocode::not_checkable_in_planar_model();
  campaigns::lateral_verdicts(c, v, j);
  return v;
}

const eurocode::Verdict* find(const std::vector<eurocode::Verdict>& v, const std::string& id) {
  for (const auto& x : v)
    if (x.id == id) return &x;
  return nullptr;
}

}  // namespace

TEST_CASE("Lateral checks: without EI_lateral_Nm2 the planar entries and the campaign's hash stay", "[campaigns][lateral]") {
  const campaigns::Campaign c = campaigns::parse_campaign(one_deck());
  json j;
  const auto v = lateral_of(c, j);
  CHECK(v.size() == 3);
  for (const auto& x : v) CHECK(x.status == eurocode::CheckStatus::not_checkable_in_planar_model);
  CHECK_FALSE(j.contains("lateral"));
  CHECK_FALSE(c.normalised["bridge"].contains("EI_lateral_Nm2"));
  CHECK_FALSE(c.normalised["checks"].contains("lateral_actions"));
  json with = one_deck();
  with["bridge"]["EI_lateral_Nm2"] = EI_lat;
  CHECK(campaigns::parse_campaign(with).hash != c.hash);
}

TEST_CASE("Lateral checks: the frequency and Table A2.8's angle and radius against the given limits, closed forms",
          "[campaigns][lateral]") {
  json in = one_deck();
  in["bridge"]["EI_lateral_Nm2"] = EI_lat;
  const double P = 100e3, q = 8e3;
  in["checks"]["lateral_actions"] = {{{"name", "nosing"}, {"force_N", P}, {"source", "EN 1991-2 6.5.2 (test)"}},
                                     {{"name", "wind"}, {"line_load_N_per_m", q}, {"source", "wind study (test)"}}};
  SECTION("without the limits: each value shown, not_checked, and validate says so") {
    const campaigns::Campaign c = campaigns::parse_campaign(in);
    json j;
    const auto v = lateral_of(c, j);
    const eurocode::Verdict* f = find(v, "lateral_frequency");
    REQUIRE(f);
    CHECK(f->status == eurocode::CheckStatus::not_checked);
    CHECK(f->value == Approx(M_PI / (2 * L * L) * std::sqrt(EI_lat / mu)).epsilon(1e-5));
    CHECK(f->note.find("limits.lateral_frequency_hz") != std::string::npos);
    CHECK_FALSE(find(v, "transverse_deflection"));
    REQUIRE(find(v, "deck_twist"));  // the torsion's entry is not this one's
    const auto cannot = campaigns::checks_it_cannot_make(c);
    auto says = [&](const char* what) {
      return std::any_of(cannot.begin(), cannot.end(), [&](const std::string& s) { return s.find(what) != std::string::npos; });
    };
    CHECK(says("limits.lateral_frequency_hz"));
    CHECK(says("limits.transverse_radius_single_deck_m"));
  }
  SECTION("with them: pass and fail from the closed forms") {
    in["limits"] = limits();
    const campaigns::Campaign c = campaigns::parse_campaign(in);
    json j;
    const auto v = lateral_of(c, j);
    const eurocode::Verdict* f = find(v, "lateral_frequency");
    REQUIRE(f);
    CHECK(f->status == eurocode::CheckStatus::pass);  // 9.35 Hz >= 1.2 Hz
    CHECK(f->limit_source == "project rule (test)");
    const eurocode::Verdict* a = find(v, "transverse_angle_abutment");
    REQUIRE(a);
    // The line load's qL³/(24EI) and the nosing force at its worst node (b = 11.5 m from the far end).
    const double b = 11.5, angle = q * std::pow(L, 3) / (24 * EI_lat) + P * b * (L * L - b * b) / (6 * EI_lat * L);
    CHECK(a->value == Approx(angle).epsilon(1e-9));
    CHECK(a->status == (angle <= 0.0015 ? eurocode::CheckStatus::pass : eurocode::CheckStatus::fail));
    const eurocode::Verdict* r = find(v, "transverse_radius");
    REQUIRE(r);
    const double radius = EI_lat / (q * L * L / 8 + P * L / 4);  // 1 000 000 m / 1.9: 526 316 m
    CHECK(r->value == Approx(radius).epsilon(1e-9));
    CHECK(r->status == eurocode::CheckStatus::pass);
    CHECK(r->utilisation == Approx(14000 / radius));
    CHECK(r->note.find("V > 200 km/h") != std::string::npos);
    CHECK(j["lateral"]["actions"][0]["source"] == "EN 1991-2 6.5.2 (test)");
    CHECK(j["lateral"]["actions"][1]["line_load_N_per_m"] == q);
    CHECK(j["lateral"]["decks"][0]["max_deflection_m"] ==
          Approx(5 * q * std::pow(L, 4) / (384 * EI_lat) + P * std::pow(L, 3) / (48 * EI_lat)));
    // A soft deck fails the radius and the angle.
    json soft = in;
    soft["bridge"]["EI_lateral_Nm2"] = 2e9;  // r = 2 222 m, angle 2.6 mrad
    const campaigns::Campaign cs = campaigns::parse_campaign(soft);
    const auto vs = lateral_of(cs, j);
    CHECK(find(vs, "transverse_radius")->status == eurocode::CheckStatus::fail);
    CHECK(find(vs, "transverse_angle_abutment")->status == eurocode::CheckStatus::fail);
    CHECK(find(vs, "lateral_frequency")->status == eurocode::CheckStatus::pass);  // 1.48 Hz
    json limp = soft;
    limp["bridge"]["EI_lateral_Nm2"] = 1e9;  // 1.05 Hz < 1.2 Hz
    const auto vl = lateral_of(campaigns::parse_campaign(limp), j);
    CHECK(find(vl, "lateral_frequency")->status == eurocode::CheckStatus::fail);
    CHECK(find(vl, "lateral_frequency")->utilisation == Approx(1.2 / (M_PI / (2 * L * L) * std::sqrt(1e9 / mu))).epsilon(1e-5));
  }
}

TEST_CASE("Lateral checks: a viaduct's decks and joint, the multi-deck radius", "[campaigns][lateral]") {
  const json deck = {{"spans_m", {L}}, {"EI_Nm2", 8e10}, {"mass_kg_per_m", mu}, {"EI_lateral_Nm2", EI_lat}};
  json in = one_deck();
  in["bridge"] = {{"decks", {deck, deck}}, {"joint_gap_m", 0.1}, {"damping_ratio", 0.01}, {"element_m", 0.5}};
  in["checks"]["lateral_actions"] = {{{"name", "wind"}, {"line_load_N_per_m", 8e3}, {"source", "wind study (test)"}}};
  in["limits"] = limits();
  const campaigns::Campaign c = campaigns::parse_campaign(in);
  CHECK(c.normalised["bridge"]["decks"][1]["EI_lateral_Nm2"] == json::array({EI_lat}));
  json j;
  const auto v = lateral_of(c, j);
  for (const char* id : {"bridge/deck1/lateral_frequency", "bridge/deck2/lateral_frequency", "bridge/deck1/transverse_radius",
                         "bridge/deck2/transverse_radius", "bridge/deck1/transverse_angle_abutment",
                         "bridge/deck2/transverse_angle_abutment", "bridge/joint1-2/transverse_angle_between_decks"})
    CHECK(find(v, id));
  const double theta = 8e3 * std::pow(L, 3) / (24 * EI_lat);
  CHECK(find(v, "bridge/joint1-2/transverse_angle_between_decks")->value == Approx(2 * theta).epsilon(1e-9));
  CHECK(find(v, "bridge/deck1/transverse_radius")->limit == 17500);
}

TEST_CASE("Lateral checks: bad lateral actions and limits refused at their pointer", "[campaigns][lateral]") {
  json in = one_deck();
  in["checks"]["lateral_actions"] = {{{"name", "nosing"}, {"force_N", 100e3}, {"source", "s"}}};
  CHECK(pointer_of(in) == "/checks/lateral_actions");  // no EI_lateral_Nm2 to load
  in["bridge"]["EI_lateral_Nm2"] = EI_lat;
  CHECK(pointer_of(in) == "(accepted)");
  json unsourced = in;
  unsourced["checks"]["lateral_actions"][0].erase("source");
  CHECK(pointer_of(unsourced) == "/checks/lateral_actions/0/source");
  json both = in;
  both["checks"]["lateral_actions"][0]["line_load_N_per_m"] = 5e3;
  CHECK(pointer_of(both) == "/checks/lateral_actions/0/line_load_N_per_m");
  json kn = in;
  kn["checks"]["lateral_actions"][0]["force_N"] = 100;  // 100 kN typed as 100
  CHECK(pointer_of(kn) == "/checks/lateral_actions/0/force_N");
  json hz = in;
  hz["limits"] = {{"lateral_frequency_hz", {{"value", 1200}, {"source", "s"}}}};
  CHECK(pointer_of(hz) == "/limits/lateral_frequency_hz/value");
  json negative = in;
  negative["bridge"]["EI_lateral_Nm2"] = -5e11;
  CHECK(pointer_of(negative) == "/bridge/EI_lateral_Nm2");
}

TEST_CASE("Lateral checks: what PASS means — a missing lateral limit makes the run incomplete, its how named",
          "[campaigns][lateral]") {
  json in = one_deck();
  in["bridge"]["EI_lateral_Nm2"] = EI_lat;
  const campaigns::Campaign c = campaigns::parse_campaign(in);
  campaigns::Summary s;
  s.complete = true;
  json j;
  s.verdicts = lateral_of(c, j);
  s.record_outcome();
  CHECK(s.outcome() == "incomplete");  // not_checked: no pass (without EI_lateral the planar entries allow one)
  std::string how_frequency, how_actions;
  for (const json& m : s.json["missing_checks"]) {
    if (m["check"] == "lateral_frequency") how_frequency = m["how"];
    if (m["check"] == "transverse_deflection") how_actions = m["how"];
  }
  CHECK(how_frequency.find("limits.<key>") != std::string::npos);
  CHECK(how_actions.find("checks.lateral_actions") != std::string::npos);
  CHECK(s.json["not_checkable_in_planar_model"] == json::array({"deck_twist"}));
  campaigns::Summary planar;
  planar.complete = true;
  planar.verdicts = eurocode::not_checkable_in_planar_model();
  CHECK(planar.outcome() == "pass");  // as before: PASS of the checks made
}

TEST_CASE("Lateral checks: a deck with torsion but no EI_lateral_Nm2 reports them as missing inputs, not as planar",
          "[campaigns][lateral][torsion]") {
  json in = one_deck();
  in["bridge"]["GJ_Nm2"] = 6e10;
  in["bridge"]["torsional_inertia_kgm2_per_m"] = 1.2e5;
  in["bridge"]["tracks"] = {{{"eccentricity_m", -2.35}}, {{"eccentricity_m", 2.35}}};
  in["bridge"]["deck_width_m"] = 12.0;
  in["trains"][0]["solver"] = "moving_forces";  // a deck with torsion takes no modal group
  const campaigns::Campaign c = campaigns::parse_campaign(in);
  json j;
  const auto v = lateral_of(c, j);
  REQUIRE(v.size() == 3);
  CHECK(v[0].id == "deck_twist");  // the planar list's order kept (torsion_verdicts replace this one in a run)
  const eurocode::Verdict* f = find(v, "lateral_frequency");
  const eurocode::Verdict* t = find(v, "transverse_deflection");
  REQUIRE(f);
  REQUIRE(t);
  CHECK(f == &v[1]);
  for (const eurocode::Verdict* x : {f, t}) {
    CHECK(x->status == eurocode::CheckStatus::not_checked);
    CHECK_FALSE(x->has_value);
    CHECK(x->note.find("bridge.EI_lateral_Nm2") != std::string::npos);
  }
  CHECK(f->note.find("limits.lateral_frequency_hz") != std::string::npos);
  CHECK(t->note.find("limits.transverse_angle_rad") != std::string::npos);
  CHECK(t->note.find("limits.transverse_radius_single_deck_m") != std::string::npos);
  CHECK(t->note.find("checks.lateral_actions") != std::string::npos);
  CHECK_FALSE(j.contains("lateral"));
  campaigns::Summary s;
  s.complete = true;
  s.verdicts = v;
  s.record_outcome();
  CHECK(s.outcome() == "incomplete");
  int named = 0;
  for (const json& m : s.json["missing_checks"])
    if (m["check"] == "lateral_frequency" || m["check"] == "transverse_deflection")
      named += m["how"].get<std::string>().find("bridge.EI_lateral_Nm2") != std::string::npos;
  CHECK(named == 2);
  CHECK(s.json["not_checkable_in_planar_model"] == json::array({"deck_twist"}));
  // A planar deck keeps the planar entries (bit for bit as before).
  json pj;
  for (const auto& x : lateral_of(campaigns::parse_campaign(one_deck()), pj))
    CHECK(x.status == eurocode::CheckStatus::not_checkable_in_planar_model);
}
