// Torsion (issue 40): a deck with a twist DOF (Saint-Venant, linear elements, fork supports) and an
// eccentric track against independent references written here: the torsional frequencies of a uniform
// simply supported deck against (k/2L)·√(GJ/I_p) over a mesh refinement, an eccentric moving force against
// the modal series of bending and torsional modes (the response under the loaded track w + e·θ), and the
// twist over 3 m under an eccentric LM71 against a hand calculation (ported from
// tests/engine/test_torsion.cpp, where the same references guard the code).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>

#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "eurocode/filter.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/trains.hpp"
#include "verification/groups.hpp"

namespace viaduct::verification {
namespace {

constexpr const char* group = "Torsion";
// A 20 m simply supported box-girder deck, one track at e = 2.35 m (half a 4.7 m track spacing).
constexpr double L = 20.0, EI = 8e10, mu = 14000.0, GJ = 6e10, Ip = 1.2e5, e = 2.35;

BridgeInput deck(double element_m, double zeta = 0.0) {
  BridgeInput b;
  b.spans_m = {L};
  b.EI_Nm2 = {EI};
  b.mass_kg_per_m = {mu};
  b.damping_ratio = zeta;
  b.element_m = element_m;
  b.GJ_Nm2 = {GJ};
  b.torsional_inertia_kgm2_per_m = {Ip};
  b.track_eccentricity_m = {e};
  return b;
}

double torsion_hz(int k) { return k / (2 * L) * std::sqrt(GJ / Ip); }

// One mode q̈ + 2ζωq̇ + ω²q = F sin(Wt) from rest while the force is on the deck (t ≤ T), free damped
// vibration from its state at T after: (q, q̇, q̈) in closed form.
struct ModeState {
  double q, dq, ddq;
};
ModeState forced_mode(double t, double F, double W, double w, double z) {
  const double D = std::pow(w * w - W * W, 2) + std::pow(2 * z * w * W, 2);
  const double a = F * (w * w - W * W) / D, b = -F * 2 * z * w * W / D;
  const double wd = w * std::sqrt(1 - z * z);
  const double A = -b, B = (z * w * A - a * W) / wd;
  const double ex = std::exp(-z * w * t), c = std::cos(wd * t), s = std::sin(wd * t);
  const double q = a * std::sin(W * t) + b * std::cos(W * t) + ex * (A * c + B * s);
  const double dq =
      a * W * std::cos(W * t) - b * W * std::sin(W * t) + ex * ((-z * w * A + wd * B) * c + (-z * w * B - wd * A) * s);
  return {q, dq, F * std::sin(W * t) - 2 * z * w * dq - w * w * q};
}
ModeState mode_at(double t, double T, double F, double W, double w, double z) {
  if (t <= T) return forced_mode(t, F, W, w, z);
  const ModeState s = forced_mode(T, F, W, w, z);
  const double wd = w * std::sqrt(1 - z * z), tau = t - T, ex = std::exp(-z * w * tau);
  const double A = s.q, B = (s.dq + z * w * s.q) / wd, c = std::cos(wd * tau), sn = std::sin(wd * tau);
  const double q = ex * (A * c + B * sn), dq = ex * ((-z * w * A + wd * B) * c + (-z * w * B - wd * A) * sn);
  return {q, dq, -2 * z * w * dq - w * w * q};
}

// w + e·θ at x and its acceleration as a force P crosses the deck on the track at e (then free
// vibration): bending modes driven by (2P/μL) sin(nπvt/L), torsional ones by (2Pe/I_pL) sin(kπvt/L), each
// damped by α/2ω + βω/2 (the over-damped high modes left out: their share of w is below 1e-4).
std::pair<double, double> series_under_track(double t, double x, double P, double v, double alpha_r, double beta_r) {
  double w = 0.0, a = 0.0;
  const double T = L / v;
  for (int n = 1; n <= 199; ++n) {
    const double shape = std::sin(n * M_PI * x / L), W = n * M_PI * v / L;
    const double wb = std::pow(n * M_PI / L, 2) * std::sqrt(EI / mu), wt = n * M_PI / L * std::sqrt(GJ / Ip);
    const double zb = alpha_r / (2 * wb) + beta_r * wb / 2, zt = alpha_r / (2 * wt) + beta_r * wt / 2;
    if (zb < 0.99) {
      const ModeState m = mode_at(t, T, 2 * P / (mu * L), W, wb, zb);
      w -= m.q * shape, a -= m.ddq * shape;
    }
    if (zt < 0.99) {
      const ModeState m = mode_at(t, T, 2 * P * e / (Ip * L), W, wt, zt);
      w -= e * m.q * shape, a -= e * m.ddq * shape;
    }
  }
  return {w, a};
}

CaseResult torsional_frequencies() {
  CaseResult r;
  r.purpose =
      "A uniform simply supported 20 m deck with Saint-Venant torsion (GJ = 6·10¹⁰ N·m², I_p = 1.2·10⁵ kg·m²/m, "
      "fork supports): its first three torsional frequencies converge to the closed form as the twist elements "
      "are halved (linear elements, consistent mass: from above, as h²).";
  r.reference = "f_k = (k / 2L)·√(GJ / I_p), k = 1, 2, 3 (the string's sine modes); the bending ones nπ/(2L²)·√(EI/μ).";
  r.source =
      "Saint-Venant torsion GJ·θ'' = I_p·θ̈ with θ(0) = θ(L) = 0: the wave equation's sine modes (the torsional "
      "vibration of shafts in any vibration textbook, e.g. Timoshenko, Young and Weaver, Vibration Problems in Engineering)";
  Plot p{"Torsional frequencies against the element length", "element h [m]", "f_h / f_exact − 1 [%]"};
  p.xscale = "log";
  std::vector<Curve> curves{Curve{"k = 1", false, true}, Curve{"k = 2", false, true}, Curve{"k = 3", false, true}};
  for (double h : {2.0, 1.0, 0.5, 0.25}) {
    const StructureModel m = StructureModel::build(deck(h), std::nullopt);
    const ModalResult modes = compute_modes(m.stiffness(), m.mass(), 8);
    std::vector<double> torsional;
    for (int k = 0; k < 8; ++k) {
      const Eigen::VectorXd phi = modes.shapes.col(k);
      if (phi.dot(m.deck_twist_mass() * phi) > 0.5) torsional.push_back(modes.frequencies_hz[k]);
    }
    if (torsional.size() < 3) throw std::runtime_error("fewer than three torsional modes among the lowest eight");
    for (int k = 1; k <= 3; ++k) {
      curves[k - 1].x.push_back(h), curves[k - 1].y.push_back((torsional[k - 1] / torsion_hz(k) - 1) * 100);
      if (h == 0.5) add_check(r, "f_T" + std::to_string(k) + " at h = 0.5 m [Hz]", torsional[k - 1], torsion_hz(k), 0.005);
    }
  }
  for (auto& c : curves) p.curves.push_back(c);
  r.plots.push_back(p);
  r.note = "Error at h = 2, 1, 0.5, 0.25 m for k = 3: " + std::to_string(curves[2].y[0]) + ", " + std::to_string(curves[2].y[1]) +
           ", " + std::to_string(curves[2].y[2]) + ", " + std::to_string(curves[2].y[3]) + " % (a quarter per halving).";
  return r;
}

CaseResult eccentric_moving_force() {
  CaseResult r;
  r.purpose =
      "One 200 kN force crossing the 20 m deck with torsion on a track 2.35 m off its axis (ζ = 2 %, Rayleigh on "
      "bending and twist alike) at α = v/(2 f_T1 L) = 0.25, then 0.3 s of free vibration: the displacement and "
      "the acceleration under the loaded track, w + e·θ, at mid-span and at the quarter point; the acceleration "
      "band-limited at f_cut = max(30 Hz, 1.5 n₀, n₃) = 84.5 Hz as the deck-acceleration check reads it "
      "(torsional modes 1–4 and bending modes 1–3 below it).";
  r.reference =
      "Modal series written here: w = −Σ qₙ sin(nπx/L), θ = −Σ r_k sin(kπx/L), each mode from rest in closed form "
      "under (2P/μL) sin(nπvt/L) and (2Pe/I_pL) sin(kπvt/L) while the force is on the deck, free damped vibration "
      "after; 199 modes of each (the over-damped ones left out), the FE model's α, β; the same zero-phase band "
      "limit on both (eurocode/filter.hpp).";
  r.source =
      "Frýba L. (1999), Vibration of Solids and Structures under Moving Loads, 3rd ed., §1.3 (bending); the same for the twist";
  PassageInput in;
  in.bridge = deck(L / 40, 0.02);
  const double P = 2e5;
  in.axles = {{0.0, P}};
  in.speed_m_per_s = 0.25 * 2 * torsion_hz(1) * L;
  in.solver.dt_s = 1.0 / (torsion_hz(3) * 400);
  in.solver.free_vibration_s = 0.3;
  in.outputs.sections_m = {L / 2, L / 4};
  const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
  const PassageResult res = run_moving_force_passage(m, in);
  const auto& h = res.history;
  const std::size_t nc = h.columns.size();
  const double n0 = M_PI / (2 * L * L) * std::sqrt(EI / mu);
  eurocode::BandLimit lp{std::max({30.0, 1.5 * n0, 9 * n0}), 1.0 / in.solver.dt_s};
  lp.at_rest_before = true;
  Plot p{"Acceleration under the loaded track at mid-span, ≤ 84.5 Hz", "t [s]", "a [m/s²]"};
  for (int s = 0; s < 2; ++s) {
    const double x = in.outputs.sections_m[static_cast<std::size_t>(s)];
    std::vector<double> t, fe_a, ref_a;
    double fe_w = 0, ref_w = 0, worst_w = 0;
    for (std::size_t row = 0; row < h.n_rows(); ++row) {
      t.push_back(h.values[row * nc]);
      const auto [w_ref, a_ref] =
          series_under_track(t.back(), x, P, in.speed_m_per_s, m.rayleigh().alpha_per_s, m.rayleigh().beta_s);
      const double w = h.values[row * nc + 1 + 4 * s];
      fe_a.push_back(h.values[row * nc + 3 + 4 * s]), ref_a.push_back(a_ref);
      fe_w = std::max(fe_w, std::abs(w)), ref_w = std::max(ref_w, std::abs(w_ref)),
      worst_w = std::max(worst_w, std::abs(w - w_ref));
    }
    const std::vector<double> fa = eurocode::band_limited(fe_a, lp), ra = eurocode::band_limited(ref_a, lp);
    const std::string at = s == 0 ? "x = L/2" : "x = L/4";
    add_check(r, "peak |a| ≤ f_cut under the track, " + at + " [m/s²]", eurocode::max_abs(fa), eurocode::max_abs(ra), 0.01);
    add_check(r, "peak |w| under the track, " + at + " [mm]", fe_w * 1e3, ref_w * 1e3, 0.01);
    add_check(r, "worst |FE − series| of w over the passage / series peak, " + at, worst_w / ref_w, 0.0, 0.01,
              Criterion::absolute);
    if (s == 0) {
      Curve fe_c{"FE, w + e·θ"}, ref_c{"modal series", true};
      for (std::size_t k = 0; k < t.size(); k += 4)
        fe_c.x.push_back(t[k]), fe_c.y.push_back(fa[k]), ref_c.x.push_back(t[k]), ref_c.y.push_back(ra[k]);
      p.curves = {fe_c, ref_c};
    }
  }
  r.plots.push_back(p);
  return r;
}

CaseResult lm71_twist() {
  CaseResult r;
  r.purpose =
      "The 20 m deck with torsion under LM71 on the track 2.35 m off its axis (static, α = Φ = 1): the rotation "
      "θ(3 m) − θ(0) of the deck's first 3 m and the rails' twist t = s·Δθ over the gauge s = 1.435 m, for the "
      "axle group at mid-span and centred 3 m from the support.";
  r.reference =
      "Hand calculation with fork supports: a torque P·e at a gives θ(3) = (P e/GJ)·a(L − 3)/L (a < 3) or 3(L − a)/L "
      "(a ≥ 3), summed over the four 250 kN axles and the 80 kN/m beyond 0.8 m of the outer axles (as the "
      "model's nodal loads).";
  r.source =
      "EN 1991-2 6.3.2 Figure 6.1 (LM71); EN 1990 A2.4.4.2.2 (twist over 3 m, gauge s = 1.435 m of Figure A2.1, from memory)";
  const double q = 80e3, Q = 250e3, h = 0.1;
  const StructureModel m = StructureModel::build(deck(h), std::nullopt);
  auto influence_at_3 = [&](double a) { return a >= 3 ? 3 * (L - a) / L : a * (L - 3) / L; };
  for (double x_c : {10.0, 3.0}) {
    std::vector<DeckLoad> loads;
    double hand = 0.0;
    for (double d : {-2.4, -0.8, 0.8, 2.4}) loads.push_back({x_c + d, Q}), hand += Q * influence_at_3(x_c + d);
    for (int i = 0; i <= static_cast<int>(std::lround(L / h)); ++i) {
      const double x = i * h, lo = std::max(0.0, x - h / 2), hi = std::min(L, x + h / 2);
      const double covered = std::max(0.0, std::min(hi, x_c - 3.2) - lo) + std::max(0.0, hi - std::max(lo, x_c + 3.2));
      if (covered > 0) loads.push_back({x, q * covered}), hand += q * covered * influence_at_3(x);
    }
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_dofs());
    for (const DeckLoad& p : loads) add_axle_loads(m, {{0.0, p.load_N}}, p.x_m, f);
    const Eigen::VectorXd u = static_displacement(m, f);
    const double dtheta = twist_at(m.bridge_beam(), 3.0, 1.0).evaluate(u) - twist_at(m.bridge_beam(), 0.0, 1.0).evaluate(u);
    const std::string at = "axles centred at " + std::to_string(static_cast<int>(x_c)) + " m";
    add_check(r, "twist t over 3 m, " + at + " [mm]", 1.435 * std::abs(dtheta) * 1e3, 1.435 * hand * e / GJ * 1e3, 1e-6);
  }
  return r;
}

// The double-track 25 m deck of examples/double_track_torsion.json (issue 40 item 4): an open twin-girder
// deck whose first torsional frequency (6 Hz) puts its second-order resonance v = n_T·D/2 at 194 km/h
// under HSLM-A1 (D = 18 m), where no bending resonance lies (n0·D = 259, n0·D/2 = 130 km/h).
struct DoubleTrackDeck {
  double L = 25.0, EI = 3.8e10, mu = 15000.0, GJ = 1.35e10, Ip = 1.5e5, e = 2.35;
};

BridgeInput double_track_deck(bool torsion, double element_m = 0.5) {
  const DoubleTrackDeck d;
  BridgeInput b;
  b.spans_m = {d.L};
  b.EI_Nm2 = {d.EI};
  b.mass_kg_per_m = {d.mu};
  b.damping_ratio = 0.01;                        // EN 1991-2 Table 6.6: prestressed concrete, L ≥ 20 m
  b.element_m = element_m;                       // the example's 0.5 m
  b.rayleigh_mode_i = 1, b.rayleigh_mode_j = 3;  // the example's rayleigh_modes [1, 3]
  if (torsion) {
    b.GJ_Nm2 = {d.GJ};
    b.torsional_inertia_kgm2_per_m = {d.Ip};
    b.track_eccentricity_m = {-d.e, d.e};
    b.loaded_track = 1;
  }
  return b;
}

// Free damped vibration of one mode over tau from state s.
ModeState free_mode_after(const ModeState& s, double tau, double w, double z) {
  const double wd = w * std::sqrt(1 - z * z), ex = std::exp(-z * w * tau);
  const double A = s.q, B = (s.dq + z * w * s.q) / wd, c = std::cos(wd * tau), sn = std::sin(wd * tau);
  const double q = ex * (A * c + B * sn), dq = ex * ((-z * w * A + wd * B) * c + (-z * w * B - wd * A) * sn);
  return {q, dq, -2 * z * w * dq - w * w * q};
}

// A train of moving forces on the track at e of a simply supported deck with torsion: w + e·θ at x and its
// acceleration at t = 0, dt, 2dt, ... (the leading axle enters at t = 0). Each mode is the sum of the
// closed-form responses of the axles on the deck (forced_mode, from rest at the axle's entry) and one
// free vibration that gathers, exactly, the states the axles left it at their exit (linear superposition:
// the modal series of series_under_track for a whole train, at the cost of the axles on the deck only).
// n_bending bending modes (2P/μL) sin(nπ(vt − d)/L), n_torsion torsional ones (2Pe/I_pL) sin(kπ(vt − d)/L),
// damped by α/2ω + βω/2.
struct TrainSeries {
  std::vector<double> w, a;
};
TrainSeries train_series_under_track(const DoubleTrackDeck& d, const std::vector<Axle>& axles, double v, double x, double dt,
                                     std::size_t n_steps, int n_bending, int n_torsion, double alpha_r, double beta_r) {
  TrainSeries out;
  out.w.assign(n_steps, 0.0), out.a.assign(n_steps, 0.0);
  const double T = d.L / v;
  struct Mode {
    double w, z, F_per_N, shape, W;  // shape × the factor from the mode's coordinate to w + e·θ
  };
  std::vector<Mode> modes;
  for (int n = 1; n <= n_bending; ++n) {
    const double wb = std::pow(n * M_PI / d.L, 2) * std::sqrt(d.EI / d.mu);
    modes.push_back(
        {wb, alpha_r / (2 * wb) + beta_r * wb / 2, 2 / (d.mu * d.L), std::sin(n * M_PI * x / d.L), n * M_PI * v / d.L});
  }
  for (int k = 1; k <= n_torsion; ++k) {
    const double wt = k * M_PI / d.L * std::sqrt(d.GJ / d.Ip);
    modes.push_back({wt, alpha_r / (2 * wt) + beta_r * wt / 2, 2 * d.e / (d.Ip * d.L), d.e * std::sin(k * M_PI * x / d.L),
                     k * M_PI * v / d.L});
  }
  for (const Mode& m : modes) {
    if (!(m.z < 0.99)) continue;  // over-damped: its share is below the tolerance (as series_under_track)
    ModeState free{0, 0, 0};
    double t_free = 0.0;  // the time `free` holds
    std::size_t next_exit = 0;
    for (std::size_t i = 0; i < n_steps; ++i) {
      const double t = static_cast<double>(i) * dt;
      // The axles that left the deck by t hand their state to the free vibration.
      while (next_exit < axles.size() && axles[next_exit].offset_m / v + T <= t) {
        const double t_exit = axles[next_exit].offset_m / v + T;
        free = free_mode_after(free, t_exit - t_free, m.w, m.z);
        t_free = t_exit;
        const ModeState s = forced_mode(T, m.F_per_N * axles[next_exit].load_N, m.W, m.w, m.z);
        free.q += s.q, free.dq += s.dq;
        ++next_exit;
      }
      ModeState sum = free_mode_after(free, t - t_free, m.w, m.z);
      for (std::size_t j = next_exit; j < axles.size(); ++j) {
        const double t_in = axles[j].offset_m / v;
        if (t_in > t) break;  // offsets ascend
        const ModeState s = forced_mode(t - t_in, m.F_per_N * axles[j].load_N, m.W, m.w, m.z);
        sum.q += s.q, sum.ddq += s.ddq;
      }
      out.w[i] -= m.shape * sum.q, out.a[i] -= m.shape * sum.ddq;
    }
  }
  return out;
}

CaseResult double_track_resonance() {
  CaseResult r;
  const DoubleTrackDeck d;
  const double n0 = M_PI / (2 * d.L * d.L) * std::sqrt(d.EI / d.mu), nT = std::sqrt(d.GJ / d.Ip) / (2 * d.L);
  r.purpose =
      "The double-track 25 m deck of examples/double_track_torsion.json (EI = 3.8·10¹⁰ N·m², 15 000 kg/m, "
      "GJ = 1.35·10¹⁰ N·m², I_p = 1.5·10⁵ kg·m²/m: n₀ = 4 Hz, n_T = 6 Hz; tracks at e = ±2.35 m, ζ = 1 % Rayleigh at "
      "bending modes 1 and 3) under HSLM-A1 on track 1 at 195 km/h, its second-order torsional resonance "
      "n_T·D/2: the FE deck acceleration under the loaded track, w + e·θ, band-limited at max(30 Hz, 1.5 n₀, n₃) "
      "= 36 Hz, against a modal series of bending and torsional modes: on the example's 0.5 m elements within 2 % "
      "(its mesh reads the peak about 1 % low), on 0.25 m within 1 %; and the same deck without torsion (planar, "
      "read on its axis) well below it: a torsional resonance governs the deck acceleration.";
  r.reference =
      "Modal series written here for a whole train: each of 15 bending and 120 torsional sine modes the sum of the "
      "closed-form responses of the axles on the deck, from rest at each axle's entry, and of one exact free "
      "vibration that gathers the states the axles leave at their exit (30 and 240 modes change the peaks by "
      "< 0.01 %); the FE model's α, β; the same zero-phase band limit on both (eurocode/filter.hpp).";
  r.source =
      "Frýba L. (1999), Vibration of Solids and Structures under Moving Loads, 3rd ed., §1.3 (bending), the same for "
      "the twist; HSLM-A1: EN 1991-2 Table 6.3 [V2]; one track loaded: EN 1991-2 6.4.6; cut-off: EN 1990 "
      "A2.4.4.2.1(4)P [Vs]";
  const std::vector<Axle> axles = eurocode::hslm_a_axles(1);
  const double v = 195.0 / 3.6, dt = 5e-4;
  PassageInput in;
  in.bridge = double_track_deck(true);
  in.axles = axles;
  in.speed_m_per_s = v;
  in.solver.dt_s = dt;
  in.solver.free_vibration_s = 0.5;
  in.outputs.sections_m = {d.L / 2, d.L / 4};
  const StructureModel m = StructureModel::build(in.bridge, std::nullopt);
  const PassageResult res = run_moving_force_passage(m, in);
  PassageInput flat_in = in;
  flat_in.bridge = double_track_deck(false);
  const StructureModel flat_m = StructureModel::build(flat_in.bridge, std::nullopt);
  const PassageResult flat = run_moving_force_passage(flat_m, flat_in);
  // max(30 Hz, 1.5 n0, n3): the third bending mode 9 n0 = 36 Hz above the third torsional one 3 n_T = 18 Hz.
  eurocode::BandLimit lp{std::max({30.0, 1.5 * n0, 9 * n0, 3 * nT}), 1.0 / dt};
  lp.at_rest_before = true;
  const auto& h = res.history;
  const std::size_t nc = h.columns.size(), rows = h.n_rows();
  if (std::abs(h.values[nc] - dt) > 1e-12 * dt) throw std::runtime_error("the FE history is not sampled every step");
  // The example's mesh (0.5 m) within 2 %, its halved mesh within 1 % (the FE converging on the series).
  PassageInput fine_in = in;
  fine_in.bridge = double_track_deck(true, 0.25);
  fine_in.outputs.sections_m = {d.L / 2};
  const PassageResult fine = run_moving_force_passage(StructureModel::build(fine_in.bridge, std::nullopt), fine_in);
  Plot p{"Acceleration under the loaded track at mid-span, HSLM-A1 at 195 km/h, ≤ 36 Hz", "t [s]", "a [m/s²]"};
  double torsion_peak = 0.0;
  for (int s = 0; s < 2; ++s) {
    const double x = in.outputs.sections_m[static_cast<std::size_t>(s)];
    const TrainSeries ref =
        train_series_under_track(d, axles, v, x, dt, rows, 15, 120, m.rayleigh().alpha_per_s, m.rayleigh().beta_s);
    std::vector<double> fe_a;
    double fe_w = 0, ref_w = 0;
    for (std::size_t row = 0; row < rows; ++row) {
      fe_a.push_back(h.values[row * nc + 3 + 4 * s]);
      fe_w = std::max(fe_w, std::abs(h.values[row * nc + 1 + 4 * s])), ref_w = std::max(ref_w, std::abs(ref.w[row]));
    }
    const std::vector<double> fa = eurocode::band_limited(fe_a, lp), ra = eurocode::band_limited(ref.a, lp);
    const std::string at = s == 0 ? "x = L/2" : "x = L/4";
    add_check(r, "peak |a| ≤ 36 Hz under the loaded track, " + at + ", h = 0.5 m [m/s²]", eurocode::max_abs(fa),
              eurocode::max_abs(ra), 0.02);
    add_check(r, "peak |w| under the loaded track, " + at + ", h = 0.5 m [mm]", fe_w * 1e3, ref_w * 1e3, 0.01);
    if (s == 0) {
      torsion_peak = eurocode::max_abs(fa);
      const auto& fh = fine.history;
      const std::size_t fnc = fh.columns.size();
      if (fh.n_rows() != rows) throw std::runtime_error("the two meshes' histories differ in length");
      std::vector<double> fine_a;
      for (std::size_t row = 0; row < rows; ++row) fine_a.push_back(fh.values[row * fnc + 3]);
      add_check(r, "peak |a| ≤ 36 Hz under the loaded track, x = L/2, h = 0.25 m [m/s²]",
                eurocode::max_abs(eurocode::band_limited(fine_a, lp)), eurocode::max_abs(ra), 0.01);
      Curve fe_c{"FE, w + e·θ"}, ref_c{"modal series", true};
      for (std::size_t k = 0; k < rows; k += 10)
        fe_c.x.push_back(h.values[k * nc]), fe_c.y.push_back(fa[k]), ref_c.x.push_back(h.values[k * nc]),
            ref_c.y.push_back(ra[k]);
      p.curves = {fe_c, ref_c};
    }
  }
  const auto& fh = flat.history;
  std::vector<double> flat_a;
  for (std::size_t row = 0; row < fh.n_rows(); ++row) flat_a.push_back(fh.values[row * fh.columns.size() + 3]);
  const double flat_peak = eurocode::max_abs(eurocode::band_limited(flat_a, lp));
  // Torsion governs: the planar deck's mid-span peak under 60 % of the torsional deck's (about 1.3 against 3).
  add_check(r, "planar deck's peak |a(L/2)| / the deck with torsion's", flat_peak / torsion_peak, 0.6, 0.0, Criterion::at_most);
  r.plots.push_back(p);
  r.note = "Planar deck (no twist DOF, read on its axis): peak |a(L/2)| ≤ 36 Hz = " + std::to_string(flat_peak) +
           " m/s²; with torsion, under the loaded track: " + std::to_string(torsion_peak) + " m/s².";
  return r;
}

// The modal solver on the same deck (issue 40 item 1): its basis of bending and torsional modes to the cut-off,
// the loads on the loaded track's line (force and torque P·e), read there, w + e·θ.
CaseResult double_track_modal() {
  CaseResult r;
  const DoubleTrackDeck d;
  r.purpose =
      "The modal solver (eurocode/modal_solver.hpp) on the double-track 25 m deck of examples/double_track_torsion.json "
      "under HSLM-A1 on track 1 at 195 km/h, its torsional resonance: its basis keeps the bending and the torsional "
      "modes up to max(30 Hz, 1.5 n₀, max(n₃, n₃,T)) = 36 Hz (n₀ and n₃ the bending ones), the axles load the "
      "deck on the loaded track's line (a force and a torque P·e) and it is read there, w + e·θ, with the FE "
      "model's Rayleigh damping on every mode. The peak acceleration under the loaded track at mid-span against "
      "the modal series of the same modes (independent of both solvers) and against the FE moving-force solver "
      "band-limited at the cut-off; the displacement (static correction) against the series of 15 bending and "
      "120 torsional modes.";
  r.reference =
      "The modal series of torsion.double_track_resonance (train_series_under_track, closed form per mode and "
      "axle), with as many bending and torsional sine modes as the basis keeps for the acceleration (the "
      "solver's truncation is the code's band limit) and 15 + 120 for the displacement; the FE passage of the "
      "same deck (dt = 0.5 ms) band-limited at the cut-off (eurocode/filter.hpp).";
  r.source =
      "Frýba L. (1999), Vibration of Solids and Structures under Moving Loads, 3rd ed., §1.3 (bending), the same for "
      "the twist; HSLM-A1: EN 1991-2 Table 6.3 [V2]; cut-off: EN 1990 A2.4.4.2.1(4)P [Vs]";
  const std::vector<Axle> axles = eurocode::hslm_a_axles(1);
  const double v = 195.0 / 3.6, dt = 5e-4;
  for (double h : {0.5, 0.25}) {
    const StructureModel m = StructureModel::build(double_track_deck(true, h), std::nullopt);
    eurocode::ModalBasisOptions bo;
    bo.damping = eurocode::ModalDamping::rayleigh_of_model;
    const eurocode::ModalBasis b = eurocode::build_modal_basis(m, bo);
    eurocode::ModalRunOptions o;
    o.sections_m = {d.L / 2};
    o.dt_s = dt;
    o.free_vibration_s = 0.5;
    const eurocode::ModalPassageResult md = eurocode::run_modal_passage(b, axles, v, o);
    const int n_t = b.n_torsional_modes(), n_b = b.n_modes() - n_t;
    const std::size_t rows = static_cast<std::size_t>(md.steps) + 1;
    const TrainSeries kept =
        train_series_under_track(d, axles, v, d.L / 2, dt, rows, n_b, n_t, m.rayleigh().alpha_per_s, m.rayleigh().beta_s);
    const std::string at = "h = " + std::string(h == 0.5 ? "0.5" : "0.25") + " m";
    add_check(r,
              "peak |a(L/2)| under the loaded track, " + at + ", modal solver vs series of its " + std::to_string(n_b) +
                  " bending + " + std::to_string(n_t) + " torsional modes [m/s²]",
              md.sections[0].max_abs_acceleration_ms2, eurocode::max_abs(kept.a), h == 0.5 ? 0.02 : 0.01);
    if (h == 0.25) continue;
    const TrainSeries all =
        train_series_under_track(d, axles, v, d.L / 2, dt, rows, 15, 120, m.rayleigh().alpha_per_s, m.rayleigh().beta_s);
    add_check(r, "peak |w(L/2)| under the loaded track, " + at + ", modal solver (static correction) vs series [mm]",
              md.sections[0].max_abs_displacement_m * 1e3, eurocode::max_abs(all.w) * 1e3, 0.01);
    PassageInput in;
    in.bridge = m.bridge_input();
    in.axles = axles;
    in.speed_m_per_s = v;
    in.solver.dt_s = dt;
    in.solver.free_vibration_s = 0.5;
    in.outputs.sections_m = {d.L / 2};
    const PassageResult fe = run_moving_force_passage(m, in);
    std::vector<double> fe_a;
    const std::size_t nc = fe.history.columns.size();
    for (std::size_t row = 0; row < fe.history.n_rows(); ++row) fe_a.push_back(fe.history.values[row * nc + 3]);
    eurocode::BandLimit lp{b.cutoff_hz, 1.0 / dt};
    lp.at_rest_before = true;
    add_check(r, "peak |a(L/2)| under the loaded track, " + at + ", modal solver vs FE band-limited at the cut-off [m/s²]",
              md.sections[0].max_abs_acceleration_ms2, eurocode::max_abs(eurocode::band_limited(fe_a, lp)), 0.01);
    r.note = "Basis on 0.5 m elements: " + std::to_string(n_b) + " bending and " + std::to_string(n_t) + " torsional modes to " +
             std::to_string(b.cutoff_hz) + " Hz (n0 = " + std::to_string(b.n0_hz) + " Hz).";
  }
  return r;
}

}  // namespace

std::vector<VerificationCase> torsion_cases() {
  return {
      {"torsion.frequencies", "Torsional frequencies of a simply supported deck", group, false, torsional_frequencies},
      {"torsion.eccentric_moving_force", "An eccentric moving force vs bending and torsional modes", group, false,
       eccentric_moving_force},
      {"torsion.lm71_twist", "Deck twist over 3 m under an eccentric LM71", group, false, lm71_twist},
      {"torsion.double_track_resonance", "A double-track deck where a torsional resonance governs", group, false,
       double_track_resonance},
      {"torsion.double_track_modal", "The modal solver with torsional modes on the double-track deck", group, false,
       double_track_modal},
  };
}

}  // namespace viaduct::verification
