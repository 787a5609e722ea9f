// The seed paper's own studies (Cantero, Arvidsson, OBrien & Karoumi 2016, "Train–track–bridge modelling
// and review of parameters", Struct. Infrastruct. Eng. 12(9)) as far as its text gives numbers: the ICE 2
// resonance speed on the Skidträsk bridge (§3), the frequency drop with a parked locomotive against
// Frýba's concentrated mass (§4.1), and the wavelength findings of §4.2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "engine/coupled_passage.hpp"
#include "engine/divergence.hpp"
#include "input/json_input.hpp"
#include "model_file/model_json.hpp"
#include "engine/modes.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/track_presets.hpp"
#include "engine/train_model.hpp"
#include "eurocode/filter.hpp"
#include "psd/bands.hpp"
#include "psd/realisation.hpp"
#include "psd/spectrum.hpp"
#include "verification/groups.hpp"
#include "verification/suite.hpp"

namespace viaduct::verification {
namespace {

// Skidträsk (seed §3): 36 m simply supported, EI "172.2 MNm2" read as GN·m² (seed-notes.md), 15 575 kg/m
// without the track, Rayleigh 0.5 % at modes 1 and 2, bridge mesh 0.6 m, Zhai et al. (2004) track with
// rail elements of 0.2 m, dt = 0.5 ms.
BridgeInput skidtrask() {
  BridgeInput b;
  b.spans_m = {36.0};
  b.EI_Nm2 = {1.722e11};
  b.mass_kg_per_m = {15575.0};
  b.damping_ratio = 0.005;
  b.element_m = 0.6;
  return b;
}

CaseResult s3_resonance() {
  CaseResult r;
  r.purpose =
      "Seed §3: ICE 2 (2 power cars + 12 coaches, IAPF axle loads) as moving forces over the Skidträsk bridge "
      "with the three-layer Zhai track (30 m approach): the speed of the peak mid-span deck acceleration.";
  r.reference = "The seed's resonance speed, 365 km/h (its Figure 9), and its first frequency with the track, 3.86 Hz.";
  r.source =
      "Cantero et al. 2016 §3 (\"the resonant speed is 365 km/h\"; \"fundamental frequency … including the track "
      "structure, is 3.86 Hz\"); ICE 2 axles: IAPF Annex C.2 via xcfem/xc (fact sheet §4.1 [V])";
  PassageInput in;
  in.bridge = skidtrask();
  in.track = track_preset("zhai2004");
  in.solver.dt_s = 5e-4;
  in.outputs.sections_m = {18.0};
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel ice2 = TrainModel::build(train_preset("ICE2"));
  in.axles = ice2.static_axle_loads();
  const double n0 = compute_modes(s.stiffness(), s.mass(), 1).frequencies_hz.at(0);  // track + bridge, no train
  double best_kmh = 0.0, best_a = 0.0;
  Curve c{"FE moving forces (engine), peak |a(L/2)|", false, true};
  const double step = 2.5;
  for (double kmh = 350; kmh <= 385 + 1e-9; kmh += step) {
    in.speed_m_per_s = kmh / 3.6;
    const double a = run_moving_force_passage(s, in, false).sections[0].max_abs_acceleration_ms2;
    c.x.push_back(kmh), c.y.push_back(a);
    if (a > best_a) best_a = a, best_kmh = kmh;
  }
  // 3 %: the peak of a finite train's response sits off n₀·D by the slope of the span's single-axle signature, which
  // has a cancellation at 2n₀L/3 = 333 km/h just below (moving_force.cancellation); the seed gives neither its speed
  // step nor a tolerance. The same peak band-limited at 30 Hz is at the same speed.
  add_check(r, "speed of the peak deck acceleration [km/h] (2.5 km/h steps)", best_kmh, 365.0, 0.03);
  add_check(r, "first bridge frequency with the track [Hz]", n0, 3.86, 0.01, Criterion::absolute);
  add_check(r, "predicted resonance n₀ × 26.40 m coach pitch [km/h]", 3.6 * n0 * 26.40, 365.0, 0.03);
  Plot p{"ICE 2 on the Skidträsk bridge: peak mid-span acceleration (moving forces)", "speed [km/h]", "max |a(L/2)| [m/s²]"};
  p.curves = {c};
  p.vlines = {365.0};
  r.plots.push_back(p);
  r.note =
      "Moving forces on the full track–bridge model; no filter on the acceleration. The vertical line is the seed's 365 km/h.";
  return r;
}

CaseResult s3_interaction() {
  CaseResult r;
  r.purpose =
      "Seed §3: at the resonance the moving-force model overestimates the deck acceleration of the interaction "
      "model (ICE 2 as 14 multibody vehicles).";
  r.reference =
      "The seed's qualitative finding: interaction/moving-force ratio of the peak deck acceleration below 1; and "
      "its resonance speed, 365 km/h.";
  r.source = "Cantero et al. 2016 §3.1–3.2 (Figure 9)";
  PassageInput in;
  in.bridge = skidtrask();
  in.track = track_preset("zhai2004");
  in.solver.dt_s = 5e-4;
  in.outputs.sections_m = {18.0};
  const StructureModel s = StructureModel::build(in.bridge, in.track);
  const TrainModel ice2 = TrainModel::build(train_preset("ICE2"));
  in.axles = ice2.static_axle_loads();
  // The peak of each model over the resonance region (each model's resonance speed may differ slightly).
  double a_mf = 0.0, a_int = 0.0;
  bool contact = true;
  Curve cm{"moving forces", false, true}, ci{"interaction (14 multibody vehicles)", false, true};
  for (double kmh = 360; kmh <= 380 + 1e-9; kmh += 5) {
    in.speed_m_per_s = kmh / 3.6;
    const double am = run_moving_force_passage(s, in, false).sections[0].max_abs_acceleration_ms2;
    InteractionInput vbi;
    vbi.speed_m_per_s = in.speed_m_per_s;
    vbi.solver = {0.2 * 0.2 / vbi.speed_m_per_s};  // 5 steps per 0.2 m rail element (docs/interaction.md)
    default_interaction_scheme(vbi.solver);
    vbi.outputs.sections_m = {18.0};
    const PassageResult ri = run_interaction_passage(s, ice2, vbi, false);
    contact = contact && !ri.contact_loss.occurred;
    a_mf = std::max(a_mf, am), a_int = std::max(a_int, ri.sections[0].max_abs_acceleration_ms2);
    cm.x.push_back(kmh), cm.y.push_back(am), ci.x.push_back(kmh), ci.y.push_back(ri.sections[0].max_abs_acceleration_ms2);
  }
  add_check(r, "interaction / moving-force peak deck acceleration, 360–380 km/h", a_int / a_mf, 1.0, 0.0, Criterion::at_most);
  const auto peak = std::max_element(ci.y.begin(), ci.y.end()) - ci.y.begin();
  add_check(r, "speed of the interaction model's peak [km/h] (5 km/h steps)", ci.x[static_cast<std::size_t>(peak)], 365.0, 0.03);
  add_check(r, "contact kept (1 = no tensile contact force)", contact ? 1.0 : 0.0, 1.0, 0.0, Criterion::absolute);
  Plot p{"ICE 2 on the Skidträsk bridge around resonance", "speed [km/h]", "max |a(L/2)| [m/s²]"};
  p.curves = {cm, ci};
  r.plots.push_back(p);
  return r;
}

// Issue 16: ICE 2 over the seed §3 model at 300 km/h with rail elements of h metres and a step of dt; the
// deck's mid-span displacement and its acceleration band-limited at 30 Hz (EN 1990 A2.4.4.2.1(4)P's lower
// cut-off), or nothing if the energy guard stopped the passage.
struct S3Response {
  bool stopped = false;
  std::string message;
  double w_m = 0.0, a30_ms2 = 0.0;
};
constexpr double s3_speed_m_per_s = 300 / 3.6;
S3Response s3_passage(double h, const SolverSettings& solver) {
  TrackInput t = track_preset("zhai2004");
  t.rail_elements_per_sleeper = static_cast<int>(std::lround(t.sleeper_spacing_m / h));
  const StructureModel s = StructureModel::build(skidtrask(), t);
  const TrainModel ice2 = TrainModel::build(train_preset("ICE2"));
  InteractionInput in;
  in.speed_m_per_s = s3_speed_m_per_s;
  in.solver = solver;
  in.solver.free_vibration_s = 0.5;
  in.outputs.sections_m = {18.0};
  S3Response out;
  try {
    const PassageResult r = run_interaction_passage(s, ice2, in, true);
    out.w_m = r.sections[0].max_abs_displacement_m;
    out.a30_ms2 = eurocode::filtered_peak(r.history, "a_ms2@x=18", 30.0);
  } catch (const DivergenceError& e) {
    out.stopped = true;
    out.message = e.what();
  }
  return out;
}
// The interaction default (Bossak, ρ∞ = 0.9) or Newmark γ = 0.505, β = (γ + ½)²/4, with a step dt.
SolverSettings s3_scheme(double dt, bool bossak) {
  SolverSettings s{dt, 0.2525, 0.505};
  if (bossak) default_interaction_scheme(s);
  return s;
}
// The converged reference of the cases below: dt = 62.5 µs on 0.1 m elements (ν = 0.05), default scheme.
const S3Response& s3_converged() {
  static const S3Response ref = s3_passage(0.1, s3_scheme(62.5e-6, true));
  return ref;
}
bool refused(const SolverSettings& s, double h) {
  try {
    check_interaction_scheme(s, h, s3_speed_m_per_s, "/solver");
  } catch (const InputError&) {
    return true;
  }
  return false;
}

CaseResult s3_step_mesh_convergence(bool bossak) {
  CaseResult r;
  r.purpose = std::string("Issue 16: the coupled solver with ") +
              (bossak ? "its default scheme (Bossak, ρ∞ = 0.9)" : "Newmark γ = 0.505, β = 0.2525") +
              " converges in step and rail mesh on the seed §3 model: every (dt, rail element) the input check accepts is "
              "within 1 % of the converged displacement and 3 % of the converged 30 Hz-filtered deck acceleration.";
  r.reference = "The same model converged with the default scheme: dt = 62.5 µs on 0.1 m rail elements (ν = v·dt/h = 0.05).";
  r.source =
      "Convergence study (docs/interaction.md, \"Energy balance and stability\"); grid of issue 16: dt 1 → 0.125 ms, "
      "rail 0.3 → 0.1 m";
  const S3Response& ref = s3_converged();
  if (ref.stopped) throw std::runtime_error("the converged reference was stopped: " + ref.message);
  Plot p{"ICE 2, seed §3 model, 300 km/h: error against the converged solution", "ν = v·dt/h", "error [%]"};
  Curve cw{"mid-span displacement"}, ca{"30 Hz-filtered deck acceleration"};
  cw.scatter = ca.scatter = true;
  std::string refused_points;
  for (const double dt : {1e-3, 5e-4, 2.5e-4, 1.25e-4})
    for (const double h : {0.3, 0.2, 0.1}) {
      const SolverSettings st = s3_scheme(dt, bossak);
      char point[48];
      std::snprintf(point, sizeof point, "dt %.4g ms, rail %.1f m", dt * 1e3, h);
      const std::string tag = std::string(" (") + point + ")";
      if (refused(st, h)) {
        refused_points += std::string(refused_points.empty() ? "" : "; ") + point;
        continue;
      }
      const S3Response x = s3_passage(h, st);
      add_check(r, std::string("ran without a stop (1 = yes)") + tag, x.stopped ? 0.0 : 1.0, 1.0, 0.0, Criterion::absolute);
      if (x.stopped) continue;
      add_check(r, std::string("max |w(L/2)| [mm]") + tag, 1e3 * x.w_m, 1e3 * ref.w_m, 0.01);
      add_check(r, std::string("max |a(L/2)| ≤ 30 Hz [m/s²]") + tag, x.a30_ms2, ref.a30_ms2, 0.03);
      const double nu = s3_speed_m_per_s * dt / h;
      cw.x.push_back(nu), cw.y.push_back(100 * (x.w_m / ref.w_m - 1));
      ca.x.push_back(nu), ca.y.push_back(100 * (x.a30_ms2 / ref.a30_ms2 - 1));
    }
  r.note = "Refused by the input check (fewer than 5 steps per rail element at 300 km/h): " + refused_points + ".";
  p.curves = {cw, ca};
  r.plots.push_back(p);
  return r;
}

CaseResult s3_textbook_scheme() {
  CaseResult r;
  r.purpose =
      "Issue 16: the textbook average-acceleration scheme (β = ¼, γ = ½) with the seed's own step and mesh (0.5 ms, "
      "0.2 m) never gives a wrong answer: the input check refuses it for interaction, and forced, the passage is "
      "either stopped by the energy guard or within 1 % of the converged displacement.";
  r.reference =
      "The converged solution (default scheme, dt = 62.5 µs, 0.1 m rail elements) and the rule that a stopped "
      "passage is a status, never a result.";
  r.source = "docs/interaction.md (the moving contact creates energy under the trapezoidal rule)";
  SolverSettings st{5e-4, 0.25, 0.5};
  add_check(r, "refused by the input check (1 = yes)", refused(st, 0.2) ? 1.0 : 0.0, 1.0, 0.0, Criterion::absolute);
  const S3Response& ref = s3_converged();
  const S3Response x = s3_passage(0.2, st);
  const bool right = !x.stopped && std::abs(x.w_m / ref.w_m - 1) <= 0.01;
  add_check(r, "forced: stopped by the energy guard, or within 1 % of the converged displacement (1 = yes)",
            x.stopped || right ? 1.0 : 0.0, 1.0, 0.0, Criterion::absolute);
  r.note = x.stopped ? "Forced, the passage was stopped: " + x.message
                     : "Forced, the passage ran: max |w(L/2)| = " + format_number(1e3 * x.w_m) + " mm against " +
                           format_number(1e3 * ref.w_m) + " mm converged.";
  return r;
}

CaseResult s41_frequency_drop() {
  CaseResult r;
  r.purpose =
      "Seed §4.1: a heavy vehicle parked at mid-span lowers the bridge's first frequency far less than Frýba's "
      "concentrated-mass estimate, because the suspension decouples most of the body.";
  r.reference =
      "The seed's numbers: 3.865 Hz unloaded; an 84 t locomotive at mid-span gives 3.743 Hz (−3.16 %) in the "
      "coupled model, Frýba's formula f₀/√(1 + 2M/(μL)) gives 3.386 Hz (−12.40 %).";
  r.source = "Cantero et al. 2016 §4.1; Frýba (1996), Dynamics of Railway Bridges (concentrated mass on a simply supported beam)";
  const BridgeInput b = skidtrask();
  const double L = 36.0, mu = 15575.0;
  const StructureModel s = StructureModel::build(b, track_preset("zhai2004"));
  const TrainModel loco = TrainModel::build({"loco", "", {vehicle_preset("ICE2_power_car")}});
  const double centre = loco.wheels().back().offset_m / 2;
  const ParkedModes bare = parked_train_modes(s, loco, -1000.0, 6);
  const ParkedModes parked = parked_train_modes(s, loco, L / 2 + centre, 12);
  if (bare.first_bridge_mode < 0 || parked.first_bridge_mode < 0) throw std::runtime_error("no bridge-dominated mode found");
  const double f0 = bare.frequencies_hz[static_cast<std::size_t>(bare.first_bridge_mode)];
  const double f = parked.frequencies_hz[static_cast<std::size_t>(parked.first_bridge_mode)];
  const double drop = 100 * (f0 - f) / f0;
  // The seed's Frýba number from its own data: M = 84 t, μ = 15 575 kg/m, L = 36 m.
  const double fryba_seed = 100 * (1 - 1 / std::sqrt(1 + 2 * 84000.0 / (mu * L)));
  const double fryba_here = 100 * (1 - 1 / std::sqrt(1 + 2 * loco.total_mass_kg() / (mu * L)));
  add_check(r, "unloaded first frequency with the track [Hz]", f0, 3.865, 0.01, Criterion::absolute);
  add_check(r, "Frýba's drop for the seed's 84 t [%] (formula check)", fryba_seed, 12.40, 0.2, Criterion::absolute);
  add_check(r,
            "coupled-model drop, ICE 2 power car (" + std::to_string(static_cast<int>(std::round(loco.total_mass_kg() / 1000))) +
                " t) [%], positive",
            drop, 0.0, 0.0, Criterion::at_least);
  // The seed: 3.16 % against 12.40 %, a quarter; "far less" is asserted as at most half of Frýba's drop for the same mass.
  add_check(r, "coupled drop / Frýba's drop for the same vehicle (seed: 3.16/12.40 = 0.25)", drop / fryba_here, 0.5, 0.0,
            Criterion::at_most);
  // The engine's concentrated-mass estimate on the bare deck against the closed form (sin² = 1 at mid-span).
  const StructureModel deck = StructureModel::build(b, std::nullopt);
  const TrainModel point = TrainModel::build({"mass", "", {[] {
                                                VehicleInput v;
                                                v.kind = VehicleInput::Kind::sprung_mass;
                                                v.name = "84 t";
                                                v.body_mass_kg = 42000;
                                                v.wheelset_mass_kg = 42000;
                                                v.primary_stiffness_N_per_m = 1e9;
                                                return v;
                                              }()}});
  const double f_deck = M_PI / (2 * L * L) * std::sqrt(1.722e11 / mu);
  add_check(r, "engine's Frýba estimate, 84 t on the bare deck [Hz]", concentrated_mass_frequency_hz(deck, point, L / 2),
            f_deck / std::sqrt(1 + 2 * 84000.0 / (mu * L)), 1e-3);
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "The seed's locomotive (84 t) is not specified in its text (its vehicle table is missing from the extracted "
                "text); the ICE 2 power car (%.1f t, Doménech et al. 2014, suspension stiffness unverified) plays it here. "
                "Its coupled drop is %.2f %% (seed: 3.16 %% for its locomotive): the suspension, not the mass, sets the "
                "drop, so only the finding (far below Frýba) is asserted. ",
                loco.total_mass_kg() / 1000, drop);
  r.note = std::string(buf) +
           "The seed's 12.40 % needs M/(μL) = 0.1515, i.e. 84.9 t with μ = 15 575 kg/m (or 84 t with 15 400 kg/m): the "
           "seed's data are rounded, hence the 0.2 percentage-point tolerance of the formula check.";
  return r;
}

// §4.2 in small: one ICE 2 coach at 300 km/h over the Skidträsk model with a 300 m approach and 50 m after,
// German low scaled to σ = 0.4 mm in D1 (scale_exact), nested bands sharing their phases.
struct WavelengthStudy {
  std::vector<double> contact_dev[4], body_acc[4];  // [smooth, D1, D1+D2, D1+D2+D3][realisation]
};

WavelengthStudy run_wavelength_study(int realisations) {
  BridgeInput b = skidtrask();
  TrackInput t = track_preset("zhai2004");
  t.approach_m = 300.0;
  t.after_m = 50.0;
  t.rail_elements_per_sleeper = 3;  // 0.2 m rail elements, as the seed
  const StructureModel s = StructureModel::build(b, t);
  const TrainModel coach = TrainModel::build({"coach", "", {vehicle_preset("ICE2_coach")}});
  const double q0 = coach.wheels()[0].static_load_N;
  const double x0 = -t.approach_m, length = t.approach_m + 36.0 + t.after_m;
  WavelengthStudy out;
  auto run = [&](const IrregularityProfile& prof) {
    InteractionInput in;
    in.speed_m_per_s = 300 / 3.6;
    in.solver = {4.5e-4};  // 5.3 steps per 0.2 m rail element at 300 km/h (docs/interaction.md)
    default_interaction_scheme(in.solver);
    in.outputs.sections_m = {18.0};
    in.irregularity = prof;
    const PassageResult pr = run_interaction_passage(s, coach, in, false);
    const auto& v = pr.vehicles[0];
    return std::pair{std::max(v.max_contact_force_N - q0, q0 - v.min_contact_force_N) / q0, v.max_abs_body_acceleration_ms2};
  };
  // The passages are independent (the structure and the coach are shared read-only, as in the campaign runner):
  // OpenMP over them, each writing its own slot, so the result does not depend on the thread count.
  const int n_cases = 1 + 3 * realisations;
  std::vector<std::pair<double, double>> res(static_cast<std::size_t>(n_cases));
  std::vector<psd::SynthesisPlan> plans;
  for (int depth = 1; depth <= 3; ++depth) {
    psd::ProfileOptions o;
    o.spectrum = psd::make_preset("german_low");
    o.bands = psd::nested_bands(depth);
    o.length_m = length;
    o.dx_m = 0.1;
    o.period_m = 2000.0;  // common to the three sets, so they share phases
    o.scaling = psd::Scaling::scale_exact;
    o.target_sigma_m = 0.4e-3;  // seed §4.2: EN 13848-6 class A, 230–300 km/h
    plans.push_back(psd::make_plan(o));
  }
  std::string error;
#pragma omp parallel for schedule(dynamic, 1)
  for (int c = 0; c < n_cases; ++c) {
    try {
      if (c == 0) {
        res[0] = run({});
      } else {
        const int depth = 1 + (c - 1) / realisations, k = (c - 1) % realisations;
        const psd::Profile p = psd::realise(plans[static_cast<std::size_t>(depth - 1)], 42, static_cast<std::uint64_t>(k));
        res[static_cast<std::size_t>(c)] = run(IrregularityProfile(x0, p.dx_m, p.z_m));
      }
    } catch (const std::exception& e) {
#pragma omp critical
      error = e.what();
    }
  }
  if (!error.empty()) throw std::runtime_error(error);
  for (int k = 0; k < realisations; ++k) out.contact_dev[0].push_back(res[0].first), out.body_acc[0].push_back(res[0].second);
  for (int c = 1; c < n_cases; ++c) {
    const int depth = 1 + (c - 1) / realisations;
    out.contact_dev[depth].push_back(res[static_cast<std::size_t>(c)].first);
    out.body_acc[depth].push_back(res[static_cast<std::size_t>(c)].second);
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

const WavelengthStudy& wavelength_study() {
  // Both §4.2 cases read the same passages: run them once per process.
  static const WavelengthStudy study = run_wavelength_study(full_run() ? 15 : 3);
  return study;
}

Plot study_plot(const WavelengthStudy& w, bool contact) {
  Plot p{contact ? "Seed §4.2: peak contact-force deviation, ICE 2 coach at 300 km/h"
                 : "Seed §4.2: peak car-body acceleration, ICE 2 coach at 300 km/h",
         "band set (0 smooth, 1 D1, 2 D1+D2, 3 D1+D2+D3)", contact ? "max |P − P₀| / P₀" : "max |car-body a| [m/s²]"};
  Curve m{"mean over realisations", false, true};
  for (int d = 0; d < 4; ++d) m.x.push_back(d), m.y.push_back(mean(contact ? w.contact_dev[d] : w.body_acc[d]));
  Curve pts{"each realisation", true, true};
  pts.scatter = true;
  for (int d = 1; d < 4; ++d)
    for (double v : (contact ? w.contact_dev[d] : w.body_acc[d])) pts.x.push_back(d), pts.y.push_back(v);
  p.curves = {m, pts};
  return p;
}

CaseResult s42_contact() {
  CaseResult r;
  r.purpose =
      "Seed §4.2: the short wavelengths (D1, 3–25 m) govern the wheel–rail contact forces: adding D2 and D3 to "
      "D1 changes them little.";
  r.reference =
      "The seed's qualitative finding, as a number: the share of the full-band (D1+D2+D3) peak contact-force "
      "deviation already present with D1 alone, mean over realisations, expected ≥ 0.8.";
  r.source =
      "Cantero et al. 2016 §4.2 (German spectrum scaled to σ = 0.4 mm in D1, EN 13848-6 class A; nested bands "
      "3–25, 3–70, 3–150 m)";
  const WavelengthStudy& w = wavelength_study();
  const double share = mean(w.contact_dev[1]) / mean(w.contact_dev[3]);
  add_check(r, "D1 share of the full-band contact-force deviation", share, 0.8, 0.0, Criterion::at_least);
  add_check(r, "D1 raises the contact-force deviation over the smooth rail (ratio)",
            mean(w.contact_dev[1]) / mean(w.contact_dev[0]), 2.0, 0.0, Criterion::at_least);
  r.plots.push_back(study_plot(w, true));
  r.note =
      "One ICE 2 coach (the seed runs the whole ICE 2) at 300 km/h, 300 m approach and 50 m after the bridge, dt = 0.5 ms, 0.2 m "
      "rail elements, "
      "German low with scale_exact to 0.4 mm in D1, Philox seed 42, " +
      std::to_string(w.body_acc[1].size()) + " realisations (15 with --full, as the seed).";
  return r;
}

CaseResult s42_carbody() {
  CaseResult r;
  r.purpose =
      "Seed §4.2: the long wavelengths (D3, 70–150 m) govern the car-body acceleration (car-body bounce near "
      "0.64 Hz: at 300 km/h its wavelength is ≈ 130 m).";
  r.reference =
      "The seed's qualitative finding, as a number: the increase of the mean peak car-body acceleration when D3 "
      "is added, over the largest of the contributions of D1 and of D2; expected ≥ 1 (D3's is the largest).";
  r.source = "Cantero et al. 2016 §4.2";
  const WavelengthStudy& w = wavelength_study();
  const double a1 = mean(w.body_acc[1]), a2 = mean(w.body_acc[2]), a3 = mean(w.body_acc[3]), a0 = mean(w.body_acc[0]);
  add_check(r, "D3 increment / max(D1, D2 increments) of the car-body acceleration", (a3 - a2) / std::max(a1 - a0, a2 - a1), 1.0,
            0.0, Criterion::at_least);
  r.plots.push_back(study_plot(w, false));
  r.note = "Same passages as seed.s42_d1_contact_forces.";
  return r;
}

}  // namespace

std::vector<VerificationCase> seed_cases() {
  return {
      {"seed.s3_ice2_resonance", "Seed §3: ICE 2 resonance speed on the Skidträsk bridge", "Seed paper", false, s3_resonance},
      {"seed.s3_interaction_below_moving_forces", "Seed §3: interaction below moving forces at resonance", "Seed paper", false,
       s3_interaction},
      {"seed.s3_step_mesh_convergence", "Seed §3 model: the default scheme (Bossak) converges in dt and rail mesh", "Seed paper",
       false, [] { return s3_step_mesh_convergence(true); }},
      {"seed.s3_step_mesh_convergence_newmark", "Seed §3 model: Newmark γ = 0.505 converges in dt and rail mesh", "Seed paper",
       false, [] { return s3_step_mesh_convergence(false); }},
      {"seed.s3_textbook_scheme", "Seed §3 model: the average-acceleration scheme is refused, or stopped when forced",
       "Seed paper", false, s3_textbook_scheme},
      {"seed.s41_frequency_drop", "Seed §4.1: frequency drop with a parked locomotive", "Seed paper", false, s41_frequency_drop},
      {"seed.s42_d1_contact_forces", "Seed §4.2: D1 governs the contact forces", "Seed paper", false, s42_contact},
      {"seed.s42_d3_carbody", "Seed §4.2: D3 governs the car-body acceleration", "Seed paper", false, s42_carbody},
  };
}

}  // namespace viaduct::verification
