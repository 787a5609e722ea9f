// Bridge parameters and checks at spot values computed by hand (fact sheet §2 formulas and [C] tables).
#include <catch2/catch.hpp>

#include "eurocode/checks.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

using namespace viaduct::eurocode;

TEST_CASE("Table 6.6 damping at hand-computed spans", "[eurocode][damping]") {
  // L = 10 m: steel 0.5 + 0.125·10 = 1.75 %; prestressed 1.0 + 0.07·10 = 1.7 %; RC 1.5 + 0.7 = 2.2 %.
  CHECK(table_6_6_damping_ratio(BridgeType::steel_or_composite, 10) == Approx(0.0175));
  CHECK(table_6_6_damping_ratio(BridgeType::prestressed_concrete, 10) == Approx(0.017));
  CHECK(table_6_6_damping_ratio(BridgeType::filler_beam_or_reinforced_concrete, 10) == Approx(0.022));
  // L = 16 m: steel 0.5 + 0.5 = 1.0 %.
  CHECK(table_6_6_damping_ratio(BridgeType::steel_or_composite, 16) == Approx(0.010));
  // L >= 20 m: 0.5 / 1.0 / 1.5 %, and continuous at 20 m.
  CHECK(table_6_6_damping_ratio(BridgeType::steel_or_composite, 36) == Approx(0.005));
  CHECK(table_6_6_damping_ratio(BridgeType::prestressed_concrete, 20) == Approx(0.010));
  CHECK(table_6_6_damping_ratio(BridgeType::filler_beam_or_reinforced_concrete, 50) == Approx(0.015));
  CHECK(table_6_6_damping_ratio(BridgeType::steel_or_composite, 19.999) == Approx(0.005).epsilon(1e-3));
  CHECK_THROWS(table_6_6_damping_ratio(BridgeType::steel_or_composite, 0.0));
}

TEST_CASE("Eq. 6.13 additional damping at hand-computed spans", "[eurocode][damping]") {
  // L = 10: (0.187 − 0.064)/(1 − 0.441 − 0.44 + 0.255) = 0.123/0.374 = 0.32888 %.
  CHECK(additional_damping_ratio(10) == Approx(0.0032888).epsilon(1e-4));
  // L = 15: (0.2805 − 0.144)/(1 − 0.6615 − 0.99 + 0.860625) = 0.1365/0.209125 = 0.65272 %.
  CHECK(additional_damping_ratio(15) == Approx(0.0065272).epsilon(1e-4));
  // L = 5: (0.0935 − 0.016)/(1 − 0.2205 − 0.11 + 0.031875) = 0.0775/0.701375 = 0.11050 %.
  CHECK(additional_damping_ratio(5) == Approx(0.0011050).epsilon(1e-3));
  CHECK(additional_damping_ratio(30) == 0.0);
  CHECK(additional_damping_ratio(29.8) == 0.0);  // formula < 0 there: Fig. 6.15 shows 0
  const DesignDamping mf = design_damping(BridgeType::steel_or_composite, 15, AnalysisKind::moving_force);
  CHECK(mf.total_ratio == Approx(0.005 + 0.125 * 5 / 100 + 0.0065272).epsilon(1e-4));
  const DesignDamping vbi = design_damping(BridgeType::steel_or_composite, 15, AnalysisKind::vehicle_bridge_interaction);
  CHECK(vbi.additional_ratio == 0.0);
  CHECK(vbi.total_ratio == Approx(0.01125));
}

TEST_CASE("Figure 6.10 limits at tabulated spans, continuous at 20 m", "[eurocode][frequency]") {
  // Fact sheet §2.1 [C] table.
  const double L[] = {4, 10, 15, 20, 25, 36, 50, 100};
  const double up[] = {33.60, 16.93, 12.50, 10.08, 8.53, 6.49, 5.08, 3.02};
  const double lo[] = {20.00, 8.00, 5.33, 4.00, 3.51, 2.83, 2.33, 1.54};
  for (int i = 0; i < 8; ++i) {
    INFO("L = " << L[i]);
    const FrequencyLimits f = figure_6_10_limits(L[i]);
    CHECK(f.upper_hz == Approx(up[i]).margin(0.006));
    CHECK(f.lower_hz == Approx(lo[i]).margin(0.006));
    CHECK(f.within_validity);
  }
  // Both branches of the lower limit give ≈ 4.0 Hz at 20 m.
  CHECK(figure_6_10_limits(20.0001).lower_hz == Approx(figure_6_10_limits(19.9999).lower_hz).margin(0.005));
  CHECK_FALSE(figure_6_10_limits(120).within_validity);
  CHECK(assess_first_frequency(36, 3.86).position == FrequencyPosition::within);  // Skidträsk (fact sheet §7)
  CHECK(assess_first_frequency(20, 3.9).position == FrequencyPosition::below_lower);
  CHECK(assess_first_frequency(20, 10.1).position == FrequencyPosition::above_upper);
}

