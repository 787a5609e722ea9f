// A campaign on a deck with torsion and several tracks (issue 40, docs/campaign.md "Torsion and several
// tracks"): each track loaded in turn, the acceleration under every track, the deck twist and the torsional
// frequency.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <functional>

#include "campaign_helpers.hpp"
#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/cases/cases.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/procedure/deck_twist.hpp"
#include "campaigns/procedure/dynamic_factors.hpp"
#include "campaigns/procedure/guards.hpp"
#include "campaigns/summary/aggregate.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/modal_solver.hpp"
#include "helpers.hpp"
#include "prepared.hpp"
#include "input/json_file.hpp"

using namespace viaduct;
using json = nlohmann::json;

namespace {

// examples/double_track_torsion.json on fewer speeds, without the reruns the tests here do not read.
json double_track(std::vector<double> speeds_kmh = {180, 195, 210}) {
  json c = read_json_file(std::string(VIADUCT_SOURCE_DIR) + "/examples/double_track_torsion.json");
  c["speeds"] = {{"kmh", speeds_kmh}};
  c["convergence"] = false;
  c["speed_refinement"] = false;
  return c;
}

// The same deck without its torsion: the planar model of before.
json planar(json c) {
  for (const char* k : {"GJ_Nm2", "torsional_inertia_kgm2_per_m", "tracks", "deck_width_m"}) c["bridge"].erase(k);
  return c;
}

// Positive part of σ·w over [lo, hi] for w piecewise linear with its kinks in `kinks` (exact).
double positive_integral(const std::function<double(double)>& w, double sigma, double lo, double hi, std::vector<double> kinks) {
  if (!(hi > lo)) return 0.0;
  kinks.push_back(lo), kinks.push_back(hi);
  std::sort(kinks.begin(), kinks.end());
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < kinks.size(); ++k) {
    const double x0 = std::max(lo, kinks[k]), x1 = std::min(hi, kinks[k + 1]);
    if (!(x1 > x0)) continue;
    const double y0 = sigma * w(x0), y1 = sigma * w(x1);
    if (y0 >= 0 && y1 >= 0) sum += 0.5 * (y0 + y1) * (x1 - x0);
    else if (y0 > 0 || y1 > 0) sum += 0.5 * std::max(y0, y1) * (x1 - x0) * std::max(y0, y1) / std::abs(y1 - y0);
  }
  return sum;
}

}  // namespace

TEST_CASE("A double-track deck with torsion: every group once per loaded track, its keys normalised", "[campaigns][torsion]") {
  const campaigns::Campaign c = campaigns::parse_campaign(double_track());
  REQUIRE(c.groups.size() == 2);
  CHECK(c.groups[0].name == "hslm@track0");
  CHECK(c.groups[1].name == "hslm@track1");
  CHECK(c.groups[1].loaded_track == 1);
  CHECK(campaigns::track_bridge(c, 0, 1).loaded_track == 1);
  const auto cases = campaigns::expand_cases(c);
  CHECK(cases.size() == 6);  // 2 tracks × 3 speeds
  CHECK(cases[3].key == "hslm@track1/HSLM-A1/smooth/180kmh/r0");
  // n0 is the deck's bending (the torsional mode at 6 Hz does not stand in for it).
  CHECK(c.n0_hz == Approx(4.0).epsilon(2e-3));
  CHECK(c.normalised["bridge"]["deck_width_m"] == 12.0);
  CHECK(c.normalised["bridge"]["gauge_m"] == 1.435);
  CHECK(c.normalised["bridge"]["tracks"].size() == 2);
  CHECK(campaigns::parse_campaign(c.normalised).hash == c.hash);
  // A deck of one track: no track in the group's name, nothing repeated.
  json one = double_track();
  one["bridge"]["tracks"] = {{{"eccentricity_m", 2.35}}};
  CHECK(campaigns::parse_campaign(one).groups.at(0).name == "hslm");
  // A planar deck reads neither the width nor the track's own twist.
  json p = planar(double_track());
  p["bridge"]["deck_width_m"] = 12.0;
  CHECK(campaign_test::pointer_of(p) == "/bridge/deck_width_m");
  p = planar(double_track());
  p["checks"]["track_twist_mm_per_3m"] = 2.0;
  CHECK(campaign_test::pointer_of(p) == "/checks/track_twist_mm_per_3m");
  // With mass_includes_track, each loaded track's m·e² is off the polar moment: an asymmetric track's own.
  json asym = double_track();
  asym["track"] = "zhai2004";
  asym["bridge"]["mass_includes_track"] = true;
  asym["bridge"]["tracks"] = {{{"eccentricity_m", -1.0}}, {{"eccentricity_m", 3.0}}};
  const campaigns::Campaign a = campaigns::parse_campaign(asym);
  const double m = a.track_mass_on_deck_kg_per_m;
  CHECK(campaigns::track_bridge(a, 0, 0).torsional_inertia_kgm2_per_m[0] == Approx(150000 - m * 1.0));
  CHECK(campaigns::track_bridge(a, 0, 1).torsional_inertia_kgm2_per_m[0] == Approx(150000 - m * 9.0));
  CHECK(campaigns::parse_campaign(a.normalised).hash == a.hash);
  CHECK(campaigns::track_bridge(campaigns::parse_campaign(a.normalised), 0, 1).torsional_inertia_kgm2_per_m[0] ==
        Approx(150000 - m * 9.0));
}

