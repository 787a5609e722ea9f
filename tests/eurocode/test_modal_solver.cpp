// The modal moving-force solver against independent references: Frýba's closed-form series for one force
// on a simply supported beam, the engine's FE Newmark moving-force solver on the same bare bridge, static
// closed forms, HSLM resonance at v = n0·D/i, and thread-count independence of the envelope.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <thread>

#include "engine/model_checks.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/filter.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/trains.hpp"

using namespace viaduct;
using namespace viaduct::eurocode;

namespace {
// 20 m simply supported beam, μ = 15 000 kg/m, EI for n0 = 5 Hz: n0 = (π/2L²)·√(EI/μ).
constexpr double L = 20.0, mu = 15000.0;
const double EI = mu * std::pow(5.0 * 2 * L * L / M_PI, 2);

BridgeInput bridge(double damping = 0.0, double element = 0.5) {
  BridgeInput b;
  b.spans_m = {L};
  b.EI_Nm2 = {EI};
  b.mass_kg_per_m = {mu};
  b.damping_ratio = damping;
  b.element_m = element;
  return b;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
double max_abs_v(const std::vector<double>& a) {
  double m = 0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}
}  // namespace

TEST_CASE("Cut-off frequency is max(30 Hz, 1.5 n0, n3) and the basis keeps modes up to it", "[eurocode][modal]") {
  CHECK(acceleration_cutoff_hz(5, 45) == 45);
  CHECK(acceleration_cutoff_hz(25, 28) == 37.5);
  CHECK(acceleration_cutoff_hz(3, 20) == 30);
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  const ModalBasis b = build_modal_basis(m, {});
  // Simply supported beam: n_j = j²·n0 -> 5, 20, 45 Hz (cut-off n3 = 45 Hz), next 80 Hz.
  REQUIRE(b.n_modes() == 3);
  CHECK(b.n0_hz == Approx(5.0).epsilon(1e-5));
  CHECK(b.frequencies_hz[1] == Approx(20.0).epsilon(1e-4));
  CHECK(b.cutoff_hz == Approx(45.0).epsilon(1e-3));
  CHECK_THROWS_AS(build_modal_basis(m, {std::nullopt, 0}), std::invalid_argument);
}

TEST_CASE("Modal solver matches Frýba's series for one force on a simply supported beam", "[eurocode][modal]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  const ModalBasis b = build_modal_basis(m, {});  // undamped, modes 1..3
  const double F = 100e3;
  for (double v : {25.0, 60.0}) {
    INFO("v = " << v);
    ModalRunOptions o;
    o.sections_m = {L / 2, L / 4};
    o.keep_history = true;
    const ModalPassageResult r = run_modal_passage(b, {{0.0, F}}, v, o);
    // Frýba (1972), undamped, from rest, force on the span (0 <= t <= L/v):
    //   w(x,t) = −Σ_j (2F/μL)/(ω_j² − Ω_j²)·[sin Ω_j t − (Ω_j/ω_j) sin ω_j t]·sin(jπx/L),
    //   ω_j = (jπ/L)²√(EI/μ), Ω_j = jπv/L.
    for (int s = 0; s < 2; ++s) {
      const double x = o.sections_m[s];
      std::vector<double> w_ref, a_ref, w, a;
      for (std::size_t n = 0; n < r.history.t_s.size(); ++n) {
        const double t = r.history.t_s[n];
        if (t > L / v) break;
        double ws = 0, as = 0;
        for (int j = 1; j <= 400; ++j) {
          const double wj = std::pow(j * M_PI / L, 2) * std::sqrt(EI / mu), Oj = j * M_PI * v / L;
          const double c = 2 * F / (mu * L) / (wj * wj - Oj * Oj) * std::sin(j * M_PI * x / L);
          ws -= c * (std::sin(Oj * t) - Oj / wj * std::sin(wj * t));
          if (j <= 3) as -= c * (-Oj * Oj * std::sin(Oj * t) + Oj * wj * std::sin(wj * t));  // same 3 modes
        }
        w_ref.push_back(ws);
        a_ref.push_back(as);
        w.push_back(r.history.displacement_m[s][n]);
        a.push_back(r.history.acceleration_ms2[s][n]);
      }
      INFO("x = " << x);
      CHECK(max_abs_v(w) == Approx(max_abs_v(w_ref)).epsilon(2e-3));
      CHECK(max_abs_diff(w, w_ref) < 3e-3 * max_abs_v(w_ref));
      CHECK(max_abs_v(a) == Approx(max_abs_v(a_ref)).epsilon(5e-3));
      CHECK(max_abs_diff(a, a_ref) < 1e-2 * max_abs_v(a_ref));
    }
  }
}

TEST_CASE("Static influence lines reproduce FL³/48EI, the LM71 midspan moment and end rotation", "[eurocode][modal]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  const ModalBasis b = build_modal_basis(m, {});
  const double F = 100e3;
  const auto st = static_train_peaks(b, {{0.0, F}}, {L / 2}, 0.05);
  CHECK(st[0].max_abs_displacement_m == Approx(F * L * L * L / (48 * EI)).epsilon(1e-6));
  CHECK(st[0].max_abs_moment_Nm == Approx(F * L / 4).epsilon(1e-4));
  // LM71 midspan moment on a 20 m span, by hand: the group with an axle at midspan (axles at −1.6, 0, 1.6,
  // 3.2 m from midspan, η = (10 − |a|)/2 = 4.2, 5, 4.2, 3.4 -> 250·16.8 = 4200 kN·m) and 80 kN/m outside
  // [−2.4, 4.0]: ∫η over the span = 50, inside 10.56 + 16 = 26.56 -> 80·23.44 = 1875.2 kN·m.
  const auto lm = lm71_static_peaks(b, {L / 2}, 1.0, 0.05);
  CHECK(lm[0].max_abs_moment_Nm == Approx(6075.2e3).epsilon(2e-3));
  // End rotation at the left support: influence θ(x) = b(L² − b²)/(6EIL), b = L − x, all of one sign, so the
  // uniform load covers the whole span outside the point-force zone; brute-force the group position here.
  auto theta = [&](double x) {
    const double bb = L - x;
    return bb * (L * L - bb * bb) / (6 * EI * L);
  };
  auto theta_int = [&](double x) {  // ∫_0^x θ dx' (antiderivative in b = L − x')
    auto F = [&](double bb) { return (L * L * bb * bb / 2 - bb * bb * bb * bb / 4) / (6 * EI * L); };
    return F(L) - F(L - x);
  };
  double theta_ref = 0;
  for (double a = -6.4; a <= L + 0.8; a += 0.001) {
    double e = 0;
    for (int k = 0; k < 4; ++k)
      if (a + 1.6 * k >= 0 && a + 1.6 * k <= L) e += 250e3 * theta(a + 1.6 * k);
    const double z0 = std::clamp(a - 0.8, 0.0, L), z1 = std::clamp(a + 5.6, 0.0, L);
    e += 80e3 * (theta_int(L) - (theta_int(z1) - theta_int(z0)));
    theta_ref = std::max(theta_ref, e);
  }
  CHECK(lm71_static_rotation_rad(b, 0.0, 1.0, 0.05) == Approx(theta_ref).epsilon(2e-3));
  const auto lm_a = lm71_static_peaks(b, {L / 2}, 1.33, 0.05);
  CHECK(lm_a[0].max_abs_moment_Nm == Approx(1.33 * lm[0].max_abs_moment_Nm));
}

TEST_CASE("Modal solver matches the FE moving-force solver on the same bare bridge", "[eurocode][modal]") {
  // Rayleigh 1 % at modes 1 and 2 in the FE model; the modal solver uses the same modal ratios.
  const StructureModel m = StructureModel::build(bridge(0.01, 0.5), std::nullopt);
  const auto axles = hslm_a_axles(1);
  const double dt = 2e-4;
  ModalBasisOptions bo;
  bo.damping = ModalDamping::rayleigh_of_model;
  for (double v : {70.0, 90.0}) {  // 90 m/s = n0·D: resonance of HSLM-A1
    INFO("v = " << v);
    PassageInput in;
    in.bridge = m.bridge_input();
    in.axles = axles;
    in.speed_m_per_s = v;
    in.solver.dt_s = dt;
    in.outputs.sections_m = {L / 2};
    const PassageResult fe = run_moving_force_passage(m, in, true);
    const auto& cols = fe.history.columns;
    const std::size_t nc = cols.size();
    int iw = -1, ia = -1;
    for (std::size_t c = 0; c < nc; ++c) {
      if (cols[c].rfind("w_m@", 0) == 0) iw = static_cast<int>(c);
      if (cols[c].rfind("a_ms2@", 0) == 0) ia = static_cast<int>(c);
    }
    REQUIRE(iw > 0);
    REQUIRE(ia > 0);
    std::vector<double> fe_a;
    for (std::size_t r = 0; r < fe.history.n_rows(); ++r) fe_a.push_back(fe.history.values[r * nc + ia]);

    // Displacement: modes up to the cut-off (3) with the static correction.
    ModalRunOptions o;
    o.sections_m = {L / 2};
    o.dt_s = dt;
    o.keep_history = true;
    const ModalBasis b3 = build_modal_basis(m, bo);
    const ModalPassageResult md = run_modal_passage(b3, axles, v, o);
    CHECK(md.steps == fe.steps);
    CHECK(md.sections[0].max_abs_displacement_m == Approx(fe.sections[0].max_abs_displacement_m).epsilon(0.01));

    // Acceleration: the FE history has every mode of the model; keep the modes up to 150 Hz in the modal
    // solver and band-limit both at 30 Hz with the same zero-phase filter, so both keep the same content.
    ModalBasisOptions bo150 = bo;
    bo150.cutoff_hz = 150.0;
    const ModalBasis b150 = build_modal_basis(m, bo150);
    REQUIRE(b150.n_modes() >= 5);
    const ModalPassageResult ma = run_modal_passage(b150, axles, v, o);
    const BandLimit lp{30.0, 1.0 / dt};
    const double a_fe = max_abs(band_limited(fe_a, lp));
    CHECK(filtered_peak(fe.history, cols[ia], 30.0) == a_fe);
    const double a_md = max_abs(band_limited(ma.history.acceleration_ms2[0], lp));
    CHECK(a_md == Approx(a_fe).epsilon(0.01));
    // Unfiltered, the kept-mode acceleration of the cut-off basis is what the modal solver reports.
    CHECK(md.sections[0].max_abs_acceleration_ms2 > 0.0);
  }
}

TEST_CASE("Modal solver matches the FE solver on a two-span continuous bridge", "[eurocode][modal]") {
  BridgeInput b2 = bridge(0.01, 0.5);
  b2.spans_m = {L, L};
  b2.EI_Nm2 = {EI, EI};
  b2.mass_kg_per_m = {mu, mu};
  const StructureModel m = StructureModel::build(b2, std::nullopt);
  ModalBasisOptions bo;
  bo.damping = ModalDamping::rayleigh_of_model;
  const ModalBasis b = build_modal_basis(m, bo);
  // Two equal continuous spans: the first mode is the single span's (5 Hz), the second (3.9266/π)² × 5 Hz.
  CHECK(b.n0_hz == Approx(5.0).epsilon(1e-4));
  CHECK(b.frequencies_hz[1] == Approx(5.0 * std::pow(3.92660 / M_PI, 2)).epsilon(1e-3));
  const auto axles = hslm_a_axles(3);
  PassageInput in;
  in.bridge = b2;
  in.axles = axles;
  in.speed_m_per_s = 80.0;
  in.solver.dt_s = 5e-4;
  in.outputs.sections_m = {L / 2, 1.5 * L, L};
  const PassageResult fe = run_moving_force_passage(m, in, false);
  ModalRunOptions o;
  o.sections_m = in.outputs.sections_m;
  o.dt_s = in.solver.dt_s;
  const ModalPassageResult md = run_modal_passage(b, axles, 80.0, o);
  for (int s = 0; s < 2; ++s) {
    INFO("x = " << o.sections_m[s]);
    CHECK(md.sections[s].max_abs_displacement_m == Approx(fe.sections[s].max_abs_displacement_m).epsilon(0.01));
    CHECK(md.sections[s].max_abs_moment_Nm == Approx(fe.sections[s].max_abs_bending_moment_Nm).epsilon(0.01));
  }
  // Hogging moment over the middle support.
  CHECK(md.sections[2].min_moment_Nm == Approx(fe.sections[2].min_bending_moment_Nm).epsilon(0.01));
}

TEST_CASE("HSLM trains resonate at v = n0·D/i", "[eurocode][modal]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  ModalBasisOptions bo;
  bo.damping_ratio = 0.01;
  const ModalBasis b = build_modal_basis(m, bo);
  ModalRunOptions o;
  o.sections_m = {L / 2};
  for (int train : {1, 5}) {
    const double D = hslm_a_parameters(train).coach_length_m;
    const auto axles = hslm_a_axles(train);
    for (int i : {1, 2}) {
      const double v_res = b.n0_hz * D / i;
      INFO("HSLM-A" << train << ", i = " << i << ", v_res = " << v_res);
      EnvelopeOptions eo;
      eo.trains = {{"t", axles}};
      for (double f = 0.9; f <= 1.1 + 1e-9; f += 0.0025) eo.speeds_m_per_s.push_back(f * v_res);
      eo.run = o;
      eo.n_threads = 2;
      const EnvelopeResult e = run_modal_envelope(b, eo);
      const EnvelopeValue& peak = e.sections[0].acceleration_ms2;
      CHECK(peak.speed_m_per_s == Approx(v_res).epsilon(0.01));
      // The resonance peak stands well clear of the ends of the ±10 % window.
      CHECK(peak.value > 2.0 * e.at(0, 0, 0).max_abs_acceleration_ms2);
      CHECK(peak.value > 2.0 * e.at(0, static_cast<int>(eo.speeds_m_per_s.size()) - 1, 0).max_abs_acceleration_ms2);
    }
  }
}

TEST_CASE("Quasi-static passage gives φ'dyn ≈ 0 and the sleeper spread lowers peaks", "[eurocode][modal]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  ModalBasisOptions bo;
  bo.damping_ratio = 0.02;
  const ModalBasis b = build_modal_basis(m, bo);
  EnvelopeOptions eo;
  eo.trains = {{"A1", hslm_a_axles(1)}};
  eo.speeds_m_per_s = {1.0};
  eo.run.sections_m = {L / 2};
  const EnvelopeResult e = run_modal_envelope(b, eo);
  CHECK(std::abs(e.sections[0].phi_dyn_displacement.value) < 5e-3);
  CHECK(std::abs(e.sections[0].phi_dyn_moment.value) < 5e-3);

  ModalRunOptions point, spread;
  point.sections_m = spread.sections_m = {L / 2};
  spread.distribution = LoadDistribution::sleeper_spread;
  const auto rp = run_modal_passage(b, hslm_a_axles(1), 90.0, point);
  const auto rs = run_modal_passage(b, hslm_a_axles(1), 90.0, spread);
  CHECK(rs.sections[0].max_abs_moment_Nm < rp.sections[0].max_abs_moment_Nm);
  CHECK(rs.sections[0].max_abs_displacement_m == Approx(rp.sections[0].max_abs_displacement_m).epsilon(0.01));
}

TEST_CASE("HSLM envelope is identical on 1 and 2 OpenMP threads", "[eurocode][modal][envelope]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  ModalBasisOptions bo;
  bo.damping_ratio = 0.01;
  const ModalBasis b = build_modal_basis(m, bo);
  EnvelopeOptions eo;
  eo.trains = hslm_a_envelope_trains();
  for (int k = 0; k < 30; ++k) eo.speeds_m_per_s.push_back(40.0 + 2.0 * k);
  eo.run.sections_m = deck_sections(m.bridge_input(), 4);
  eo.n_threads = 1;
  const EnvelopeResult e1 = run_modal_envelope(b, eo);
  eo.n_threads = 2;
  const EnvelopeResult e2 = run_modal_envelope(b, eo);
  CHECK(e2.n_threads == 2);
  REQUIRE(e1.cases.size() == e2.cases.size());
  for (std::size_t c = 0; c < e1.cases.size(); ++c)
    for (std::size_t s = 0; s < e1.cases[c].size(); ++s) {
      CHECK(e1.cases[c][s].max_abs_acceleration_ms2 == e2.cases[c][s].max_abs_acceleration_ms2);
      CHECK(e1.cases[c][s].max_abs_displacement_m == e2.cases[c][s].max_abs_displacement_m);
      CHECK(e1.cases[c][s].max_abs_moment_Nm == e2.cases[c][s].max_abs_moment_Nm);
    }
  for (std::size_t s = 0; s < e1.sections.size(); ++s) {
    CHECK(e1.sections[s].acceleration_ms2.value == e2.sections[s].acceleration_ms2.value);
    CHECK(e1.sections[s].acceleration_ms2.train == e2.sections[s].acceleration_ms2.train);
    CHECK(e1.sections[s].acceleration_ms2.speed_m_per_s == e2.sections[s].acceleration_ms2.speed_m_per_s);
    CHECK(e1.sections[s].phi_dyn_moment.value == e2.sections[s].phi_dyn_moment.value);
  }
}

// Aggregation builds a campaign's envelope from its stored cases (envelope_of_cases), never by solving
// them again: from the passages run one at a time it must be the envelope run_modal_envelope solves, bit
// for bit; a case without a result drops out of every reduction, and with none the checks say so.
TEST_CASE("The envelope of stored cases is the solved envelope, and a missing case drops out", "[eurocode][modal][envelope]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  ModalBasisOptions bo;
  bo.damping_ratio = 0.01;
  const ModalBasis b = build_modal_basis(m, bo);
  EnvelopeOptions eo;
  eo.trains = {{"A1", hslm_a_axles(1)}, {"A4", hslm_a_axles(4)}};
  for (int k = 0; k < 9; ++k) eo.speeds_m_per_s.push_back(60.0 + 5.0 * k);
  eo.run.sections_m = {5.0, 10.0};
  const EnvelopeResult solved = run_modal_envelope(b, eo);
  const std::size_t nv = eo.speeds_m_per_s.size(), n = 2 * nv;
  std::vector<std::vector<ModalSectionPeaks>> stored(n);
  for (std::size_t c = 0; c < n; ++c)
    stored[c] = run_modal_passage(b, eo.trains[c / nv].axles, eo.speeds_m_per_s[c % nv], eo.run).sections;
  const EnvelopeResult read = envelope_of_cases(b, eo, stored);
  REQUIRE(read.sections.size() == 2);
  for (std::size_t s = 0; s < 2; ++s) {
    CHECK(read.sections[s].acceleration_ms2.value == solved.sections[s].acceleration_ms2.value);
    CHECK(read.sections[s].acceleration_ms2.train == solved.sections[s].acceleration_ms2.train);
    CHECK(read.sections[s].displacement_m.value == solved.sections[s].displacement_m.value);
    CHECK(read.sections[s].moment_Nm.value == solved.sections[s].moment_Nm.value);
    CHECK(read.sections[s].phi_dyn_moment.value == solved.sections[s].phi_dyn_moment.value);
  }
  DesignCheckInput in;
  in.determinant_length_m = L;
  CHECK(to_json(design_checks(b, read, in)) == to_json(design_checks(b, solved, in)));

  // Without the governing case of section 0 the envelope is the next largest of the others.
  const EnvelopeValue& top = solved.sections[0].acceleration_ms2;
  int gc = -1;
  for (std::size_t c = 0; c < n; ++c)
    if (static_cast<int>(c / nv) == top.train && eo.speeds_m_per_s[c % nv] == top.speed_m_per_s) gc = static_cast<int>(c);
  REQUIRE(gc >= 0);
  std::vector<char> present(n, 1);
  present[static_cast<std::size_t>(gc)] = 0;
  const EnvelopeResult holed = envelope_of_cases(b, eo, stored, present);
  double next = 0.0;
  for (std::size_t c = 0; c < n; ++c)
    if (static_cast<int>(c) != gc) next = std::max(next, stored[c][0].max_abs_acceleration_ms2);
  CHECK(holed.sections[0].acceleration_ms2.value == next);
  CHECK(holed.sections[0].acceleration_ms2.value < top.value);
  CHECK(design_checks(b, holed, in).size() == 9);
  // The hole has no peaks to read (never zeros); its neighbours do.
  const int n_speeds = static_cast<int>(holed.speeds_m_per_s.size());
  CHECK_THROWS_WITH(holed.at(gc / n_speeds, gc % n_speeds, 0), Catch::Contains("a case without a result"));
  const int other = gc == 0 ? 1 : 0;
  CHECK(holed.at(other / n_speeds, other % n_speeds, 0).max_abs_acceleration_ms2 ==
        stored[static_cast<std::size_t>(other)][0].max_abs_acceleration_ms2);

  // No case with a result: the checks that need one are there, incomplete and without a value.
  const auto none = design_checks(b, envelope_of_cases(b, eo, stored, std::vector<char>(n, 0)), in);
  REQUIRE(none.size() == 9);
  for (int k = 0; k < 3; ++k) {
    INFO(none[k].id);
    CHECK(none[k].status == CheckStatus::incomplete);
    CHECK_FALSE(none[k].has_value);
  }
  CHECK(none[1].id == "dynamic_factor_eq_6_15_displacement");
  CHECK(none[3].id == "vertical_deflection");  // LM71 alone: checked whatever the cases
  CHECK(none[3].has_value);
  CHECK_THROWS_AS(envelope_of_cases(b, eo, std::vector<std::vector<ModalSectionPeaks>>(n - 1)), std::invalid_argument);
}

TEST_CASE("Design checks from an HSLM envelope give every verdict with its governing case", "[eurocode][checks]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  ModalBasisOptions bo;
  bo.damping_ratio = 0.01;
  const ModalBasis b = build_modal_basis(m, bo);
  EnvelopeOptions eo;
  eo.trains = hslm_a_envelope_trains();
  for (int k = 0; k < 13; ++k) eo.speeds_m_per_s.push_back(40.0 + 5.0 * k);
  eo.run.sections_m = {5.0, 10.0};
  const EnvelopeResult e = run_modal_envelope(b, eo);
  DesignCheckInput in;
  in.determinant_length_m = L;
  const auto v = design_checks(b, e, in);
  REQUIRE(v.size() == 9);
  CHECK(v[0].id == "deck_acceleration");
  CHECK(v[0].value == std::max(e.sections[0].acceleration_ms2.value, e.sections[1].acceleration_ms2.value));
  CHECK(v[0].status == CheckStatus::fail);  // this light 20 m bridge resonates under HSLM-A at 90 m/s
  REQUIRE(v[0].governing);
  // The governing case is a resonance v = n0·D of the governing train, to within the 5 m/s speed step.
  const int gt = e.sections[0].acceleration_ms2.value >= e.sections[1].acceleration_ms2.value
                     ? e.sections[0].acceleration_ms2.train
                     : e.sections[1].acceleration_ms2.train;
  CHECK(v[0].governing->train == e.train_names[gt]);
  CHECK(std::abs(v[0].governing->speed_m_per_s - b.n0_hz * hslm_a_parameters(gt + 1).coach_length_m) <= 2.5);
  CHECK(v[1].id == "dynamic_factor_eq_6_15_displacement");
  CHECK(v[2].id == "dynamic_factor_eq_6_15_moment");
  CHECK(v[3].id == "vertical_deflection");
  // Φ₂(20 m) = 1.44/(4.472136 − 0.2) + 0.82 = 1.157068, applied to the LM71 static deflection.
  const auto lm = lm71_static_peaks(b, {10.0});
  CHECK(v[3].value == Approx(1.157068 * lm[0].max_abs_displacement_m).epsilon(1e-6));
  CHECK(v[3].limit == Approx(L / 600));
  CHECK(v[4].id == "end_rotation_abutment");
  CHECK(v[5].value == Approx(v[4].value).epsilon(1e-3));  // symmetric bridge
  CHECK(v[8].status == CheckStatus::not_checkable_in_planar_model);
  const auto j = to_json(v);
  CHECK(j.size() == 9);
  CHECK(j[0]["governing"]["train"].get<std::string>().rfind("HSLM-A", 0) == 0);
  // Direct fastening: the end rotation's default limit is a ballasted-track rule, so it is not checked
  // unless the campaign gives the authority's limit (then compared as given).
  in.track = TrackForm::direct_fastening;
  auto df = lm71_checks(b, {10.0}, in);
  REQUIRE(df.size() == 3);
  CHECK(df[0].status == v[3].status);  // L/600 holds for any track
  for (int k = 1; k < 3; ++k) {
    CHECK(df[static_cast<std::size_t>(k)].id == "end_rotation_abutment");
    CHECK(df[static_cast<std::size_t>(k)].status == CheckStatus::not_checked);
    CHECK(df[static_cast<std::size_t>(k)].value == Approx(v[static_cast<std::size_t>(3 + k)].value));
  }
  in.limits.end_rotation_abutment_rad = {0.5 * v[4].value, "test: an authority's value", false, true};
  df = lm71_checks(b, {10.0}, in);
  CHECK(df[1].status == CheckStatus::fail);
}

TEST_CASE("The docs/eurocode.md example runs end to end", "[eurocode][checks]") {
  const BridgeInput br = bridge();  // docs/eurocode.md calls it `bridge`
  // --- as in docs/eurocode.md ---
  const StructureModel bare = StructureModel::build(br, std::nullopt);  // docs: `bridge`
  const DesignDamping z = design_damping(BridgeType::prestressed_concrete, 20.0, AnalysisKind::moving_force);
  ModalBasisOptions bo;
  bo.damping_ratio = z.total_ratio;                      // Table 6.6 + Δζ, moving forces
  const ModalBasis basis = build_modal_basis(bare, bo);  // modes up to max(30 Hz, 1.5 n0, n3)
  SpeedRangeOptions so;
  so.max_line_speed_m_per_s = 300 / 3.6;
  so.frequencies_hz = {basis.n0_hz};
  so.wavelengths_m = hslm_a_wavelengths_m();
  EnvelopeOptions eo;
  eo.trains = hslm_a_envelope_trains();
  eo.speeds_m_per_s = design_speed_range(so).speeds_m_per_s;
  eo.run.sections_m = deck_sections(br, 8);
  const EnvelopeResult env = run_modal_envelope(basis, eo);
  DesignCheckInput ci;
  ci.determinant_length_m = 20.0;
  const nlohmann::json verdicts = to_json(design_checks(basis, env, ci));
  // ---
  CHECK(z.total_ratio == Approx(0.010 + 0.00296).epsilon(0.01));  // 1.0 % + Δζ(20 m) = 0.296 % (fact sheet §2.5)
  CHECK(eo.speeds_m_per_s.size() > 44);                           // 5 km/h steps from 144 to 360 km/h, plus refinements
  CHECK(verdicts.size() == 9);
  CHECK(verdicts[0]["id"] == "deck_acceleration");
  const nlohmann::json ej = to_json(env);
  CHECK(ej["sections"].size() == 7);
  CHECK(ej["sections"][3]["max_abs_acceleration_ms2"]["value"].get<double>() == env.sections[3].acceleration_ms2.value);
}

TEST_CASE("Modal solver rejects bad input with std::invalid_argument", "[eurocode][modal]") {
  const StructureModel m = StructureModel::build(bridge(), std::nullopt);
  const ModalBasis b = build_modal_basis(m, {});
  ModalRunOptions o;
  CHECK_THROWS_AS(run_modal_passage(b, {{0.0, 1e5}}, 50.0, o), std::invalid_argument);  // no section
  o.sections_m = {25.0};
  CHECK_THROWS_AS(run_modal_passage(b, {{0.0, 1e5}}, 50.0, o), std::invalid_argument);  // off the bridge
  o.sections_m = {10.0};
  CHECK_THROWS_AS(run_modal_passage(b, {{0.0, 1e5}}, 0.0, o), std::invalid_argument);    // speed
  CHECK_THROWS_AS(run_modal_passage(b, {{0.0, -1e5}}, 50.0, o), std::invalid_argument);  // load sign
  CHECK_THROWS_AS(run_modal_passage(b, {}, 50.0, o), std::invalid_argument);
  ModalBasisOptions bad;
  bad.damping_ratio = 1.0;
  CHECK_THROWS_AS(build_modal_basis(m, bad), std::invalid_argument);
  EnvelopeOptions eo;
  eo.run.sections_m = {10.0};
  CHECK_THROWS_AS(run_modal_envelope(b, eo), std::invalid_argument);  // no trains, no speeds
}

TEST_CASE("FE deck acceleration band-limited at f_cut is not below the modal truncation at f_cut (36 m, n3 at the cut-off)",
          "[eurocode][modal][filter]") {
  // Issue 38: the 36 m seed deck, bare (n3 = 36.3 Hz = f_cut), Rayleigh at modes 1 and 3, 0.3 m elements,
  // dt 0.25 ms. With the pass band ending at f_cut, HSLM-A6 at 360 km/h read 1.078 m/s² against the modal
  // truncation's 1.114 (−3.2 %): the band limit cut into the train's harmonics that drive mode 3. EN 1990
  // A2.4.4.2.1(4)P keeps the modes up to f_cut whole; the FE, with every mode, may read a little more.
  constexpr double L36 = 36.0, EI36 = 1.722e11, mu36 = 15575.0, zeta = 0.005, dt = 2.5e-4;
  BridgeInput b;
  b.spans_m = {L36};
  b.EI_Nm2 = {EI36};
  b.mass_kg_per_m = {mu36};
  b.damping_ratio = zeta;
  b.rayleigh_mode_i = 1;
  b.rayleigh_mode_j = 3;
  b.element_m = 0.3;
  const StructureModel m = StructureModel::build(b, std::nullopt);
  ModalBasisOptions bo;
  bo.damping_ratio = zeta;
  const ModalBasis basis = build_modal_basis(m, bo);
  REQUIRE(basis.n_modes() == 3);
  const double f_cut = acceleration_cutoff_hz(basis.n0_hz, basis.n3_hz);
  CHECK(f_cut == Approx(basis.n3_hz));
  struct Run {
    int train;
    double kmh;
  };
  // The issue's case, and the resonances of HSLM-A2, A4 and A10 on this deck.
  for (const Run run : {Run{6, 360.0}, Run{2, 300.0}, Run{4, 300.0}, Run{10, 390.0}}) {
    INFO("HSLM-A" << run.train << " at " << run.kmh << " km/h");
    PassageInput in;
    in.bridge = b;
    in.axles = hslm_a_axles(run.train);
    in.speed_m_per_s = run.kmh / 3.6;
    in.solver.dt_s = dt;
    in.solver.free_vibration_s = 0.5;
    in.outputs.sections_m = {L36 / 2};
    const PassageResult fe = run_moving_force_passage(m, in, true);
    ModalRunOptions mo;
    mo.sections_m = {L36 / 2};
    mo.dt_s = dt;
    mo.free_vibration_s = 0.5;
    const double a_modal = run_modal_passage(basis, in.axles, in.speed_m_per_s, mo).sections[0].max_abs_acceleration_ms2;
    const double a_fe = filtered_peak(fe.history, "a_ms2@x=18", f_cut, true);
    CHECK(a_fe >= 0.99 * a_modal);
    CHECK(a_fe <= 1.03 * a_modal);
  }
}

TEST_CASE("The automatic FE step converges the band-limited deck acceleration to 1 % on rigid and elastic supports",
          "[eurocode][filter][dt]") {
  // Issue 38 (docs/engine.md, "Time step"): dt = 1/(120 f_cut) (engine/model_checks.hpp fe_step_s) against a
  // 960-step reference, textbook Newmark (β ¼, γ ½, the FE default), the campaign's band limit from rest.
  // The former default 1 ms (33 steps at 30 Hz) read the 20 m deck on 1e9 N/m bearings 7.7 % low.
  const SolverSettings textbook;
  REQUIRE(textbook.newmark_beta == 0.25);
  REQUIRE(textbook.newmark_gamma == 0.5);
  auto span = [](double L, double n0, double m, double zeta, double kv, double el) {
    BridgeInput b;
    b.spans_m = {L};
    b.mass_kg_per_m = {m};
    b.EI_Nm2 = {m * std::pow(n0 * 2 * L * L / M_PI, 2)};
    b.damping_ratio = zeta;
    b.element_m = el;
    if (kv > 0)
      b.supports = {{0.0, SupportStiffness::elastic(kv), SupportStiffness::free()},
                    {L, SupportStiffness::elastic(kv), SupportStiffness::free()}};
    return b;
  };
  struct Case {
    BridgeInput bridge;
    int train;
    double kmh;
    double old_default_error;  // |error| of dt = 1 ms at least this (0: not checked)
  };
  const std::vector<Case> cases = {{span(36, 4.03, 15575, 0.005, 0, 0.3), 1, 250.0, 0.0},
                                   {span(20, 5.0, 15000, 0.01, 1e9, 0.25), 4, 300.0, 0.05},
                                   {span(20, 5.0, 15000, 0.01, 3.5e9, 0.25), 1, 200.0, 0.0}};
  for (const Case& c : cases) {
    const StructureModel m = StructureModel::build(c.bridge, std::nullopt);
    const double f_cut = bare_deck_cutoff_hz(c.bridge);
    INFO("span " << c.bridge.spans_m[0] << " m, f_cut " << f_cut << " Hz, HSLM-A" << c.train << " at " << c.kmh << " km/h");
    auto peak = [&](double dt) {
      PassageInput in;
      in.bridge = c.bridge;
      in.axles = hslm_a_axles(c.train);
      in.speed_m_per_s = c.kmh / 3.6;
      in.solver = textbook;
      in.solver.dt_s = dt;
      BandLimit bl;
      bl.cutoff_hz = f_cut;
      bl.sample_rate_hz = 1 / dt;
      in.solver.free_vibration_s = std::max(1.0 / 4.0, band_limit_half_length_s(bl));
      const double L = c.bridge.spans_m[0];
      in.outputs.sections_m = {L / 2, L / 4, 0.875 * L};
      const PassageResult fe = run_moving_force_passage(m, in, true);
      double a = 0;
      for (const auto& col : fe.history.columns)
        if (col.rfind("a_ms2@", 0) == 0) a = std::max(a, filtered_peak(fe.history, col, f_cut, true));
      return a;
    };
    const double ref = peak(1.0 / (960 * f_cut));
    CHECK(std::abs(peak(fe_step_s(f_cut)) / ref - 1) <= 0.01);
    if (c.old_default_error > 0) CHECK(std::abs(peak(1e-3) / ref - 1) >= c.old_default_error);
  }
}

namespace {
bool same_peaks(const ModalPassageResult& a, const ModalPassageResult& b) {
  if (a.steps != b.steps || a.sections.size() != b.sections.size() || a.supports.size() != b.supports.size()) return false;
  for (std::size_t s = 0; s < a.sections.size(); ++s) {
    const ModalSectionPeaks &x = a.sections[s], &y = b.sections[s];
    if (x.max_abs_displacement_m != y.max_abs_displacement_m || x.min_displacement_m != y.min_displacement_m ||
        x.max_abs_acceleration_ms2 != y.max_abs_acceleration_ms2 || x.max_abs_moment_Nm != y.max_abs_moment_Nm ||
        x.max_moment_Nm != y.max_moment_Nm || x.min_moment_Nm != y.min_moment_Nm || x.max_abs_shear_N != y.max_abs_shear_N)
      return false;
  }
  for (std::size_t k = 0; k < a.supports.size(); ++k)
    if (a.supports[k].max_reaction_N != b.supports[k].max_reaction_N ||
        a.supports[k].min_reaction_N != b.supports[k].min_reaction_N)
      return false;
  return a.history.acceleration_ms2 == b.history.acceleration_ms2 && a.history.moment_Nm == b.history.moment_Nm;
}
}  // namespace

TEST_CASE("A modal passage plan is shared: passages after others and on other threads give each passage's bits",
          "[eurocode][modal]") {
  // Issue 41: a campaign's modal group builds its ModalPassagePlan once and runs every case through it on
  // every thread. Nothing of one passage may carry into the next.
  const StructureModel m = StructureModel::build(bridge(0.01), std::nullopt);
  const ModalBasis basis = build_modal_basis(m, ModalBasisOptions{});
  ModalRunOptions o;
  o.sections_m = {5.0, 10.0, 15.0};
  o.shear = o.reactions = true;
  o.free_vibration_s = 0.2;
  const ModalPassagePlan plan(basis, o);
  const auto trains = hslm_a_envelope_trains();
  const std::vector<double> speeds = {160 / 3.6, 250 / 3.6, 330 / 3.6};
  std::vector<ModalPassageResult> alone;  // each passage on a plan of its own, with its history
  for (const auto& t : trains)
    for (double v : speeds) {
      ModalRunOptions h = o;
      h.keep_history = true;
      alone.push_back(run_modal_passage(basis, t.axles, v, h));
    }
  std::vector<ModalPassageResult> shared(alone.size());
  const int n = static_cast<int>(alone.size());
  auto run_every_other = [&](int first) {  // the other way round, two threads, one plan
    for (int i = n - 1 - first; i >= 0; i -= 2) {
      const auto k = static_cast<std::size_t>(i);
      shared[k] = plan.run(trains[k / speeds.size()].axles, speeds[k % speeds.size()], true);
    }
  };
  std::thread other(run_every_other, 1);
  run_every_other(0);
  other.join();
  for (int i = 0; i < n; ++i) {
    INFO("passage " << i);
    CHECK(same_peaks(shared[static_cast<std::size_t>(i)], alone[static_cast<std::size_t>(i)]));
  }
  // Without a history the peaks are the same too.
  const ModalPassageResult quiet = plan.run(trains[3].axles, speeds[1], false);
  CHECK(quiet.history.acceleration_ms2.empty());
  ModalPassageResult with = alone[3 * speeds.size() + 1];
  with.history = {};
  CHECK(same_peaks(quiet, with));
}