TEST_CASE("Speed range runs from 40 m/s to 1.2 V and contains the resonant speeds", "[eurocode][speeds]") {
  SpeedRangeOptions o;
  o.max_line_speed_m_per_s = 300 / 3.6;
  o.frequencies_hz = {5.0};
  o.wavelengths_m = {18.0};
  const SpeedRange r = design_speed_range(o);
  CHECK(r.speeds_m_per_s.front() == Approx(40.0));
  CHECK(r.speeds_m_per_s.back() == Approx(100.0));
  auto has = [&](double v) {
    for (double s : r.speeds_m_per_s)
      if (std::abs(s - v) < 1e-9) return true;
    return false;
  };
  CHECK(has(90.0));  // 5 Hz × 18 m / 1
  CHECK(has(45.0));  // / 2
  REQUIRE(r.resonances.size() == 4);
  CHECK(r.resonances[0].speed_m_per_s == Approx(22.5));
  CHECK_FALSE(r.resonances[0].in_range);
  CHECK(r.resonances[3].speed_m_per_s == Approx(90.0));
  for (std::size_t k = 1; k < r.speeds_m_per_s.size(); ++k) {
    const double gap = r.speeds_m_per_s[k] - r.speeds_m_per_s[k - 1];
    CHECK(gap > 0);
    CHECK(gap <= 5 / 3.6 + 1e-9);
    const double mid = 0.5 * (r.speeds_m_per_s[k] + r.speeds_m_per_s[k - 1]);
    if (std::abs(mid - 90.0) < 1.0) CHECK(gap <= 1 / 3.6 + 1e-9);  // refined near resonance
  }
  o.max_line_speed_m_per_s = 30.0;
  CHECK_THROWS_AS(design_speed_range(o), std::invalid_argument);
}

TEST_CASE("A train's resonance wavelengths are the peaks of its load spectrum: D/i for equal coaches", "[eurocode][speeds]") {
  // Ten equal loads every D = 20 m: A(λ) = |sin(πND/λ) / (N·sin(πD/λ))| (a Dirichlet kernel), 1 at λ = D/i
  // and below 0.23 between (its largest side lobe, ≈ 1/(N·sin(3π/2N))).
  std::vector<viaduct::Axle> comb;
  for (int j = 0; j < 10; ++j) comb.push_back({20.0 * j, 1.0e5});
  const auto w = train_resonance_wavelengths(comb, 4.5, 25.0);
  REQUIRE(w.size() == 4);
  for (int i = 1; i <= 4; ++i) {
    CHECK(w[static_cast<std::size_t>(4 - i)].wavelength_m == Approx(20.0 / i).epsilon(1e-7));  // a flat top: √ε
    CHECK(w[static_cast<std::size_t>(4 - i)].amplitude == Approx(1.0).epsilon(1e-9));
  }
  const double lobe = std::abs(std::sin(M_PI * 10 * 1.5 / 10) / (10 * std::sin(M_PI * 1.5 / 10)));  // λ = D/1.15
  CHECK(train_load_spectrum(comb, 20.0 / 1.15) == Approx(lobe).epsilon(0.02));
  CHECK(lobe < 0.23);
  // Between the peaks only side lobes (an interval away from every D/i, its ends low too); an interval
  // ending on a peak's flank keeps them out (they fall below half of its end).
  const auto lobes = train_resonance_wavelengths(comb, 11.5, 17.0);
  REQUIRE_FALSE(lobes.empty());
  for (const auto& l : lobes) CHECK(l.amplitude < 0.25);
  CHECK(train_resonance_wavelengths(comb, 11.0, 19.0).empty());
  // The Talgo's single axles every 13.14 m (IAPF Annex C.2) govern its spectrum; the ICE 2's coaches every
  // 26.40 m give D, D/3 and D/4 (its bogie centres 19 m apart weaken D/2).
  auto near = [](const std::vector<TrainWavelength>& t, double lambda) {
    return std::any_of(t.begin(), t.end(),
                       [&](const TrainWavelength& x) { return std::abs(x.wavelength_m / lambda - 1) < 0.01; });
  };
  const auto talgo = train_resonance_wavelengths(find_train("TalgoAV")->axles, 5.0, 40.0);
  REQUIRE_FALSE(talgo.empty());
  const auto top =
      std::max_element(talgo.begin(), talgo.end(), [](const auto& a, const auto& b) { return a.amplitude < b.amplitude; });
  CHECK(top->wavelength_m == Approx(13.14).epsilon(0.01));
  const auto ice = train_resonance_wavelengths(find_train("ICE2")->axles, 5.0, 40.0);
  CHECK(near(ice, 26.40));
  CHECK(near(ice, 26.40 / 3));
  CHECK(near(ice, 26.40 / 4));
  CHECK(train_resonance_wavelengths({}, 5.0, 40.0).empty());
  CHECK(train_resonance_wavelengths(comb, 40.0, 5.0).empty());
}