TEST_CASE("Deck twist of a simply supported deck under an eccentric LM71 against a hand calculation",
          "[campaigns][torsion][twist]") {
  // The 20 m deck of viaduct verify's torsion.lm71_twist (fork supports, GJ = 6e10 N·m², e = 2.35 m).
  const double L = 20.0, GJ = 6.0e10, e = 2.35, s = 1.435;
  json root = double_track();
  root["bridge"]["spans_m"] = {L};
  root["bridge"]["GJ_Nm2"] = GJ;
  root["bridge"]["tracks"] = {{{"eccentricity_m", -e}}, {{"eccentricity_m", e}}};
  const campaigns::Campaign c = campaigns::parse_campaign(root);
  // Hand: a torque T at a twists the window [x, x + 3] by (T/GJ)·(−3a/L + clamp(a − x, 0, 3)) (fork
  // supports); LM71's four 250 kN axles 1.6 m apart and 80 kN/m where adverse beyond 0.8 m of them, every
  // placement 0.01 m apart, every window 0.05 m apart, either sign.
  double hand = 0.0;
  for (double x = 0.0; x <= L - 3.0 + 1e-9; x += 0.05) {
    auto w = [&](double a) { return (a < 0 || a > L) ? 0.0 : s * e / GJ * (-3.0 * a / L + std::clamp(a - x, 0.0, 3.0)); };
    const std::vector<double> kinks{0.0, x, x + 3.0, L};
    for (double sigma : {1.0, -1.0})
      for (double c0 = -5.6; c0 <= L + 0.8; c0 += 0.01) {
        double t = 0.0;
        for (double d : {0.0, 1.6, 3.2, 4.8}) t += 250e3 * sigma * w(c0 + d);
        t += 80e3 * (positive_integral(w, sigma, 0.0, std::max(0.0, c0 - 0.8), kinks) +
                     positive_integral(w, sigma, std::min(L, c0 + 5.6), L, kinks));
        hand = std::max(hand, t * 1e3);
      }
  }
  const campaigns::TwistPeak fe = campaigns::deck_twist_peak(c.bridge, e, s, eurocode::load_model_71(), 1.0);
  INFO("FE " << fe.twist_mm_per_3m << " mm/3m at x = " << fe.x_m << ", hand " << hand);
  CHECK(fe.twist_mm_per_3m == Approx(hand).epsilon(2e-3));
  CHECK((fe.x_m == Approx(0.0).margin(1e-9) || fe.x_m == Approx(L - 3.0)));  // at a fork support
  // The campaign's verdict: that × Φ3(L = 20 m) × α, against t2 = 3.0 mm/3m (line speed 180 km/h).
  const auto p = campaigns::prepare(c);
  const auto v = campaigns::torsion_verdicts(*p);
  REQUIRE(v.size() == 2);
  CHECK(v[0].id == "deck_twist");
  CHECK(v[0].value == Approx(eurocode::phi_3(L) * hand).epsilon(2e-3));
  CHECK(v[0].limit == 3.0);
  CHECK(v[0].status == eurocode::CheckStatus::pass);
  CHECK(v[1].id == "torsional_frequency");
  CHECK(v[1].value == Approx(std::sqrt(GJ / 150000.0) / (2 * L)).epsilon(5e-3));  // bare deck: (1/2L)·sqrt(GJ/I_p)
  // The track's own twist: the total against 7.5 mm/3m; a planar deck makes none of these.
  root["checks"]["track_twist_mm_per_3m"] = 7.4;
  const campaigns::Campaign ct = campaigns::parse_campaign(root);
  const auto vt = campaigns::torsion_verdicts(*campaigns::prepare(ct));
  REQUIRE(vt.size() == 3);
  CHECK(vt[1].id == "deck_twist_total");
  CHECK(vt[1].value == Approx(7.4 + v[0].value));  // 7.4 + 0.22 > 7.5
  CHECK(vt[1].status == eurocode::CheckStatus::fail);
  CHECK(campaigns::torsion_verdicts(*campaign_test::parse_and_prepare(planar(double_track()))).empty());
  // The twist limits from "limits" (a National Annex's or a project's, with its source): t2 and tT replaced.
  root["limits"]["deck_twist_t2_mm_per_3m"] = {{"value", 0.5}, {"source", "project rule 7"}};
  root["limits"]["deck_twist_total_mm_per_3m"] = {{"value", 8.0}, {"source", "project rule 8"}};
  const auto vl = campaigns::torsion_verdicts(*campaign_test::parse_and_prepare(root));
  CHECK(vl[0].limit == 0.5);
  CHECK(vl[0].limit_overridden);
  CHECK(vl[0].limit_source == "project rule 7");
  CHECK(vl[0].value == Approx(v[0].value));
  CHECK(vl[0].status == (v[0].value <= 0.5 ? eurocode::CheckStatus::pass : eurocode::CheckStatus::fail));
  CHECK(vl[1].limit == 8.0);
  CHECK(vl[1].limit_source == "project rule 8");
  CHECK(vl[1].status == eurocode::CheckStatus::pass);              // 7.4 + 0.22 failed 7.5 above, passes 8.0
  const campaigns::Campaign cl = campaigns::parse_campaign(root);  // kept: a Prepared points at its campaign
  const auto pl = campaigns::prepare(cl);
  CHECK(campaigns::dynamic_twist_verdict(*pl, 0.4e-3, std::nullopt).limit == 0.5);
  CHECK(campaigns::dynamic_twist_verdict(*pl, 0.4e-3, std::nullopt).status == eurocode::CheckStatus::pass);
  CHECK(campaigns::dynamic_twist_verdict(*pl, 0.6e-3, std::nullopt).status == eurocode::CheckStatus::fail);
  root["limits"]["deck_twist_t2_mm_per_3m"]["value"] = 0.003;  // metres typed for mm
  CHECK(campaign_test::pointer_of(root) == "/limits/deck_twist_t2_mm_per_3m/value");
}

