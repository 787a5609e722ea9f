// Moving forces on a simply supported beam (FE Newmark solver, engine/passage.hpp) against Frýba's modal
// series: one force over the whole range of the speed parameter, the free vibration it leaves (zero at the
// cancellation speeds), and a train of equal forces at the resonant and cancellation speeds.
#include <algorithm>
#include <cmath>

#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "verification/groups.hpp"
#include "verification/reference.hpp"

namespace viaduct::verification {
namespace {

// The beam of tests/engine/test_moving_force.cpp: 20 m, EI 8e10 N·m², 14 t/m (f₁ = 9.39 Hz), 200 kN.
struct Beam {
  double L = 20.0, EI = 8e10, mu = 14000.0, P = 2e5;
  double f1() const { return M_PI / (2 * L * L) * std::sqrt(EI / mu); }
  double static_midspan() const { return P * L * L * L / (48 * EI); }
};

struct MidspanHistory {
  std::vector<double> t, w;
};

MidspanHistory fe_midspan(const Beam& b, const std::vector<Axle>& axles, double v, double dt, double element_m, double free_s) {
  PassageInput in;
  in.bridge.spans_m = {b.L};
  in.bridge.EI_Nm2 = {b.EI};
  in.bridge.mass_kg_per_m = {b.mu};
  in.bridge.element_m = element_m;
  in.axles = axles;
  in.speed_m_per_s = v;
  in.solver.dt_s = dt;
  in.solver.free_vibration_s = free_s;
  in.outputs.sections_m = {b.L / 2};
  const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
  const PassageResult r = run_moving_force_passage(m, in, true);
  const auto& h = r.history;
  const std::size_t nc = h.columns.size();
  std::size_t iw = 1;
  for (std::size_t c = 0; c < nc; ++c)
    if (h.columns[c].rfind("w_m@", 0) == 0) iw = c;
  MidspanHistory out;
  for (std::size_t row = 0; row < h.n_rows(); ++row)
    out.t.push_back(h.values[row * nc]), out.w.push_back(h.values[row * nc + iw]);
  return out;
}

// Frýba's series for a train of forces by superposition (the beam is linear).
double series_train(const Beam& b, const std::vector<Axle>& axles, double v, double t) {
  double w = 0.0;
  for (const Axle& a : axles) {
    const double t0 = a.offset_m / v;
    if (t > t0) w += reference::fryba_midspan_m(t - t0, a.load_N, v, b.L, b.EI, b.mu, 0.0, 0.0, 99);
  }
  return w;
}

CaseResult fryba_daf() {
  CaseResult r;
  r.purpose =
      "One constant force crossing a simply supported beam (undamped): the dynamic amplification of the "
      "mid-span deflection over its static value PL³/48EI, against the speed parameter α = v/(2f₁L), the "
      "whole curve, with its maximum near α ≈ 0.6.";
  r.reference =
      "Frýba's modal series (50 symmetric modes, each in closed form), evaluated at the FE solver's time "
      "samples while the force is on the beam; the maximum of the curve.";
  r.source = "Frýba L. (1999), Vibration of Solids and Structures under Moving Loads, 3rd ed., §1.3 and Fig. 1.3";
  const Beam b;
  Plot p{"Dynamic amplification of the mid-span deflection, one force", "speed parameter α = v/(2 f₁ L)",
         "max |w(L/2)| / (PL³/48EI)"};
  Curve fe{"FE Newmark (engine)", false, true}, ref{"Frýba series", true};
  double worst = 0.0, fe_best = 0.0, fe_best_alpha = 0.0;
  for (int k = 1; k <= 24; ++k) {
    // α = 1 (the passage frequency πv/L equal to ω₁) is a removable singularity of the closed form: step off it.
    const double alpha = k == 20 ? 1.001 : 0.05 * k;
    const double v = alpha * 2 * b.f1() * b.L;
    const MidspanHistory h = fe_midspan(b, {{0.0, b.P}}, v, 1.0 / (b.f1() * 1000), b.L / 40, 0.0);
    double fe_peak = 0.0, ref_peak = 0.0;
    for (std::size_t i = 0; i < h.t.size(); ++i) {
      fe_peak = std::max(fe_peak, std::abs(h.w[i]));
      ref_peak = std::max(ref_peak, std::abs(reference::fryba_midspan_m(h.t[i], b.P, v, b.L, b.EI, b.mu, 0, 0, 99)));
    }
    fe.x.push_back(alpha), fe.y.push_back(fe_peak / b.static_midspan());
    ref.x.push_back(alpha), ref.y.push_back(ref_peak / b.static_midspan());
    worst = std::max(worst, std::abs(fe_peak - ref_peak) / ref_peak);
    if (fe_peak > fe_best) fe_best = fe_peak, fe_best_alpha = alpha;
  }
  // The series' maximum located on a fine grid of α (series only: cheap).
  double ref_best = 0.0, ref_best_alpha = 0.0;
  for (double alpha = 0.40; alpha <= 0.801; alpha += 0.005) {
    const double v = alpha * 2 * b.f1() * b.L, T = b.L / v;
    double peak = 0.0;
    for (int i = 0; i <= 2000; ++i)
      peak = std::max(peak, std::abs(reference::fryba_midspan_m(T * i / 2000, b.P, v, b.L, b.EI, b.mu, 0, 0, 99)));
    if (peak > ref_best) ref_best = peak, ref_best_alpha = alpha;
  }
  add_check(r, "max relative error of the curve, 24 speeds α = 0.05 … 1.2", worst, 0.0, 0.01, Criterion::absolute);
  add_check(r, "α at the maximum, FE (0.05 grid) vs series (0.005 grid)", fe_best_alpha, ref_best_alpha, 0.05,
            Criterion::absolute);
  add_check(r, "α at the maximum of the series vs Frýba's ≈ 0.6", ref_best_alpha, 0.6, 0.1, Criterion::absolute);
  add_check(r, "maximum amplification, FE vs series", fe_best / b.static_midspan(), ref_best / b.static_midspan(), 0.01);
  p.curves = {fe, ref};
  p.vlines = {ref_best_alpha};
  r.plots.push_back(p);
  r.note =
      "Undamped beam, 40 Hermite elements, dt = T₁/1000. The amplification is taken while the force is on the beam, "
      "as in Frýba's figure.";
  return r;
}

CaseResult cancellation() {
  CaseResult r;
  r.purpose =
      "The free vibration a single force leaves behind on a simply supported beam vanishes at the cancellation "
      "speeds α = 1/(2i − 1), i = 2, 3, … (α = v/(2f₁L)): the basis of the cancellation of resonance by the "
      "coach length.";
  r.reference =
      "Frýba's series continued into free vibration after the force leaves (all modes); first-mode closed form "
      "A₁ = (2P/μL)·2Ω|cos(ω₁L/2v)| / (ω₁|ω₁² − Ω²|), Ω = πv/L, zero at α = 1/3, 1/5, 1/7.";
  r.source = "Frýba (1999) §1.3 closed-form modal solution, continued as free vibration (derived here)";
  const Beam b;
  const double dt = 1.0 / (b.f1() * 400);
  Plot p{"Free-vibration amplitude at mid-span after one force", "speed parameter α = v/(2 f₁ L)",
         "max |w(L/2)| after exit / (PL³/48EI)"};
  Curve fe{"FE Newmark (engine)", false, true}, ref{"Frýba series, free vibration", true},
      one{"first mode, closed form A₁", true};
  double worst = 0.0;
  auto residual = [&](double alpha, double* series_out) {
    const double v = alpha * 2 * b.f1() * b.L, T = b.L / v;
    const MidspanHistory h = fe_midspan(b, {{0.0, b.P}}, v, dt, 0.5, 2.0 / b.f1());
    double fe_amp = 0.0, ref_amp = 0.0;
    for (std::size_t i = 0; i < h.t.size(); ++i) {
      if (h.t[i] <= T) continue;
      fe_amp = std::max(fe_amp, std::abs(h.w[i]));
      ref_amp = std::max(ref_amp, std::abs(reference::fryba_midspan_m(h.t[i], b.P, v, b.L, b.EI, b.mu, 0, 0, 99)));
    }
    if (series_out) *series_out = ref_amp;
    return fe_amp;
  };
  std::vector<double> alphas = {1.0 / 7, 1.0 / 5, 1.0 / 3};  // the cancellation speeds themselves, and a grid
  for (int k = 0; k <= 40; ++k) alphas.push_back(0.1 + 0.02 * k);
  std::sort(alphas.begin(), alphas.end());
  for (double alpha : alphas) {
    double ref_amp = 0.0;
    const double fe_amp = residual(alpha, &ref_amp);
    const double v = alpha * 2 * b.f1() * b.L;
    fe.x.push_back(alpha), fe.y.push_back(fe_amp / b.static_midspan());
    ref.x.push_back(alpha), ref.y.push_back(ref_amp / b.static_midspan());
    one.x.push_back(alpha),
        one.y.push_back(reference::single_force_residual_amplitude_m(b.P, v, b.L, b.EI, b.mu) / b.static_midspan());
    worst = std::max(worst, std::abs(fe_amp - ref_amp) / b.static_midspan());
  }
  add_check(r, "max |FE − series| / w_static over α = 0.1 … 0.9", worst, 0.0, 0.01, Criterion::absolute);
  for (int i : {2, 3}) {
    const double alpha = 1.0 / (2 * i - 1);
    add_check(r, "residual / w_static at the cancellation speed α = 1/" + std::to_string(2 * i - 1),
              residual(alpha, nullptr) / b.static_midspan(), 0.0, 0.005, Criterion::absolute);
  }
  p.curves = {fe, ref, one};
  p.vlines = {1.0 / 3, 1.0 / 5, 1.0 / 7};
  r.plots.push_back(p);
  return r;
}

CaseResult train_resonance() {
  CaseResult r;
  r.purpose =
      "Ten equal forces at spacing d on a simply supported beam (undamped): the free vibration builds up N-fold "
      "at the resonant speeds v = n₀·d/i and vanishes where a resonant speed is also a cancellation speed "
      "(d = 2L/3: v = n₀d is α = 1/3).";
  r.reference =
      "Superposition of Frýba's series for each force (all modes, closed form); the build-up N·A₁ of the "
      "first-mode closed form.";
  r.source = "Frýba (1999) §1.3 closed-form modal solution; resonance v = n₀·d/i as in EN 1991-2 §6.4.6.2 [M]";
  const Beam b;
  const double n0 = b.f1(), dt = 1.0 / (n0 * 200);
  const int N = 10;
  auto train = [&](double d) {
    std::vector<Axle> a;
    for (int k = 0; k < N; ++k) a.push_back({k * d, b.P});
    return a;
  };
  auto amplitudes = [&](double d, double v, MidspanHistory* keep) {
    const auto axles = train(d);
    const MidspanHistory h = fe_midspan(b, axles, v, dt, 0.5, 2.0 / n0);
    const double t_exit = (b.L + (N - 1) * d) / v;
    double fe_amp = 0.0, ref_amp = 0.0;
    for (std::size_t i = 0; i < h.t.size(); ++i) {
      if (h.t[i] <= t_exit) continue;
      fe_amp = std::max(fe_amp, std::abs(h.w[i]));
      ref_amp = std::max(ref_amp, std::abs(series_train(b, axles, v, h.t[i])));
    }
    if (keep) *keep = h;
    return std::pair{fe_amp, ref_amp};
  };
  const double d = 18.0;
  Plot sweep{"Free vibration after 10 forces at d = 18 m against speed", "v / (n₀·d)", "max |w(L/2)| after exit / (PL³/48EI)"};
  Curve fe{"FE Newmark (engine)", false, false}, ref{"Frýba series, superposed", true};
  for (int k = 0; k <= 45; ++k) {
    const double ratio = 0.25 + 0.02 * k;
    const auto [a_fe, a_ref] = amplitudes(d, ratio * n0 * d, nullptr);
    fe.x.push_back(ratio), fe.y.push_back(a_fe / b.static_midspan());
    ref.x.push_back(ratio), ref.y.push_back(a_ref / b.static_midspan());
  }
  sweep.curves = {fe, ref};
  sweep.vlines = {1.0 / 3, 0.5, 1.0};
  for (int i : {1, 2}) {
    const double v = n0 * d / i;
    MidspanHistory h;
    const auto [a_fe, a_ref] = amplitudes(d, v, i == 1 ? &h : nullptr);
    add_check(r, "amplitude after 10 forces at v = n₀d/" + std::to_string(i) + " [mm], FE vs series", 1e3 * a_fe, 1e3 * a_ref,
              0.02);
    add_check(r, "amplitude after 10 forces at v = n₀d/" + std::to_string(i) + " [mm], FE vs N·A₁ (first mode)", 1e3 * a_fe,
              1e3 * N * reference::single_force_residual_amplitude_m(b.P, v, b.L, b.EI, b.mu), 0.03);
    if (i == 1) {
      Plot hist{"Mid-span deflection, 10 forces at d = 18 m, v = n₀·d (resonance)", "t [s]", "w(L/2) [mm]"};
      Curve c1{"FE Newmark (engine)"}, c2{"Frýba series, superposed", true};
      for (std::size_t k = 0; k < h.t.size(); k += 4) {
        c1.x.push_back(h.t[k]), c1.y.push_back(1e3 * h.w[k]);
        c2.x.push_back(h.t[k]), c2.y.push_back(1e3 * series_train(b, train(d), v, h.t[k]));
      }
      hist.curves = {c1, c2};
      r.plots.push_back(hist);
    }
  }
  const double d_c = 2 * b.L / 3;
  const auto [c_fe, c_ref] = amplitudes(d_c, n0 * d_c, nullptr);
  add_check(r, "amplitude after 10 forces, d = 2L/3 at v = n₀d (cancellation) / w_static", c_fe / b.static_midspan(), 0.0, 0.02,
            Criterion::absolute);
  (void)c_ref;
  r.plots.push_back(sweep);
  return r;
}

}  // namespace

std::vector<VerificationCase> moving_force_cases() {
  return {
      {"moving_force.fryba_daf", "One moving force: dynamic amplification against α", "Moving forces", false, fryba_daf},
      {"moving_force.cancellation", "One moving force: free vibration and cancellation speeds", "Moving forces", false,
       cancellation},
      {"moving_force.train_resonance", "Regularly spaced forces: resonance and cancellation", "Moving forces", false,
       train_resonance},
  };
}

}  // namespace viaduct::verification