TEST_CASE("Figure 6.9 screening answers required / not required / cannot decide", "[eurocode][screening]") {
  ScreeningInput in;
  in.span_m = 20;
  in.n0_hz = 6.0;  // within [4.0, 10.08]
  in.max_line_speed_m_per_s = 160 / 3.6;
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::not_required);
  in.n0_hz = 12.0;  // above the upper limit
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::required);
  in.n0_hz = 3.5;  // below the lower limit 80/L = 4.0 Hz: required at any speed, continuous or not
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::required);
  in.continuous = true;
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::required);
  in.continuous = false;
  in.n0_hz = 6.0;
  in.max_line_speed_m_per_s = 300 / 3.6;
  const ScreeningResult r = dynamic_analysis_required(in);
  CHECK(r.decision == ScreeningDecision::cannot_decide);  // n_T unknown
  CHECK(r.unverified);
  in.torsion_frequency_hz = 6.5;  // <= 1.2 n0
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::required);
  in.torsion_frequency_hz = 9.0;
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::cannot_decide);  // no (v/n0)lim
  in.v_over_n0_limit_m = 20.0;                                                        // v/n0 = 83.3/6 = 13.9 m
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::not_required);
  in.v_over_n0_limit_m = 10.0;
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::required);
  in.simple_structure = false;
  CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::required);
  const auto j = to_json(dynamic_analysis_required(in));
  CHECK(j["decision"] == "required");
  CHECK(j["unverified"] == true);
  CHECK(j["path"].size() >= 2);
}

TEST_CASE("Parameter records serialise to JSON with their clause", "[eurocode][json]") {
  const auto d = to_json(design_damping(BridgeType::steel_or_composite, 36, AnalysisKind::moving_force));
  CHECK(d["total_ratio"].get<double>() == Approx(0.005));
  const auto f = to_json(assess_first_frequency(36, 3.86));
  CHECK(f["position"] == "within_limits");
  CHECK(f["lower_limit_hz"].get<double>() == Approx(2.83).margin(0.006));
  SpeedRangeOptions o;
  o.max_line_speed_m_per_s = 250 / 3.6;
  const auto s = to_json(design_speed_range(o));
  CHECK(s["speeds_kmh"].back().get<double>() == Approx(300.0));
  CHECK(s["speeds_kmh"].front().get<double>() == Approx(144.0));
}