// [slow]: two campaigns run with their post-run reruns (damping bracket, sections at every node); measured
// about 7 s of CPU in the normal build (16 s wall on the shared machine, two threads).
TEST_CASE("A torsional resonance governs the double-track deck's acceleration, named with its track",
          "[campaigns][torsion][slow]") {
  int status = 0;
  const json s = campaign_test::run(double_track({180, 195}), "torsion-governs", &status);
  const json flat = campaign_test::run(planar(double_track({195})), "torsion-planar");
  const json* v = campaign_test::verdict(s, "deck_acceleration");
  const json* f = campaign_test::verdict(flat, "deck_acceleration");
  REQUIRE(v);
  REQUIRE(f);
  // At 195 km/h, n_T·D/2 with n_T = 6 Hz and D = 18 m, under the loaded track: about twice the planar deck's.
  CHECK((*v)["governing"]["speed_kmh"] == 195.0);
  CHECK((*v)["value"].get<double>() > 1.6 * (*f)["value"].get<double>());
  CHECK((*v)["governing"].contains("track"));
  CHECK((*v)["governing"].contains("loaded_track"));
  CHECK((*v)["note"].get<std::string>().find("governs under track") != std::string::npos);
  // Every track read in every case, and the edges.
  const json& m = s["cells"][0]["metrics"];
  CHECK(m.contains("a_filtered_ms2@x=12.5,track=1"));
  CHECK(m.contains("a_edge_filtered_ms2@x=12.5,y=-6"));
  CHECK(m.contains("a_edge_filtered_ms2@x=12.5,y=6"));
  // The twist is a verdict now, and the planar deck's stays beyond its model.
  CHECK((*campaign_test::verdict(s, "deck_twist"))["status"] == "pass");
  CHECK((*campaign_test::verdict(flat, "deck_twist"))["status"] == "not_checkable_in_planar_model");
  // The dynamic twist (issue 40 item 3): the governing cell's, named with its loaded track; none on a planar deck.
  const json* dt = campaign_test::verdict(s, "deck_twist_dynamic");
  REQUIRE(dt);
  CHECK((*dt)["value"].get<double>() > 0.0);
  CHECK((*dt)["limit"] == 3.0);
  CHECK((*dt)["governing"].contains("loaded_track"));
  CHECK(campaign_test::verdict(flat, "deck_twist_dynamic") == nullptr);
  // Fig. 6.9 reads n_T (issue 40): 6 Hz > 1.2 n0 = 4.8 Hz here.
  CHECK(s["screening"]["torsional_frequency_hz"].get<double>() == Approx(6.0).epsilon(5e-3));
  CHECK(!flat["screening"].contains("torsional_frequency_hz"));
  CHECK(campaign_test::verdict(flat, "torsional_frequency") == nullptr);
}

