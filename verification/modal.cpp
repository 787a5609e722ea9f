// The fast modal moving-force solver (eurocode/modal_solver.hpp) against the FE Newmark solver on the same
// bare bridge, and HSLM-A envelopes against an independent modal computation (analytic sine modes,
// Newmark per mode: verification/reference.hpp).
#include <algorithm>
#include <cmath>

#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "eurocode/filter.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/trains.hpp"
#include "verification/groups.hpp"
#include "verification/reference.hpp"

namespace viaduct::verification {
namespace {

BridgeInput simple_bridge(double L, double EI, double mu, double zeta, double element_m) {
  BridgeInput b;
  b.spans_m = {L};
  b.EI_Nm2 = {EI};
  b.mass_kg_per_m = {mu};
  b.damping_ratio = zeta;
  b.element_m = element_m;
  return b;
}

CaseResult modal_vs_fe() {
  CaseResult r;
  r.purpose =
      "The modal moving-force solver (exact piecewise-linear modal recurrence, static correction) and the FE "
      "Newmark solver on the same 20 m bare bridge (n₀ = 5 Hz, Rayleigh 1 % at modes 1–2) under HSLM-A1, "
      "off resonance (70 m/s) and at resonance v = n₀·D (90 m/s).";
  r.reference =
      "The engine's FE Newmark solver (engine/passage.hpp): an independent discretisation in time and space. "
      "Accelerations of both band-limited at 30 Hz with the same zero-phase filter (the modal basis then keeps "
      "modes up to 150 Hz).";
  r.source = "Independent computation (two solvers of this code base); HSLM-A1: EN 1991-2 Table 6.3 [V2]";
  constexpr double L = 20.0, mu = 15000.0;
  const double EI = mu * std::pow(5.0 * 2 * L * L / M_PI, 2);  // n₀ = 5 Hz
  const StructureModel m = StructureModel::build(simple_bridge(L, EI, mu, 0.01, 0.5), std::nullopt);
  const auto axles = eurocode::hslm_a_axles(1);
  const double dt = 2e-4;
  eurocode::ModalBasisOptions bo;
  bo.damping = eurocode::ModalDamping::rayleigh_of_model;
  const eurocode::ModalBasis b3 = build_modal_basis(m, bo);
  eurocode::ModalBasisOptions bo150 = bo;
  bo150.cutoff_hz = 150.0;
  const eurocode::ModalBasis b150 = build_modal_basis(m, bo150);
  for (double v : {70.0, 90.0}) {
    PassageInput in;
    in.bridge = m.bridge_input();
    in.axles = axles;
    in.speed_m_per_s = v;
    in.solver.dt_s = dt;
    in.outputs.sections_m = {L / 2};
    const PassageResult fe = run_moving_force_passage(m, in, true);
    const auto& h = fe.history;
    const std::size_t nc = h.columns.size();
    std::size_t iw = 1, ia = 1;
    for (std::size_t c = 0; c < nc; ++c) {
      if (h.columns[c].rfind("w_m@", 0) == 0) iw = c;
      if (h.columns[c].rfind("a_ms2@", 0) == 0) ia = c;
    }
    std::vector<double> fe_a, fe_w, t;
    for (std::size_t row = 0; row < h.n_rows(); ++row)
      t.push_back(h.values[row * nc]), fe_w.push_back(h.values[row * nc + iw]), fe_a.push_back(h.values[row * nc + ia]);
    eurocode::ModalRunOptions o;
    o.sections_m = {L / 2};
    o.dt_s = dt;
    o.keep_history = true;
    const auto md = run_modal_passage(b3, axles, v, o);
    const auto ma = run_modal_passage(b150, axles, v, o);
    const eurocode::BandLimit lp{30.0, 1.0 / dt};
    const auto fa = eurocode::band_limited(fe_a, lp), mfa = eurocode::band_limited(ma.history.acceleration_ms2[0], lp);
    const std::string tag = " at " + std::to_string(static_cast<int>(v)) + " m/s";
    add_check(r, "max |w(L/2)| [mm]" + tag, 1e3 * md.sections[0].max_abs_displacement_m,
              1e3 * fe.sections[0].max_abs_displacement_m, 0.01);
    add_check(r, "max |a(L/2)| ≤ 30 Hz [m/s²]" + tag, eurocode::max_abs(mfa), eurocode::max_abs(fa), 0.01);
    if (v == 90.0) {
      Plot p{"Mid-span acceleration ≤ 30 Hz, HSLM-A1 at 90 m/s (resonance)", "t [s]", "a(L/2) [m/s²]"};
      Curve cm{"modal solver (eurocode)"}, cf{"FE Newmark (engine)", true};
      for (std::size_t k = 0; k < t.size() && k < mfa.size(); k += 10) {
        cm.x.push_back(t[k]), cm.y.push_back(mfa[k]);
        cf.x.push_back(t[k]), cf.y.push_back(fa[k]);
      }
      p.curves = {cm, cf};
      r.plots.push_back(p);
    }
  }
  return r;
}

struct EnvelopeBridge {
  std::string name;
  double L, EI, mu, zeta;
};

CaseResult hslm_envelope() {
  CaseResult r;
  r.purpose =
      "HSLM-A1…A10 envelopes of the modal solver (run_modal_envelope: FE modes, exact recurrence, OpenMP) on "
      "two simply supported bridges — a 20 m deck with n₀ = 5 Hz, ζ = 1 %, and the bare 36 m Skidträsk deck, "
      "ζ = 0.5 % — speeds 40–100 m/s every 2.5 m/s: per train the peak mid-span acceleration and deflection.";
  r.reference =
      "An independent modal computation written here, not the production code: analytic sine modes "
      "ωₙ = (nπ/L)²√(EI/μ), modal mass μL/2, the same modes as the code keeps (up to max(30 Hz, 1.5n₀, n₃)), "
      "point axles, Newmark average acceleration per mode at dt = 1/(40 f_max).";
  r.source =
      "Independent computation; HSLM-A: EN 1991-2 §6.4.6.1.1, Table 6.3 [V2]; cut-off: EN 1990 A2.4.4.2.1(4)P [M]; "
      "Skidträsk deck: Cantero et al. 2016 §3";
  const double L20 = 20.0, mu20 = 15000.0;
  const std::vector<EnvelopeBridge> bridges = {{"20 m, n₀ 5 Hz", L20, mu20 * std::pow(5.0 * 2 * L20 * L20 / M_PI, 2), mu20, 0.01},
                                               {"36 m Skidträsk (bare)", 36.0, 1.722e11, 15575.0, 0.005}};
  std::vector<double> speeds;
  for (double v = 40.0; v <= 100.0 + 1e-9; v += 2.5) speeds.push_back(v);
  const auto trains = eurocode::hslm_a_envelope_trains();
  for (const auto& br : bridges) {
    const StructureModel m = StructureModel::build(simple_bridge(br.L, br.EI, br.mu, 0.0, br.L / 40), std::nullopt);
    eurocode::ModalBasisOptions bo;
    bo.damping_ratio = br.zeta;
    const eurocode::ModalBasis basis = build_modal_basis(m, bo);
    eurocode::EnvelopeOptions eo;
    eo.trains = trains;
    eo.speeds_m_per_s = speeds;
    eo.run.sections_m = {br.L / 2};
    const eurocode::EnvelopeResult env = run_modal_envelope(basis, eo);
    const int n_modes = basis.n_modes();
    const double f_max = basis.frequencies_hz.back();
    double a_env_code = 0, a_env_ref = 0, w_env_code = 0, w_env_ref = 0;
    Curve code{"modal solver, envelope of A1–A10"}, ref{"independent modal, envelope", true};
    std::vector<double> a_code_s(speeds.size(), 0.0), a_ref_s(speeds.size(), 0.0);
    double worst_a = 0, worst_w = 0;
    for (std::size_t tr = 0; tr < trains.size(); ++tr) {
      std::vector<reference::AxleLoad> axles;
      for (const auto& a : trains[tr].axles) axles.push_back({a.offset_m, a.load_N});
      double a_code = 0, a_ref = 0, w_code = 0, w_ref = 0;
      for (std::size_t s = 0; s < speeds.size(); ++s) {
        const auto peak = reference::analytic_modal_passage(br.L, br.EI, br.mu, br.zeta, n_modes, axles, speeds[s], {br.L / 2},
                                                            1.0 / (40 * f_max))[0];
        const auto& c = env.at(static_cast<int>(tr), static_cast<int>(s), 0);
        a_code = std::max(a_code, c.max_abs_acceleration_ms2), w_code = std::max(w_code, c.max_abs_displacement_m);
        a_ref = std::max(a_ref, peak.max_abs_a_ms2), w_ref = std::max(w_ref, peak.max_abs_w_m);
        a_code_s[s] = std::max(a_code_s[s], c.max_abs_acceleration_ms2);
        a_ref_s[s] = std::max(a_ref_s[s], peak.max_abs_a_ms2);
      }
      worst_a = std::max(worst_a, std::abs(a_code - a_ref) / a_ref);
      worst_w = std::max(worst_w, std::abs(w_code - w_ref) / w_ref);
      a_env_code = std::max(a_env_code, a_code), a_env_ref = std::max(a_env_ref, a_ref);
      w_env_code = std::max(w_env_code, w_code), w_env_ref = std::max(w_env_ref, w_ref);
    }
    add_check(r, br.name + ": envelope max |a(L/2)| [m/s²]", a_env_code, a_env_ref, 0.02);
    add_check(r, br.name + ": envelope max |w(L/2)| [mm]", 1e3 * w_env_code, 1e3 * w_env_ref, 0.01);
    add_check(r, br.name + ": worst train, peak |a| relative error", worst_a, 0.0, 0.03, Criterion::absolute);
    add_check(r, br.name + ": worst train, peak |w| relative error", worst_w, 0.0, 0.01, Criterion::absolute);
    for (std::size_t s = 0; s < speeds.size(); ++s) {
      code.x.push_back(3.6 * speeds[s]), code.y.push_back(a_code_s[s]);
      ref.x.push_back(3.6 * speeds[s]), ref.y.push_back(a_ref_s[s]);
    }
    Plot p{"HSLM-A envelope of the mid-span acceleration, " + br.name, "speed [km/h]", "max |a(L/2)| [m/s²]"};
    p.curves = {code, ref};
    r.plots.push_back(p);
  }
  r.note =
      "The production envelope uses the FE model's modes (40 elements) and its own time grid (1/(20 f_max)); the "
      "reference uses exact sine modes and a finer, different integrator, so agreement tests both.";
  return r;
}

}  // namespace

std::vector<VerificationCase> modal_cases() {
  return {
      {"modal.vs_fe_bare_bridge", "Modal solver vs FE solver on the same bare bridge", "Modal solver", false, modal_vs_fe},
      {"modal.hslm_envelope_independent", "HSLM-A envelopes vs an independent modal computation", "Modal solver", false,
       hslm_envelope},
  };
}

}  // namespace viaduct::verification