TEST_CASE("Checks give structured verdicts with limits, utilisation and clause", "[eurocode][checks]") {
  const Verdict a = check_deck_acceleration(4.2, TrackForm::ballasted, GoverningCase{"HSLM-A3", 90.0, 10.0});
  CHECK(a.limit == 3.5);
  CHECK(a.utilisation == Approx(1.2));
  CHECK(a.status == CheckStatus::fail);
  CHECK(check_deck_acceleration(4.2, TrackForm::direct_fastening).status == CheckStatus::pass);
  const auto j = to_json(a);
  CHECK(j["status"] == "fail");
  CHECK(j["governing"]["train"] == "HSLM-A3");
  CHECK(j["governing"]["speed_kmh"].get<double>() == Approx(324.0));
  CHECK(j["clause"].get<std::string>().find("A2.4.4.2.1") != std::string::npos);

  CHECK(check_vertical_deflection(-0.03, 20).limit == Approx(20.0 / 600));
  CHECK(check_vertical_deflection(-0.03, 20).status == CheckStatus::pass);
  CHECK(check_passenger_comfort(1.1, ComfortLevel::very_good).status == CheckStatus::fail);
  CHECK(check_passenger_comfort(1.1, ComfortLevel::good).status == CheckStatus::pass);
  CHECK(comfort_limit_ms2(ComfortLevel::acceptable) == 2.0);
  CHECK(check_end_rotation(7e-3, DeckEnd::abutment).status == CheckStatus::fail);

  // Φ₂(LΦ = 16 m) = 1.44/(4 − 0.2) + 0.82 = 1.198947; Φ₃ = 2.16/3.8 + 0.73 = 1.298421.
  CHECK(phi_2(16) == Approx(1.198947).epsilon(1e-6));
  CHECK(phi_3(16) == Approx(1.298421).epsilon(1e-6));
  CHECK(phi_2(1.0) == 1.67);  // capped
  CHECK(phi_3(400) == 1.0);   // 2.16/19.8 + 0.73 = 0.839 -> 1.00
  // φ'' at v = 11 m/s (α = 0.5), LΦ = 10, n0 = 8: 0.005·[56 e^{-1} + 50·0 ] = 0.10301.
  CHECK(phi_double_prime(11, 10, 8) == Approx(0.005 * 56 * std::exp(-1.0)).epsilon(1e-9));
  CHECK(phi_dyn_prime(1.3, 1.0) == Approx(0.3));

  DynamicFactorInput d;
  d.phi_dyn_prime = 0.5;
  d.phi_double_prime = 0.2;
  d.train_static_effect = 3000;
  d.lm71_static_effect = 4000;
  d.determinant_length_m = 16;
  const Verdict f = check_dynamic_factor(d);
  CHECK(f.value == Approx(1.6 * 3000));
  CHECK(f.limit == Approx(1.198947 * 4000).epsilon(1e-6));
  // Eq. 6.15 selects the governing design effect (fact sheet [Vs], S5): information, never pass/fail.
  CHECK(f.status == CheckStatus::info);
  CHECK(to_json(f)["status"] == "info");
  CHECK(f.note.find("dynamic-analysis effect governs") != std::string::npos);  // 4800 > 4796
  d.phi_dyn_prime = 0.1;                                                       // 1.2 × 3000 = 3600 < 4796: Φ × LM71 governs
  CHECK(check_dynamic_factor(d).status == CheckStatus::info);
  CHECK(check_dynamic_factor(d).note.find("Phi x LM71 governs") != std::string::npos);
  // Issue 38: Eqs 6.4/6.5 were re-read in the stored sources: the note says so, never "from memory".
  CHECK(check_dynamic_factor(d).note.find("from memory") == std::string::npos);
  CHECK(check_dynamic_factor(d).note.find("Eq. 6.4/6.5 with their bounds confirmed") != std::string::npos);
  CHECK_FALSE(check_dynamic_factor(d).limit_unverified);

  const auto nc = not_checkable_in_planar_model();
  REQUIRE(nc.size() == 3);
  for (const auto& v : nc) {
    CHECK(v.status == CheckStatus::not_checkable_in_planar_model);
    CHECK(to_json(v)["value"].is_null());
  }
  CHECK(nc[0].id == "deck_twist");
}