TEST_CASE("Each loaded track's cases: the same alone as in a block, and the two tracks mirror each other",
          "[campaigns][torsion]") {
  const campaigns::Campaign c = campaigns::parse_campaign(double_track({195}));
  const auto p = campaigns::prepare(c);
  const std::vector<campaigns::Case> cases = campaigns::expand_cases(c);
  REQUIRE(cases.size() == 2);
  const std::vector<campaigns::CaseResult> block = campaigns::run_cases_in_blocks(*p, cases);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const campaigns::CaseResult alone = campaigns::run_case(*p, cases[k]);
    REQUIRE(alone.status == "ok");
    CHECK(alone.metrics == block[k].metrics);  // bit for bit: a case's metrics depend on the case alone
  }
  // Tracks at ±2.35 m on a symmetric deck: track 0 loaded read under track 1 is track 1 loaded read under 0.
  auto at = [](const campaigns::CaseResult& r, const std::string& name) { return *campaigns::stored_metric(r.metrics, name); };
  CHECK(at(block[0], "a_filtered_ms2@x=12.5,track=1") == Approx(at(block[1], "a_filtered_ms2@x=12.5,track=0")).epsilon(1e-9));
  CHECK(at(block[0], "a_filtered_ms2@x=12.5") == Approx(at(block[1], "a_filtered_ms2@x=12.5")).epsilon(1e-9));
  CHECK(at(block[0], "a_edge_filtered_ms2@x=12.5,y=-6") == Approx(at(block[1], "a_edge_filtered_ms2@x=12.5,y=6")).epsilon(1e-9));
  // The edge on the loaded side moves more than the track's line (the twist adds e·φ further out).
  CHECK(at(block[0], "a_edge_filtered_ms2@x=12.5,y=-6") > at(block[0], "a_filtered_ms2@x=12.5"));
  // The rails' twist over 3 m from the passage (issue 40 item 3): recorded in every case, the same for either
  // track on a symmetric deck, at 195 km/h (the torsional resonance) above the static twist of the train's
  // heaviest axle standing still.
  REQUIRE(campaigns::stored_metric(block[0].metrics, "deck_twist_m"));
  CHECK(at(block[0], "deck_twist_m") == Approx(at(block[1], "deck_twist_m")).epsilon(1e-9));
  const double L = 25.0, P = 170e3;  // HSLM-A1: 170 kN axles (EN 1991-2 Table E.1)
  const double static_one_axle = c.gauge_m * 3 * P * 2.35 / 1.35e10 * (1 - 3 / L);
  INFO("dynamic twist " << at(block[0], "deck_twist_m") * 1e3 << " mm/3m, one axle standing " << static_one_axle * 1e3);
  CHECK(at(block[0], "deck_twist_m") > 2 * static_one_axle);
  // Its verdict against the static one's limits (line speed 180 km/h: t2 = 3.0 mm/3m).
  const eurocode::Verdict v = campaigns::dynamic_twist_verdict(*p, at(block[0], "deck_twist_m"), std::nullopt);
  CHECK(v.id == "deck_twist_dynamic");
  CHECK(v.value == Approx(1e3 * at(block[0], "deck_twist_m")));
  CHECK(v.limit == 3.0);
  CHECK(v.status == (v.value <= 3.0 ? eurocode::CheckStatus::pass : eurocode::CheckStatus::fail));
  CHECK(campaigns::dynamic_twist_verdict(*p, 3.01e-3, std::nullopt).status == eurocode::CheckStatus::fail);
  // A planar deck's cases have no twist column.
  const campaigns::Campaign flat = campaigns::parse_campaign(planar(double_track({195})));
  const auto pf = campaigns::prepare(flat);
  CHECK_FALSE(campaigns::stored_metric(campaigns::run_case(*pf, campaigns::expand_cases(flat)[0]).metrics, "deck_twist_m"));
}

TEST_CASE("The mass bounds scale the deck's polar moment with its mass", "[campaigns][torsion][bounds]") {
  json root = double_track({195});
  root["bounds"] = {{"variants", {{{"name", "heavy"}, {"mass_factor", 1.2}, {"source", "test"}}}}};
  const campaigns::Campaign c = campaigns::parse_campaign(root);
  CHECK(campaigns::variant_bridge(c, 1).torsional_inertia_kgm2_per_m.at(0) == Approx(1.2 * 150000));
  CHECK(campaigns::variant_bridge(c, 1).GJ_Nm2.at(0) == 1.35e10);
  CHECK(campaigns::track_bridge(c, 1, 1).torsional_inertia_kgm2_per_m.at(0) == Approx(1.2 * 150000));
  // The heavy deck's torsional frequency: (1/2L)·sqrt(GJ/(1.2 I_p)) = 6 Hz / sqrt(1.2).
  const auto p = campaigns::prepare(c);
  const auto nominal = campaigns::lowest_torsional_mode(p->fe_of(0)), heavy = campaigns::lowest_torsional_mode(p->fe_of(1));
  REQUIRE(nominal);
  REQUIRE(heavy);
  CHECK(nominal->frequency_hz == Approx(6.0).epsilon(5e-3));
  CHECK(heavy->frequency_hz == Approx(nominal->frequency_hz / std::sqrt(1.2)).epsilon(1e-6));
}

