#include "campaigns/procedure/guards.hpp"
#include "campaigns/cases/case_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "input/json_input.hpp"
#include "eurocode/modal_solver.hpp"
#include "eurocode/speed_range.hpp"
#include "eurocode/trains.hpp"
#include "engine/beam.hpp"
#include "engine/modes.hpp"
#include "engine/simulate.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

namespace {}  // namespace

std::vector<int> spans_without_middle_section(const Campaign& c) {
  std::vector<int> out;
  const std::vector<double> starts = span_starts_m(c.bridge);  // a viaduct's joint gaps counted
  for (std::size_t i = 0; i < c.bridge.spans_m.size(); ++i) {
    const double span = c.bridge.spans_m[i], start = starts[i];
    const bool seen = std::any_of(c.outputs.sections_m.begin(), c.outputs.sections_m.end(),
                                  [&](double x) { return x >= start + 0.25 * span && x <= start + 0.75 * span; });
    if (!seen) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<UnseenBearingMode> unseen_bearing_modes(const Prepared& p) {
  const Campaign& c = *p.campaign;
  std::vector<UnseenBearingMode> out;
  std::vector<double> elastic;
  for (const BridgeSupport& s : c.bridge.supports)
    if (s.vertical.kind == SupportStiffness::Kind::elastic) elastic.push_back(s.x_m);
  if (elastic.empty() || c.outputs.sections_m.empty()) return out;
  eurocode::ModalBasisOptions bo;
  bo.damping_ratio = 0.0;
  bo.cutoff_hz = p.cutoff_of(0);
  const eurocode::ModalBasis basis = eurocode::build_modal_basis(p.bare_of(0), bo);
  auto w = [&](int k, double x) {
    return std::abs(beam_field_at(basis.beam, x, BeamField::displacement).evaluate(basis.shapes.col(k)));
  };
  for (int k = 0; k < basis.n_modes(); ++k) {
    double peak = 0.0, x_peak = 0.0;
    for (double x : basis.beam.node_x)
      if (const double a = w(k, x); a > peak) peak = a, x_peak = x;
    const bool at_bearing = std::any_of(elastic.begin(), elastic.end(),
                                        [&](double xs) { return std::abs(xs - x_peak) <= c.bridge.element_m * (1 + 1e-9); });
    double seen = 0.0;
    for (double x : c.outputs.sections_m) seen = std::max(seen, w(k, x));
    if (at_bearing && peak > 0 && seen < 0.5 * peak) out.push_back({k + 1, basis.frequencies_hz[k], x_peak, seen / peak});
  }
  return out;
}

std::vector<OverdampedMode> rayleigh_overdamped_modes(const Prepared& p) {
  const Campaign& c = *p.campaign;
  std::vector<OverdampedMode> out;
  std::set<int> variants;
  for (const TrainGroup& g : c.groups)
    if (g.solver != GroupSolver::modal && !g.speeds_m_per_s.empty()) variants.insert(g.variant);
  for (int v : variants) {
    // A viaduct (issue 39): each deck has its own fit (StructureModel::deck_rayleigh), so each deck alone
    // is looked at with its own α, β; one deck: the bridge itself.
    const int n_decks = c.bridge.n_decks();
    for (int d = 0; d < n_decks; ++d) {
      std::optional<StructureModel> alone;
      if (n_decks > 1)  // the variant's own deck (a bound)
        alone = StructureModel::build(deck_alone(modal_bridge(variant_bridge(c, v), variant_track(c, v)), d), std::nullopt);
      const StructureModel& bare = n_decks > 1 ? *alone : p.bare_of(v);
      const RayleighFit& fe = n_decks > 1 ? p.fe_of(v).deck_rayleigh().at(static_cast<std::size_t>(d)) : p.fe_of(v).rayleigh();
      const RayleighFit& own = bare.rayleigh();
      if (!(own.beta_s > 0) || !(fe.target_ratio > 0)) continue;
      eurocode::ModalBasisOptions bo;
      bo.damping_ratio = 0.0;
      bo.cutoff_hz = p.cutoff_of(v);
      const eurocode::ModalBasis basis = eurocode::build_modal_basis(bare, bo);
      for (int k = 0; k < basis.n_modes(); ++k) {
        // The deck's modal mass and stiffness φᵀM_Bφ, φᵀK_Bφ from the bare deck's own fit
        // φᵀCφ = α φᵀM_Bφ + β φᵀK_Bφ, then the FE model's α and β on them: ζ = φᵀCφ / (2ω), φᵀMφ = 1.
        const Eigen::VectorXd phi = basis.shapes.col(k);
        const double m_b = phi.dot(bare.bridge_mass() * phi);
        const double k_b = (phi.dot(bare.damping() * phi) - own.alpha_per_s * m_b) / own.beta_s;
        const double zeta = (fe.alpha_per_s * m_b + fe.beta_s * k_b) / (2.0 * basis.omega_rad_s[k]);
        if (zeta > rayleigh_overdamping_factor * fe.target_ratio)
          out.push_back({v, k + 1, basis.frequencies_hz[k], zeta, fe.target_ratio});
      }
    }
    // A deck with torsion (issue 40): the Rayleigh law fitted on bending modes damps a torsional mode ω of the
    // FE model by α/(2ω) + βω/2 too (C_φ = α M_φ + β K_φ, docs/engine.md): far below n0 that is more than ζ.
    // A viaduct: each deck alone under the same track, whose fit is the one the chain gives that deck's twist
    // (StructureModel::deck_rayleigh: each deck fitted as the single-deck bridge it would be).
    if (c.bridge.has_torsion())
      for (int d = 0; d < n_decks; ++d) {
        std::optional<StructureModel> alone;
        if (n_decks > 1) alone = StructureModel::build(deck_alone(p.fe_of(v).bridge_input(), d), p.fe_of(v).track_input());
        const StructureModel& m = n_decks > 1 ? *alone : p.fe_of(v);
        const RayleighFit& fe = m.rayleigh();
        const ModalResult modes = compute_modes(m.stiffness(), m.mass(), std::min(24, m.n_dofs() - 1));
        for (int k = 0; k < static_cast<int>(modes.frequencies_hz.size()) && modes.frequencies_hz[k] <= p.cutoff_of(v); ++k) {
          const Eigen::VectorXd phi = modes.shapes.col(k);
          if (!(phi.dot(m.deck_twist_mass() * phi) > 0.5)) continue;  // not a torsional mode
          const double w = 2 * M_PI * modes.frequencies_hz[k];
          const double zeta = fe.alpha_per_s / (2 * w) + fe.beta_s * w / 2;
          if (fe.target_ratio > 0 && zeta > rayleigh_overdamping_factor * fe.target_ratio)
            out.push_back({v, k + 1, modes.frequencies_hz[k], zeta, fe.target_ratio, true, n_decks > 1 ? d : -1});
        }
      }
  }
  return out;
}

// Long on purpose: one warning after another, each with its own clause and measured case; summary.json
// lists them in this order.
json campaign_warnings(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *p.campaign;
  json out = json::array();
  std::set<std::string> seen;
  auto add = [&](const std::string& scope, const std::string& message) {
    if (seen.insert(message).second) out.push_back({{"scope", scope}, {"message", message}});
  };
  const std::vector<int> unseen = spans_without_middle_section(c);
  const std::vector<double> starts = span_starts_m(c.bridge);
  for (std::size_t i = 0, u = 0; i < c.bridge.spans_m.size(); ++i) {
    if (u >= unseen.size() || unseen[u] != static_cast<int>(i)) continue;
    ++u;
    const double start = starts[i];
    add("outputs", "/outputs/sections_m: no section lies in the middle half of span " + std::to_string(i + 1) + " (" +
                       format_number(start) + " to " + format_number(start + c.bridge.spans_m[i]) +
                       " m), where its first modes peak: the deck acceleration cannot pass on sections that miss a "
                       "span's maximum (the default is every mid-span)");
  }
  // A real train's resonances are predicted from its load spectrum and the first mode only (the speed
  // refinement searches them and its curve's local maxima): a coarse series is said (practice ≤ 5 km/h,
  // fact sheet §2.3).
  for (const auto& g : c.groups) {
    if (g.run >= 0 || g.variant != 0 || g.speeds_m_per_s.size() < 2) continue;
    const bool real =
        std::any_of(g.trains.begin(), g.trains.end(), [](const TrainEntry& t) { return t.name.rfind("HSLM", 0) != 0; });
    double gap = 0.0;
    for (std::size_t i = 1; i < g.speeds_m_per_s.size(); ++i)
      gap = std::max(gap, (g.speeds_m_per_s[i] - g.speeds_m_per_s[i - 1]) * 3.6);
    if (real && gap > max_real_train_speed_step_kmh * (1 + 1e-9))
      add("trains/" + g.base_name, "/trains/" + std::to_string(g.source_index) + "/speeds: steps up to " + format_number(gap, 4) +
                                       " km/h for real trains, whose resonances are searched only at the local maxima of "
                                       "the speeds analysed and at the first mode's resonances with the peaks of their load "
                                       "spectra: analyse every 5 km/h or finer (practice; EN 1991-2 6.4.6.2 asks "
                                       "for smaller increments near resonant speeds)");
  }
  // A bare deck's end on an elastic bearing: each axle appears there from nowhere (no rail spreads it onto
  // the deck), a jolt of P over the end node's mass that the FE mesh decides (158 m/s² at x = 0 on 3.5e9
  // N/m, 177 filtered with the mesh and dt halved; the modal solver 5.6, the span 4.3).
  const bool fe_groups =
      std::any_of(c.groups.begin(), c.groups.end(), [](const TrainGroup& g) { return g.solver != GroupSolver::modal; });
  if (!c.track && fe_groups)
    for (const BridgeSupport& s : c.bridge.supports) {
      // The entry end (trains run from x = 0); where they leave, the same model converges (4.19 m/s² either mesh).
      if (s.x_m > 1e-9 || s.vertical.kind == SupportStiffness::Kind::rigid) continue;
      for (double x : c.outputs.sections_m)
        if (std::abs(x - s.x_m) <= c.bridge.element_m * (1 + 1e-9))
          add("outputs", "/outputs/sections_m: the section at x = " + format_number(x) +
                             " m lies over the elastic bearing where the trains enter a bare deck (x = " + format_number(s.x_m) +
                             " m), where every axle arrives from nowhere: its FE acceleration is a jolt "
                             "that the mesh decides, not the deck's response; model the track (\"track\"), or read the "
                             "deck acceleration one element or more inside the span");
    }
  for (const UnseenBearingMode& m : unseen_bearing_modes(p))
    add("outputs", "/outputs/sections_m: mode " + std::to_string(m.mode) + " (" + format_number(m.frequency_hz, 4) +
                       " Hz) moves the deck most over its elastic bearing at x = " + format_number(m.x_m) +
                       " m, and the sections see it at " + format_number(100 * m.seen, 3) +
                       " % of that: the deck acceleration cannot pass; add sections near the bearings (one element or "
                       "more inside the span where the trains enter)");
  for (const OverdampedMode& m : rayleigh_overdamped_modes(p))
    add("bridge",
        std::string("/bridge/rayleigh_modes: the FE model's Rayleigh damping gives ") +
            (m.deck >= 0 ? "deck " + std::to_string(m.deck + 1) + " (alone) " : std::string()) +
            (m.torsional ? "its torsional mode " : "mode ") + std::to_string(m.mode) + " (" + format_number(m.frequency_hz, 4) +
            " Hz" + (has_bounds(c) ? ", " + c.variants[static_cast<std::size_t>(m.variant)].name : std::string()) +
            ") ζ = " + format_number(100 * m.damping_ratio, 3) + " % for the bridge's " + format_number(100 * m.target_ratio, 3) +
            " %, above " + format_number(rayleigh_overdamping_factor, 2) +
            " × it, below the acceleration cut-off: its response is under-read and the FE deck acceleration "
            "cannot pass; " +
            (m.torsional
                 ? std::string("a deck with torsion: the FE groups' Rayleigh fit is on its bending modes (rayleigh_modes "
                               "counts those) and damps a torsional mode at ω by α/(2ω) + βω/2, more than ζ far below n0 "
                               "(issue 40); a modal group runs the torsional modes too, each with its one ζ per mode (the "
                               "group's modal.damping_ratio, the bridge's by default)")
                 : std::string("fit the damping at modes that bracket the kept ones (rayleigh_modes) or use the "
                               "modal solver (one ζ per mode)")));
  for (const auto& g : c.groups) {
    if (g.solver == GroupSolver::modal || g.speeds_m_per_s.empty()) continue;  // no FE time step or mesh
    for (const auto& t : g.trains) {
      PassageInput in;
      in.bridge = track_bridge(c, g.variant, g.loaded_track);
      in.track = variant_track(c, g.variant);
      in.axles = t.axles;
      in.speed_m_per_s = g.speeds_m_per_s.back();
      const bool ia = g.solver == GroupSolver::interaction;
      in.solver = case_solver(c, g, in.speed_m_per_s);
      if (ia) {
        in.train = t.multibody;
        in.interaction = true;
      }
      const PassageResult none;  // tensile contact is read from the cases below
      // An interaction group's step is /interaction_solver/dt_s: the key that sets it whether or not the file
      // has it, and the one the normalised campaign (what merge re-parses) always holds.
      for (const auto& w : passage_warnings(p.fe_of(g), in, none, ia ? "/interaction_solver" : "/solver"))
        add(g.name + "/" + t.name + (ia ? " at " + format_number(in.speed_m_per_s * 3.6) + " km/h" : ""), w);
    }
  }
  int n_tensile = 0;
  std::string first;
  for (const auto& r : results)
    for (const auto& [name, value] : r.metrics)
      if (name == metric_name::contact_loss && value > 0) {
        if (!n_tensile) first = r.key;
        ++n_tensile;
      }
  if (n_tensile)
    add(first, "tensile contact force in " + std::to_string(n_tensile) + " case(s) (contact_loss_cases, first " + first +
                   "): rigid contact would have separated");
  (void)cases;
  return out;
}

json failed_cases(const std::vector<CaseResult>& results) {
  json out = json::array();
  for (const auto& r : results)
    if (r.status != "ok") out.push_back({{"key", r.key}, {"status", r.status}, {"message", r.message}});
  return out;
}

namespace {
// A check whose value is one case's metric, and that case (the governing cell's largest realisation).
struct ConvergenceTarget {
  std::string check, key, metric;
};

// The verdicts whose value is a case's metric: the deck acceleration (summary governing.overall) and the
// car-body comfort (its governing cell's largest realisation of the vehicle's acceleration). The LM71
// deflection and rotation checks are static, the Eq. 6.15 factors information: nothing to rerun.
std::vector<ConvergenceTarget> convergence_targets(const json& summary) {
  std::vector<ConvergenceTarget> out;
  const json& gov = summary.at("governing").at("overall");
  if (gov.is_object() && gov.contains("case")) out.push_back({"deck_acceleration", gov.at("case"), gov.at("metric")});
  for (const auto& v : summary.value("verdicts", json::array())) {
    if (v.value("id", "") != "passenger_comfort" || !v.contains("governing") || !v["governing"].is_object()) continue;
    const json& g = v["governing"];
    if (!g.contains("vehicle") || !g["vehicle"].is_number() || !g.contains("train") || !g["train"].is_string()) continue;
    const std::string cell = g["train"];  // "<group>/<train>/<band>"
    const std::string metric = metric_name::at_vehicle(metric_name::body_acceleration, g["vehicle"].get<int>());
    for (const auto& c : summary.value("cells", json::array())) {
      if (c.value("group", "") + "/" + c.value("train", "") + "/" + c.value("band", "") != cell) continue;
      if (std::abs(c.value("speed_kmh", -1.0) - g.value("speed_kmh", -2.0)) > 1e-9) continue;
      const json& m = c.contains("metrics") ? c["metrics"] : json();
      if (m.is_object() && m.contains(metric) && m[metric].contains("max_case"))
        out.push_back({"passenger_comfort", m[metric]["max_case"], metric});
    }
  }
  return out;
}
}  // namespace

namespace {
// The targets' cases, each once, in the targets' order.
std::vector<Case> target_cases(const std::vector<ConvergenceTarget>& targets, const std::vector<Case>& cases) {
  std::vector<Case> out;
  for (const ConvergenceTarget& t : targets) {
    if (std::any_of(out.begin(), out.end(), [&](const Case& cs) { return cs.key == t.key; })) continue;
    const auto it = std::find_if(cases.begin(), cases.end(), [&](const Case& cs) { return cs.key == t.key; });
    if (it != cases.end()) out.push_back(*it);
  }
  return out;
}
// The cases run in blocks (issue 41: two governing cases of one train and speed share a time loop), by key.
std::map<std::string, CaseResult> run_by_key(const Prepared& p, const std::vector<Case>& todo, bool keep_history) {
  std::map<std::string, CaseResult> out;
  std::vector<CaseResult> r = run_cases_in_blocks(p, todo, keep_history);
  for (std::size_t k = 0; k < todo.size(); ++k) out.emplace(todo[k].key, std::move(r[k]));
  return out;
}
}  // namespace

std::map<std::string, CaseResult> rerun_governing_cases(const Prepared& p, const std::vector<Case>& cases, const json& summary) {
  return run_by_key(p, target_cases(convergence_targets(summary), cases), true);
}

// The refined campaign: every time step halved, bridge and rail elements halved (a halved element still
// divides every span and the sleeper spacing into whole elements).
static Campaign refined_campaign(const Campaign& c) {
  Campaign fine = c;
  fine.solver.dt_s /= 2;
  if (fine.interaction_solver) fine.interaction_solver->dt_s /= 2;
  fine.interaction_step_m /= 2;  // an automatic interaction step is halved at every speed
  fine.bridge.element_m /= 2;
  if (fine.track) fine.track->rail_elements_per_sleeper *= 2;
  for (auto& g : fine.groups) g.modal.steps_per_period *= 2;
  return fine;
}

ConvergenceReruns convergence_reruns(const Prepared& p, const std::vector<Case>& cases, const json& summary) {
  ConvergenceReruns out;
  const std::vector<ConvergenceTarget> targets = convergence_targets(summary);
  if (targets.empty()) return out;
  const std::vector<Case> todo = target_cases(targets, cases);
  out.fine = std::make_unique<Campaign>(refined_campaign(*p.campaign));
  out.refined = prepare(*out.fine);
  out.results = run_by_key(*out.refined, todo, false);
  out.done = true;
  return out;
}

json convergence_check(const Prepared& p, const std::vector<Case>& cases, const json& summary,
                       const std::map<std::string, CaseResult>& governing, const ConvergenceReruns* reruns) {
  const std::vector<ConvergenceTarget> targets = convergence_targets(summary);
  if (targets.empty()) return nullptr;
  ConvergenceReruns own;
  if (!reruns || !reruns->done) {
    own = convergence_reruns(p, cases, summary);
    reruns = &own;
  }
  const Campaign& fine = *reruns->fine;
  json j = {{"dt_s", p.campaign->solver.dt_s},
            {"refined_dt_s", fine.solver.dt_s},
            {"element_m", p.campaign->bridge.element_m},
            {"refined_element_m", fine.bridge.element_m},
            {"tolerance", convergence_tolerance}};
  if (p.campaign->interaction_solver) {
    j["interaction_dt_s"] = p.campaign->interaction_solver->dt_s;
    j["refined_interaction_dt_s"] = fine.interaction_solver->dt_s;
  }
  if (p.campaign->track) {
    j["rail_element_m"] = p.campaign->track->sleeper_spacing_m / p.campaign->track->rail_elements_per_sleeper;
    j["refined_rail_element_m"] = fine.track->sleeper_spacing_m / fine.track->rail_elements_per_sleeper;
  }
  json checks = json::array();
  bool all_converged = true;
  for (const ConvergenceTarget& t : targets) {
    const auto it = std::find_if(cases.begin(), cases.end(), [&](const Case& cs) { return cs.key == t.key; });
    if (it == cases.end()) continue;
    // The unrefined run: the governing rerun (the stored row, bit for bit, independent of the store).
    const auto g = governing.find(t.key);
    const CaseResult base = g != governing.end() ? g->second : run_case(p, *it);
    const CaseResult& r = reruns->results.at(t.key);
    auto value_of = [&](const CaseResult& res) -> std::optional<double> {
      for (const auto& [name, v] : res.metrics)
        if (name == t.metric) return v;
      return std::nullopt;
    };
    json c = {{"check", t.check}, {"case", t.key}, {"metric", t.metric}};
    const auto v0 = value_of(base), v1 = value_of(r);
    if (r.status != "ok" || !v0 || !v1) {
      c["status"] = r.status;
      c["message"] = r.message;
      c["converged"] = false;
    } else {
      c["status"] = "ok";
      c["value"] = *v0;
      c["refined_value"] = *v1;
      const double change = *v0 != 0 ? (*v1 - *v0) / std::abs(*v0) : (*v1 == 0 ? 0.0 : INFINITY);
      c["relative_change"] = change;
      c["converged"] = std::abs(change) <= convergence_tolerance;
    }
    all_converged = all_converged && c["converged"].get<bool>();
    checks.push_back(c);
  }
  if (checks.empty()) return nullptr;
  // The first (the deck acceleration's) at the top level, as before issue 19; every check in "checks".
  for (const char* k : {"case", "metric", "status", "message", "value", "refined_value", "relative_change"})
    if (checks[0].contains(k)) j[k] = checks[0][k];
  j["converged"] = all_converged;
  j["checks"] = checks;
  return j;
}
std::optional<double> checked_peak(const Prepared& p, const Case& k, const CaseResult& r, const std::string& check) {
  std::optional<double> out;
  if (r.status != "ok") return out;
  const TrainModel* mb = check == "passenger_comfort" ? p.multibody[k.group][k.train].get() : nullptr;
  for (const auto& [name, v] : r.metrics) {
    if (!std::isfinite(v)) continue;
    bool counts = false;
    if (check == "deck_acceleration") {
      counts = parse_metric_name(name).metric == metric_name::deck_acceleration;
    } else if (mb) {
      const MetricLocation m = parse_metric_name(name);
      counts = m.metric == metric_name::body_acceleration && m.vehicle &&
               mb->vehicles().at(static_cast<std::size_t>(*m.vehicle)).role == VehicleRole::passenger;
    }
    if (counts) out = std::max(out.value_or(v), v);
  }
  return out;
}

std::optional<DeckAccelerationPeak> deck_acceleration_peak(const Campaign& c, const CaseResult& r, int d) {
  std::optional<DeckAccelerationPeak> out;
  if (r.status != "ok") return out;
  for (const auto& [name, value] : r.metrics) {
    const MetricLocation m = parse_metric_name(name);
    if (m.metric != metric_name::deck_acceleration || !std::isfinite(value)) continue;
    if (d >= 0 && !(m.x_m && deck_of(c.bridge, *m.x_m) == d)) continue;
    if (!out || value > out->value) out = DeckAccelerationPeak{value, m.x_m};
  }
  return out;
}

// The FE (moving-force or interaction) nominal case with the largest deck acceleration at the sections on deck d
// (d < 0: every section), and that value; nullptr without one.
static std::pair<const CaseResult*, double> largest_fe_case(const Campaign& c, const std::vector<Case>& cases,
                                                            const std::vector<CaseResult>& results, int d) {
  const CaseResult* best = nullptr;
  double top = -1.0;
  for (const CaseResult& r : results) {
    if (r.index < 0 || static_cast<std::size_t>(r.index) >= cases.size()) continue;
    const TrainGroup& g = c.groups[static_cast<std::size_t>(cases[static_cast<std::size_t>(r.index)].group)];
    if (g.solver == GroupSolver::modal || g.run >= 0) continue;
    if (const auto pk = deck_acceleration_peak(c, r, d); pk && pk->value > top) top = pk->value, best = &r;
  }
  return {best, top};
}

// A viaduct (issue 39): each deck's largest FE case at its own sections, rerun with the bracketing fit (the
// campaign's largest may stand on another deck, whose damping is not this one's), read on the deck's sections;
// a case that tops several decks runs once.
static json deck_damping_brackets(const Prepared& q, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *q.campaign;
  json out = json::array();
  std::map<int, CaseResult> rerun;
  for (int d = 0; d < c.bridge.n_decks(); ++d) {
    const auto [best, top] = largest_fe_case(c, cases, results, d);
    if (!best) continue;
    json e = {{"deck", d + 1}, {"case", cases[static_cast<std::size_t>(best->index)].key}, {"value", top}};
    if (!rerun.count(best->index)) rerun.emplace(best->index, run_case(q, cases[static_cast<std::size_t>(best->index)]));
    const CaseResult& r = rerun.at(best->index);
    e["status"] = r.status;
    if (r.status != "ok") e["message"] = r.message;
    if (const auto pk = deck_acceleration_peak(c, r, d)) {
      e["refined_value"] = pk->value;
      e["relative_change"] = top > 0 ? (pk->value - top) / top : 0.0;
    }
    out.push_back(e);
  }
  return out;
}

json damping_bracket_rerun(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *p.campaign;
  const auto [best, top] = largest_fe_case(c, cases, results, -1);
  if (!best) return nullptr;
  const Case& k = cases[static_cast<std::size_t>(best->index)];
  const int variant = c.groups[static_cast<std::size_t>(k.group)].variant;
  eurocode::ModalBasisOptions bo;
  bo.damping_ratio = 0.0;
  bo.cutoff_hz = p.cutoff_of(variant);
  int kept = 0;
  const StructureModel& bare = p.bare_of(variant);
  if (bare.n_decks() < 2) kept = eurocode::build_modal_basis(bare, bo).n_modes();
  for (int d = 0; bare.n_decks() > 1 && d < bare.n_decks(); ++d)  // a viaduct: each deck's own fit (issue 39)
    kept = std::max(
        kept, eurocode::build_modal_basis(StructureModel::build(deck_alone(bare.bridge_input(), d), std::nullopt), bo).n_modes());
  if (!(c.bridge.largest_damping_ratio() > 0) || kept <= c.bridge.rayleigh_mode_j) return nullptr;
  Campaign bracket = c;
  bracket.bridge.rayleigh_mode_i = 1;
  bracket.bridge.rayleigh_mode_j = kept;
  json j = {{"rayleigh_modes", {c.bridge.rayleigh_mode_i, c.bridge.rayleigh_mode_j}},
            {"bracketing_rayleigh_modes", {1, kept}},
            {"case", k.key},
            {"value", top},
            {"tolerance", convergence_tolerance}};
  std::optional<double> v;
  std::unique_ptr<Prepared> q;
  try {
    q = prepare(bracket);
    const CaseResult r = run_case(*q, k);
    j["status"] = r.status;
    if (r.status != "ok") j["message"] = r.message;
    v = checked_peak(*q, k, r, "deck_acceleration");
  } catch (const std::exception& e) {  // the fit finds fewer bridge modes in the track model than asked
    j["status"] = "failed";
    j["message"] = e.what();
  }
  if (v) {
    j["refined_value"] = *v;
    j["relative_change"] = top > 0 ? (*v - top) / top : 0.0;
  }
  if (q && c.bridge.n_decks() > 1) j["decks"] = deck_damping_brackets(*q, cases, results);
  return j;
}

json damping_bracket_check(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                           double verdict_value, double limit, const json* rerun) {
  json j = rerun ? *rerun : damping_bracket_rerun(p, cases, results);
  if (!j.is_object()) return j;
  // Within the tolerance of the larger of its case's value and `against`, and not above the limit.
  auto resolved = [&](const json& e, double against) {
    return e.contains("refined_value") &&
           e["refined_value"].get<double>() <= std::max(e["value"].get<double>(), against) * (1 + convergence_tolerance) &&
           !(e["refined_value"].get<double>() > limit);
  };
  j["resolved"] = resolved(j, verdict_value);
  // A viaduct (issue 39): each deck's own largest FE case too, against its own value (the deck's verdict is its
  // own; another deck's larger value says nothing of this deck's damping); the first deck not resolved is named.
  if (j.contains("decks"))
    for (json& e : j["decks"]) {
      e["resolved"] = resolved(e, 0.0);
      if (!e["resolved"].get<bool>() && j["resolved"].get<bool>()) {
        j["resolved"] = false;
        j["unresolved_deck"] = e;
      }
    }
  return j;
}

// The deck points the coverage rerun reads: every bridge node but those over rigid vertical supports (the
// deck does not move there) and, on a bare deck, those within an element of an elastic bearing where the
// trains enter (each axle arrives there from nowhere: a jolt the FE mesh decides, 67 and 13 m/s² at 0 and
// 0.5 m beside the span's 10.7; campaign_warnings names sections there), thinned to at most
// max_coverage_sections evenly.
static std::vector<double> coverage_sections(const Campaign& c) {
  const BridgeInput& bridge = c.bridge;
  std::vector<double> rigid;
  bool entry_bearing = false;  // a bare deck on an elastic bearing at x = 0
  for (const BridgeSupport& s : supports_of(bridge)) {
    if (s.vertical.kind == SupportStiffness::Kind::rigid) rigid.push_back(s.x_m);
    else if (!c.track && s.x_m <= 1e-9) entry_bearing = true;
  }
  std::vector<double> xs;
  for (double x : bridge_node_positions(bridge))
    if (std::none_of(rigid.begin(), rigid.end(), [&](double r) { return std::abs(r - x) < 1e-9 * (1 + std::abs(x)); }) &&
        !(entry_bearing && x <= bridge.element_m * (1 + 1e-9)))
      xs.push_back(x);
  const std::size_t stride = (xs.size() + max_coverage_sections - 1) / max_coverage_sections;
  std::vector<double> out;
  for (std::size_t i = 0; i < xs.size(); i += std::max<std::size_t>(1, stride)) out.push_back(xs[i]);
  return out;
}

json section_coverage_rerun(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *p.campaign;
  // Each group's case with the largest deck acceleration at the campaign's sections (sampled runs excluded:
  // their bridge differs from run to run); on a viaduct each group's on every deck (issue 39: another deck's
  // peak between its sections is its own case's, which the group's largest elsewhere does not show).
  const int n_decks = c.bridge.n_decks() > 1 ? c.bridge.n_decks() : 0;
  std::map<std::pair<int, int>, std::pair<double, const CaseResult*>> top;  // (group, deck or -1)
  for (const CaseResult& r : results) {
    if (r.index < 0 || static_cast<std::size_t>(r.index) >= cases.size()) continue;
    const Case& k = cases[static_cast<std::size_t>(r.index)];
    if (c.groups[static_cast<std::size_t>(k.group)].run >= 0) continue;
    for (int d = n_decks > 0 ? 0 : -1; d < std::max(n_decks, 0); ++d) {
      const auto pk = deck_acceleration_peak(c, r, d);
      const std::pair<int, int> key{k.group, d};
      if (pk && (!top.count(key) || pk->value > top[key].first)) top[key] = {pk->value, &r};
    }
  }
  if (top.empty()) return nullptr;
  Campaign everywhere = c;
  everywhere.outputs.sections_m = coverage_sections(c);
  json j = {{"sections", everywhere.outputs.sections_m.size()}, {"tolerance", section_tolerance}, {"cases", json::array()}};
  std::unique_ptr<Prepared> q;
  try {
    q = prepare(everywhere);
  } catch (const std::exception& e) {
    j["status"] = "failed";
    j["message"] = e.what();
    j["resolved"] = false;
    return j;
  }
  std::map<int, CaseResult> rerun;  // by case index: a case that tops several decks runs once
  for (const auto& [key, best] : top) {
    const auto [group, deck] = key;
    const Case& k = cases[static_cast<std::size_t>(best.second->index)];
    json e = {{"group", c.groups[static_cast<std::size_t>(group)].name}, {"case", k.key}, {"value", best.first}};
    if (deck >= 0) e["deck"] = deck + 1;
    if (!rerun.count(best.second->index)) rerun.emplace(best.second->index, run_case(*q, k));
    const CaseResult& r = rerun.at(best.second->index);
    e["status"] = r.status;
    if (r.status != "ok") e["message"] = r.message;
    // The largest deck acceleration over the deck (a viaduct's: this deck's nodes) and where.
    if (const auto pk = deck_acceleration_peak(c, r, deck)) {
      e["refined_value"] = pk->value;
      if (pk->x_m) e["x_m"] = *pk->x_m;
      e["relative_change"] = best.first > 0 ? (pk->value - best.first) / best.first : 0.0;
    }
    // Its value decides the statistic itself where the case is the smooth rail (or the modal solver's), or
    // the statistic is the maximum: above the limit there, the check fails.
    const bool smooth =
        k.band < 0 || c.irregularities.band_sets.empty() || c.irregularities.band_sets[static_cast<std::size_t>(k.band)].smooth;
    e["decisive"] = smooth || c.checks.statistic.kind == Statistic::Kind::max;
    j["cases"].push_back(e);
  }
  return j;
}

json section_coverage_check(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results,
                            double verdict_value, double limit, const json* rerun) {
  json j = rerun ? *rerun : section_coverage_rerun(p, cases, results);
  if (!j.is_object() || j.contains("status")) return j;  // null, or the models failed (resolved false)
  bool resolved = true;
  for (json& e : j["cases"]) {
    bool ok = false;
    if (e.contains("refined_value")) {
      const double v = e["refined_value"].get<double>();
      // A group far below the verdict cannot change it by its sections (ICE 2 at 0.48 m/s² beside HSLM's 3.25).
      ok = v <= std::max(e["value"].get<double>(), verdict_value) * (1 + section_tolerance) && !(v > limit);
    }
    e["resolved"] = ok;
    resolved = resolved && ok;
  }
  j["resolved"] = resolved;
  return j;
}

}  // namespace viaduct::campaigns