TEST_CASE("Limits: confirmed values are not flagged, overrides carry their source", "[eurocode][checks][limits]") {
  // The fact sheet's verification-status table confirms these ([Vs]): no "unverified" on them.
  const auto j = to_json(check_deck_acceleration(3.0, TrackForm::ballasted));
  CHECK(j["limit_unverified"] == false);
  CHECK(j["limit_source"].get<std::string>().find("NBN EN 1990 ANB") != std::string::npos);
  CHECK_FALSE(check_deck_acceleration(3.0, TrackForm::direct_fastening).limit_unverified);
  CHECK_FALSE(check_vertical_deflection(0.01, 20).limit_unverified);
  CHECK_FALSE(check_passenger_comfort(0.5, ComfortLevel::good).limit_unverified);
  CHECK_FALSE(check_end_rotation(1e-3, DeckEnd::abutment).limit_unverified);
  CHECK(check_end_rotation(1e-3, DeckEnd::abutment).limit_source.find("Infrabel") != std::string::npos);
  // Not in the table: kept unverified.
  const auto nc = not_checkable_in_planar_model();
  CHECK_FALSE(nc[0].limit_unverified);  // deck twist [Vs]
  CHECK(nc[1].limit_unverified);        // Table A2.8
  CHECK(nc[2].limit_unverified);        // 1.2 Hz lateral
  const DesignLimits rec = DesignLimits::recommended();
  for (const auto& [key, member] : DesignLimits::keys()) {
    INFO(key);
    const Limit& l = rec.*member;
    CHECK(l.value > 0);
    CHECK_FALSE(l.source.empty());
    CHECK_FALSE(l.overridden);
  }

  // A National Annex value replaces the recommended one and the verdict says whose it is.
  DesignLimits na = DesignLimits::recommended();
  na.deck_acceleration_ballasted_ms2 = {3.0, "NA test annex, clause 9", false, true};
  na.deflection_span_ratio = {800.0, "railway rule R-1", false, true};
  const Verdict a = check_deck_acceleration(3.2, TrackForm::ballasted, {}, na);
  CHECK(a.limit == 3.0);
  CHECK(a.status == CheckStatus::fail);  // passes at 3.5, fails at 3.0
  CHECK(check_deck_acceleration(3.2, TrackForm::ballasted).status == CheckStatus::pass);
  CHECK(a.limit_overridden);
  CHECK(to_json(a)["limit_source"] == "NA test annex, clause 9");
  CHECK(check_vertical_deflection(0.03, 24, {}, na).limit == Approx(24.0 / 800));
  CHECK(to_json(na)["deflection_span_ratio"]["overridden"] == true);
  // Issue 38: whose default each is. EN 1990 A2.4.4.2.3 leaves the end rotations to the relevant authority:
  // they are a railway authority's rule, never labelled "EN recommended".
  const nlohmann::json lj = to_json(rec);
  CHECK(lj["end_rotation_abutment_rad"]["origin"] == "railway authority");
  CHECK(lj["end_rotation_between_decks_rad"]["origin"] == "railway authority");
  CHECK(lj["deck_acceleration_ballasted_ms2"]["origin"] == "EN recommended");
  CHECK(lj["comfort_very_good_ms2"]["origin"] == "EN recommended");
}

TEST_CASE("Speeds lie on an exact decimal grid in km/h without near-duplicates", "[eurocode][speeds]") {
  SpeedRangeOptions o;
  o.max_line_speed_m_per_s = 200 / 3.6;  // up to 240 km/h
  o.min_speed_m_per_s = 144 / 3.6;
  o.frequencies_hz = {4.03, 5.0};  // two frequencies: overlapping refinement windows
  o.wavelengths_m = hslm_a_wavelengths_m();
  const SpeedRange r = design_speed_range(o);
  const auto j = to_json(r);
  std::vector<double> kmh = j["speeds_kmh"].get<std::vector<double>>();
  CHECK(kmh.front() == 144.0);
  CHECK(kmh.back() == 240.0);  // not 240.00000000000003
  for (std::size_t k = 0; k < kmh.size(); ++k) {
    INFO(kmh[k]);
    // Every speed a decimal with at most one digit after the point, exactly as a double prints it.
    CHECK(std::abs(kmh[k] * 10 - std::round(kmh[k] * 10)) < 1e-9);
    CHECK(speed_kmh(r.speeds_m_per_s[k]) == kmh[k]);
    if (k > 0) CHECK(kmh[k] - kmh[k - 1] >= 0.25 - 1e-9);  // merged: nothing 0.002 km/h apart
  }
  // Every resonant speed in range is represented within a quarter of the refine step.
  for (const auto& rs : r.resonances) {
    if (!rs.in_range) continue;
    double nearest = 1e9;
    for (double s : kmh) nearest = std::min(nearest, std::abs(s - rs.speed_m_per_s * 3.6));
    CHECK(nearest <= 0.3);
  }
}