TEST_CASE("A torsional mode far below n0, which the Rayleigh fit on the bending modes over-damps, is found",
          "[campaigns][torsion]") {
  // n_T = 1.5 Hz under n0 = 4 Hz, the fit at 4 and 36 Hz: ζ(1.5 Hz) = (4·36/1.5 + 1.5)/40 ζ = 2.44 ζ.
  json root = double_track({195});
  root["bridge"]["GJ_Nm2"] = 1.35e10 / 16;
  const campaigns::Campaign c = campaigns::parse_campaign(root);  // prepare keeps a pointer to it
  const auto p = campaigns::prepare(c);
  const auto over = campaigns::rayleigh_overdamped_modes(*p);
  REQUIRE(over.size() == 1);
  CHECK(over[0].frequency_hz == Approx(1.5).epsilon(5e-3));
  CHECK(over[0].torsional);
  CHECK(over[0].damping_ratio == Approx(2.4375 * 0.01).epsilon(1e-2));
  // The warning says why (the fit's α/(2ω) + βω/2 at the torsional mode) and that a modal group reads the
  // torsional modes with one ζ per mode (it did say no modal solver reads the torsion).
  const std::string said = campaigns::campaign_warnings(*p, {}, {}).dump();
  CHECK(said.find("its torsional mode " + std::to_string(over[0].mode) + " (1.5") != std::string::npos);
  CHECK(said.find("damps a torsional mode at ω by α/(2ω) + βω/2") != std::string::npos);
  CHECK(said.find("a modal group runs the torsional modes too, each with its one ζ per mode") != std::string::npos);
  CHECK(said.find("no modal solver") == std::string::npos);
  // The example's 6 Hz torsional mode gets 0.75 ζ: not over-damped.
  const campaigns::Campaign ex = campaigns::parse_campaign(double_track({195}));
  const auto pex = campaigns::prepare(ex);
  CHECK(campaigns::rayleigh_overdamped_modes(*pex).empty());
  // Fig. 6.9 reads n_T (issue 40): V = 180 km/h <= 200 and n0 = 4 Hz within Fig. 6.10 would need no dynamic
  // analysis; n_T = 1.5 Hz <= 1.2 n0 does. The example's n_T = 6 Hz > 4.8 Hz keeps the chart's answer.
  const json s = campaigns::screening_json(*p);
  CHECK(s["torsional_frequency_hz"].get<double>() == Approx(1.5).epsilon(5e-3));
  CHECK(s["figure_6_9"]["decision"] == "required");
  CHECK(s["figure_6_9"]["reason"].get<std::string>().rfind("n_T <= 1.2 n0", 0) == 0);
  CHECK(campaigns::screening_json(*pex)["figure_6_9"]["decision"] == "not_required");
}

TEST_CASE("L/600 on a deck with torsion reads w + e·φ under the loaded track", "[campaigns][torsion][deflection]") {
  const campaigns::Campaign c = campaigns::parse_campaign(double_track({195}));
  const auto p = campaigns::prepare(c);
  eurocode::ModalBasisOptions bo;
  bo.damping_ratio = 0.0;
  const eurocode::ModalBasis basis = eurocode::build_modal_basis(p->bare_of(0), bo);
  const eurocode::DesignCheckInput in = campaigns::design_check_input(c);
  std::vector<eurocode::Verdict> v = eurocode::lm71_checks(basis, c.outputs.sections_m, in);
  for (auto& vd : v) vd.id = "bridge/" + vd.id;
  const auto it =
      std::find_if(v.begin(), v.end(), [](const eurocode::Verdict& vd) { return vd.id == "bridge/vertical_deflection"; });
  REQUIRE(it != v.end());
  const double axis = it->value;
  campaigns::deflection_under_tracks(*p, v);
  // Hand: fork supports, the twist at mid-span per unit torque at a is min(a, L − a)/(2 GJ); LM71 centred there
  // (both lines symmetric and concave): 4 × 250 kN at ±0.8, ±2.4 m and 80 kN/m beyond 3.2 m, times e² (the
  // load's torque P·e read at e), × Φ × α, added to the axis's bending.
  const double L = 25.0, GJ = 1.35e10, e = 2.35;
  const double T = 250e3 * (L - 3.2) + 80e3 * std::pow(L / 2 - 3.2, 2) / 2;
  const double Phi = in.maintenance == eurocode::TrackMaintenance::careful ? eurocode::phi_2(in.determinant_length_m)
                                                                           : eurocode::phi_3(in.determinant_length_m);
  INFO("axis " << axis << " m, under the track " << it->value << " m");
  CHECK(it->value == Approx(axis + Phi * in.lm71_alpha * e * e * T / GJ).epsilon(2e-3));
  CHECK(it->value > 1.15 * axis);
  CHECK(*it->governing->x_m == Approx(12.5));
  CHECK(it->note.find("governs under track") != std::string::npos);
  // A planar deck's is left as it is.
  const campaigns::Campaign flat = campaigns::parse_campaign(planar(double_track({195})));
  std::vector<eurocode::Verdict> vf = v;
  campaigns::deflection_under_tracks(*campaigns::prepare(flat), vf);
  CHECK(vf[static_cast<std::size_t>(it - v.begin())].value == it->value);
}

TEST_CASE("A deck with torsion: its third torsional frequency beside n3 in the EN cut-off, a planar deck's unchanged",
          "[campaigns][torsion][cutoff]") {
  // The example's deck: n3 = 9 n0 = 36 Hz in bending above 3 n_T = 18 Hz: the cut-off the planar deck's.
  const campaigns::Campaign ex = campaigns::parse_campaign(double_track({195}));
  const campaigns::Campaign flat = campaigns::parse_campaign(planar(double_track({195})));
  REQUIRE(ex.variant_n3_torsion_hz.size() == 1);
  CHECK(ex.variant_n3_torsion_hz[0] == Approx(3 * 6.0).epsilon(5e-3));  // (3/2L)·√(GJ/I_p), 0.5 m elements
  CHECK(flat.variant_n3_torsion_hz.at(0) == 0.0);
  const double planar_cut = eurocode::acceleration_cutoff_hz(flat.n0_hz, flat.n3_hz);
  CHECK(campaigns::prepare(flat)->acceleration_cutoff_hz == planar_cut);  // bit for bit
  CHECK(campaigns::prepare(ex)->acceleration_cutoff_hz == planar_cut);
  // A torsionally stiffer deck: n_T = 15 Hz, its third torsional mode 45 Hz above the third bending one.
  const double L = 25.0, Ip = 150000.0, nT = 15.0;
  json stiff = double_track({195});
  stiff["bridge"]["GJ_Nm2"] = std::pow(2 * L * nT, 2) * Ip;
  const campaigns::Campaign s = campaigns::parse_campaign(stiff);
  CHECK(s.n3_hz == Approx(flat.n3_hz));  // n3 stays the bending one
  REQUIRE(s.variant_n3_torsion_hz.size() == 1);
  CHECK(s.variant_n3_torsion_hz[0] == Approx(3 * nT).epsilon(5e-3));
  CHECK(s.variant_n3_torsion_hz[0] > planar_cut);
  const auto ps = campaigns::prepare(s);
  CHECK(ps->acceleration_cutoff_hz == s.variant_n3_torsion_hz[0]);
  CHECK(campaigns::en_acceleration_cutoff_hz(s, 0) == s.variant_n3_torsion_hz[0]);
  // A band limit below it is refused there, as below the bending cut-off (the planar deck takes it).
  stiff["outputs"]["acceleration_cutoff_hz"] = 40.0;
  CHECK(campaign_test::pointer_of(stiff) == "/outputs/acceleration_cutoff_hz");
  json flat40 = planar(double_track({195}));
  flat40["outputs"]["acceleration_cutoff_hz"] = 40.0;
  CHECK(campaign_test::pointer_of(flat40) == "(accepted)");
  // The time step resolves it (1/(120 f_cut) of the highest cut-off).
  CHECK(s.solver.dt_s <= 1.0 / (120 * s.variant_n3_torsion_hz[0]) * (1 + 1e-12));
  CHECK(flat.solver.dt_s > s.solver.dt_s);
}