TEST_CASE("Speed coverage: every group reaches 1.2 x its speed, the least-covered group governs", "[eurocode][checks][speeds]") {
  const double line = 250 / 3.6;  // maximum design speed 300 km/h (EN 1991-2 6.4.6.2(1))
  // One series: the top speed against 1.2 x the line speed, to a relative 1e-9 (299.9999999997 passes).
  CHECK(check_speed_coverage(300 / 3.6, line).status == CheckStatus::pass);
  CHECK(check_speed_coverage(300 / 3.6 * (1 - 1e-12), line).status == CheckStatus::pass);
  CHECK(check_speed_coverage(299 / 3.6, line).status == CheckStatus::incomplete);
  CHECK(check_speed_coverage(299 / 3.6, line).utilisation == Approx(300.0 / 299.0));
  // Groups: the HSLM group's 300 km/h does not cover the real train's 250; the real train governs.
  std::vector<GroupSpeeds> g = {{"hslm", 300 / 3.6, {}}, {"ice", 250 / 3.6, {}}, {"talgo", 280 / 3.6, {}}};
  Verdict v = check_speed_coverage(g, line);
  CHECK(v.status == CheckStatus::incomplete);
  REQUIRE(v.governing);
  CHECK(v.governing->train == "ice");
  CHECK(v.value == Approx(250.0));
  CHECK(v.limit == Approx(300.0));
  CHECK(v.note.find("2 of 3 train groups") != std::string::npos);
  CHECK(v.note.find("group \"talgo\" stops at 280 km/h") != std::string::npos);
  // Permitted speeds below the line's: 1.2 x 200 = 240 and 1.2 x 230 = 276 km/h, both reached.
  g[1].permitted_speed_m_per_s = 200 / 3.6;
  g[2].permitted_speed_m_per_s = 230 / 3.6;
  v = check_speed_coverage(g, line);
  CHECK(v.status == CheckStatus::pass);
  CHECK(v.governing->train == "hslm");  // 300/300 = 1 is the least cover (ice 250/240, talgo 280/276)
  CHECK(v.limit_source.find("maximum line speed") != std::string::npos);
  g[0].highest_speed_m_per_s = 320 / 3.6;  // now talgo's 280/276 is the least
  v = check_speed_coverage(g, line);
  CHECK(v.governing->train == "talgo");
  CHECK(v.limit == Approx(276.0));
  CHECK(v.limit_source.find("permitted vehicle speed") != std::string::npos);
  // ... and above it, the line's speed bounds the train (a permitted 350 km/h still needs 300 km/h).
  g[2].permitted_speed_m_per_s = 350 / 3.6;
  v = check_speed_coverage(g, line);
  CHECK(v.status == CheckStatus::incomplete);
  CHECK(v.governing->train == "talgo");
  CHECK(v.limit == Approx(300.0));
  CHECK_THROWS_AS(check_speed_coverage(std::vector<GroupSpeeds>{}, line), std::invalid_argument);
  CHECK_THROWS_AS(check_speed_coverage(std::vector<GroupSpeeds>{{"a", 0.0, {}}}, line), std::invalid_argument);
}

TEST_CASE("Figure 6.9: a deck with n_T <= 1.2 n0 takes no 'not required' route (issue 40)", "[eurocode][screening][torsion]") {
  ScreeningInput in;
  in.span_m = 20;
  in.n0_hz = 6.0;  // within [4.0, 10.08]
  in.max_line_speed_m_per_s = 160 / 3.6;
  for (bool continuous : {false, true}) {  // both V <= 200 km/h routes to "not required"
    in.continuous = continuous;
    in.torsion_frequency_hz.reset();
    CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::not_required);
    in.torsion_frequency_hz = 7.1;  // below 1.2 n0 = 7.2 Hz
    const ScreeningResult r = dynamic_analysis_required(in);
    CHECK(r.decision == ScreeningDecision::required);
    CHECK(r.reason.rfind("n_T <= 1.2 n0", 0) == 0);
    CHECK(r.path.back().find("n_T = 7.1 Hz") == 0);
    in.torsion_frequency_hz = 7.3;  // above: the route of before
    CHECK(dynamic_analysis_required(in).decision == ScreeningDecision::not_required);
  }
  // The torsion box labelled as the fact sheet's verification table marks it ("torsion check n_T > 1.2 n0" [Vs]).
  const std::string box = "n_T <= 1.2 n0: dynamic analysis including torsion (Fig. 6.9 [Vs])";
  in.continuous = false;
  in.torsion_frequency_hz = 6.0;  // well below 1.2 n0 = 7.2 Hz
  CHECK(dynamic_analysis_required(in).reason.rfind(box, 0) == 0);
  // V > 200 km/h with (v/n0)lim given: the n_T box as before.
  in.max_line_speed_m_per_s = 300 / 3.6;
  in.v_over_n0_limit_m = 20.0;
  in.torsion_frequency_hz = 7.0;
  const ScreeningResult high = dynamic_analysis_required(in);
  CHECK(high.decision == ScreeningDecision::required);
  CHECK(high.reason == box);
}