TEST_CASE("Modal groups on a deck with torsion: each track loaded in turn, read under it as the FE groups read it",
          "[campaigns][torsion][modal]") {
  // The refusal of before lifted (issue 40 item 1): the example with a modal group beside its FE one.
  json j = double_track({195});
  j["trains"].push_back({{"name", "modal"}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}});
  // The FE groups' Rayleigh damping at the first torsional mode (the fit is on bending modes 1 and 3, 1 % at 4
  // and 36 Hz: 0.75 % at n_T = 6 Hz), given to the modal group as its one ζ: both damp the torsional resonance
  // alike, the modal group's bending modes then a little less than the fit's (1 % at n0).
  const campaigns::Campaign c0 = campaigns::parse_campaign(j);
  REQUIRE(c0.groups.size() == 4);
  CHECK(c0.groups[2].name == "modal@track0");
  CHECK(c0.groups[3].name == "modal@track1");
  CHECK(c0.groups[3].loaded_track == 1);
  CHECK(c0.groups[3].solver == campaigns::GroupSolver::modal);
  const auto p0 = campaigns::prepare(c0);
  const auto nT = campaigns::lowest_torsional_mode(*p0->fe, 24);
  REQUIRE(nT);
  const double w = 2 * M_PI * nT->frequency_hz;
  const double zeta_T = p0->fe->rayleigh().alpha_per_s / (2 * w) + p0->fe->rayleigh().beta_s * w / 2;
  CHECK(zeta_T == Approx(0.0075).epsilon(0.01));
  j["trains"][1]["modal"] = {{"damping_ratio", zeta_T}};
  const campaigns::Campaign c = campaigns::parse_campaign(j);
  const auto p = campaigns::prepare(c);
  // Each modal group's basis: its bending and torsional modes to the cut-off, n0 the bending one.
  for (std::size_t g : {2, 3}) {
    REQUIRE(p->modal[g]);
    CHECK(p->modal[g]->n_torsional_modes() >= 3);
    CHECK(p->modal[g]->n0_hz == Approx(c.n0_hz).epsilon(1e-6));
    CHECK(p->modal[g]->cutoff_hz == Approx(p->acceleration_cutoff_hz).epsilon(1e-9));
  }
  const std::vector<campaigns::Case> cases = campaigns::expand_cases(c);
  REQUIRE(cases.size() == 4);
  std::vector<campaigns::CaseResult> r;
  for (const campaigns::Case& cs : cases) {
    r.push_back(campaigns::run_case(*p, cs));
    REQUIRE(r.back().status == "ok");
  }
  auto at = [](const campaigns::CaseResult& x, const std::string& name) {
    const auto v = campaigns::stored_metric(x.metrics, name);
    REQUIRE(v);
    return *v;
  };
  // The modal cases read what the FE cases read, under the loaded track, the other track and the edges: at
  // mid-span, where the torsional resonance governs, within 4 % (3.06 against 2.95 m/s²: the damping, one ζ
  // against the fit's per mode; with the same damping the two solvers agree within 0.4 %, tests/eurocode
  // test_modal_torsion.cpp). Undamped they differ more: the FE's band limit passes part of the modes between
  // the cut-off and 1.5 times it (here the sixth torsional one, 36.2 Hz), which the modal truncation drops.
  for (int k = 0; k < 2; ++k) {
    const campaigns::CaseResult &fe = r[static_cast<std::size_t>(k)], &md = r[static_cast<std::size_t>(2 + k)];
    const std::string other = "a_filtered_ms2@x=12.5,track=" + std::to_string(1 - k);
    INFO("track " << k << ": FE " << at(fe, "a_filtered_ms2@x=12.5") << ", modal " << at(md, "a_filtered_ms2@x=12.5"));
    CHECK(at(md, "a_filtered_ms2@x=12.5") == Approx(at(fe, "a_filtered_ms2@x=12.5")).epsilon(0.04));
    CHECK(at(md, "w_m@x=12.5") == Approx(at(fe, "w_m@x=12.5")).epsilon(0.01));
    CHECK(at(md, other) == Approx(at(fe, other)).epsilon(0.05));
    for (const char* y : {"-6", "6"}) {
      const std::string edge = std::string("a_edge_filtered_ms2@x=12.5,y=") + y;
      CHECK(at(md, edge) == Approx(at(fe, edge)).epsilon(0.05));
    }
    // The twist is the FE groups' (deck_twist_dynamic): a modal case records none, never a 0 that would pass.
    CHECK_FALSE(campaigns::stored_metric(md.metrics, "deck_twist_m"));
  }
  CHECK(at(r[2], "a_filtered_ms2@x=12.5") > 2.5);  // the torsional resonance, about 3 m/s²
  // Tracks at ±2.35 m on a symmetric deck: the modal cases mirror each other as the FE ones do.
  CHECK(at(r[2], "a_filtered_ms2@x=12.5,track=1") == Approx(at(r[3], "a_filtered_ms2@x=12.5,track=0")).epsilon(1e-9));
  CHECK(at(r[2], "a_edge_filtered_ms2@x=12.5,y=-6") == Approx(at(r[3], "a_edge_filtered_ms2@x=12.5,y=6")).epsilon(1e-9));
  // A planar deck's modal group reads its axis: far below the torsional deck's reading under its track.
  json flat = planar(double_track({195}));
  flat["trains"] = {{{"name", "modal"}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}, {"modal", {{"damping_ratio", zeta_T}}}}};
  const campaigns::Campaign cf = campaigns::parse_campaign(flat);
  const auto pf = campaigns::prepare(cf);
  const campaigns::CaseResult rf = campaigns::run_case(*pf, campaigns::expand_cases(cf).at(0));
  CHECK(at(rf, "a_filtered_ms2@x=12.5") < 0.6 * at(r[2], "a_filtered_ms2@x=12.5"));
  CHECK_FALSE(campaigns::stored_metric(rf.metrics, "a_edge_filtered_ms2@x=12.5,y=6"));
}

TEST_CASE("The dynamic twist needs every HSLM train in an FE group: one run modally only leaves a pass incomplete",
          "[campaigns][torsion][twist]") {
  json j = double_track({195});
  // The example's HSLM-A1 runs as moving forces, whose cases record the twist: nothing is missing.
  CHECK(campaigns::hslm_trains_without_twist(campaigns::parse_campaign(j)).empty());
  // HSLM-A1 also modally (recorded by its FE group) and HSLM-A2 modally only: A2's twist is not computed.
  j["trains"].push_back({{"name", "modal"}, {"solver", "modal"}, {"trains", {"HSLM-A1", "HSLM-A2"}}});
  const campaigns::Campaign c = campaigns::parse_campaign(j);
  CHECK(campaigns::hslm_trains_without_twist(c) == "HSLM-A2");
  const auto p = campaigns::prepare(c);
  eurocode::Verdict v = campaigns::dynamic_twist_verdict(*p, 1e-3, std::nullopt);
  REQUIRE(v.status == eurocode::CheckStatus::pass);  // 1.0 mm/3m against t2 = 3.0
  json summary = {{"warnings", json::array()}};
  campaigns::require_hslm_twist(c, v, summary);
  CHECK(v.status == eurocode::CheckStatus::incomplete);
  CHECK(v.note.find("HSLM-A2 ran on the modal solver only") != std::string::npos);
  REQUIRE(summary["warnings"].size() == 1);
  CHECK(summary["warnings"][0]["scope"] == "deck_twist_dynamic");
  // A fail from the trains that did record it stays a fail.
  eurocode::Verdict f = campaigns::dynamic_twist_verdict(*p, 3.5e-3, std::nullopt);
  campaigns::require_hslm_twist(c, f, summary);
  CHECK(f.status == eurocode::CheckStatus::fail);
  CHECK(summary["warnings"].size() == 1);
  // HSLM-A1 modally at a speed its FE group does not run (210 km/h): no twist there.
  json other = double_track({195});
  other["trains"].push_back({{"name", "modal"}, {"solver", "modal"}, {"trains", {"HSLM-A1"}}, {"speeds", {{"kmh", {195, 210}}}}});
  CHECK(campaigns::hslm_trains_without_twist(campaigns::parse_campaign(other)) == "HSLM-A1");
  other["trains"].back()["speeds"]["kmh"] = {195};
  CHECK(campaigns::hslm_trains_without_twist(campaigns::parse_campaign(other)).empty());
  // Real trains are not HSLM: a modal group of them leaves nothing missing.
  json real = double_track({195});
  real["trains"].push_back({{"name", "modal"}, {"solver", "modal"}, {"trains", {"ICE2"}}});
  CHECK(campaigns::hslm_trains_without_twist(campaigns::parse_campaign(real)).empty());
}

// [slow]: six cases on both tracks and the post-run reruns.
TEST_CASE("A campaign whose HSLM trains run modally only on a deck with torsion is no pass",
          "[campaigns][torsion][twist][slow]") {
  json j = double_track({195});
  j["trains"].push_back({{"name", "modal"}, {"solver", "modal"}, {"trains", {"HSLM-A2"}}});
  int status = 0;
  const json s = campaign_test::run(j, "twist-modal-hslm", &status);
  const json* dt = campaign_test::verdict(s, "deck_twist_dynamic");
  REQUIRE(dt);
  // HSLM-A1's FE cases recorded a twist below t2; HSLM-A2's modal ones none: incomplete, never a pass.
  CHECK((*dt)["value"].get<double>() > 0.0);
  CHECK((*dt)["status"] == "incomplete");
  CHECK((*dt)["note"].get<std::string>().find("HSLM-A2 ran on the modal solver only") != std::string::npos);
  // The run lists it among the checks that keep it from passing (the example is incomplete for its lateral
  // checks anyway, and two of the ten HSLM-A leave the deck acceleration incomplete: this entry is the rule's).
  bool listed = false;
  for (const json& m : s["missing_checks"])
    listed = listed || (m["check"] == "deck_twist_dynamic" && m["status"] == "incomplete");
  CHECK(listed);
  CHECK(status != 0);
  bool warned = false;
  for (const json& w : s["warnings"]) warned = warned || w["scope"] == "deck_twist_dynamic";
  CHECK(warned);
}
