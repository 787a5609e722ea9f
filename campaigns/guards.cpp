#include "campaigns/guards.hpp"
#include "campaigns/case_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "input/json_input.hpp"
#include "engine/simulate.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

namespace {

// Whether some deck section lies in the middle half of a span, where the first modes of that span peak;
// sections near the supports alone see a fraction of the deck's acceleration.
bool section_in_a_middle_half(const Campaign& c) {
  double start = 0.0;
  for (double span : c.bridge.spans_m) {
    for (double x : c.outputs.sections_m)
      if (x >= start + 0.25 * span && x <= start + 0.75 * span) return true;
    start += span;
  }
  return false;
}

}  // namespace

json campaign_warnings(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *p.campaign;
  json out = json::array();
  std::set<std::string> seen;
  auto add = [&](const std::string& scope, const std::string& message) {
    if (seen.insert(message).second) out.push_back({{"scope", scope}, {"message", message}});
  };
  if (!section_in_a_middle_half(c))
    add("outputs",
        "/outputs/sections_m: no section lies in the middle half of a span, where the deck's first modes peak: "
        "the deck-acceleration and deflection verdicts may miss the deck's maximum (the default is every mid-span)");
  for (const auto& g : c.groups) {
    if (g.solver == GroupSolver::modal || g.speeds_m_per_s.empty()) continue;  // no FE time step or mesh
    for (const auto& t : g.trains) {
      PassageInput in;
      in.bridge = variant_bridge(c, g.variant);
      in.track = variant_track(c, g.variant);
      in.axles = t.axles;
      in.speed_m_per_s = g.speeds_m_per_s.back();
      const bool ia = g.solver == GroupSolver::interaction;
      in.solver = ia ? *c.interaction_solver : c.solver;
      if (ia) {
        in.train = t.multibody;
        in.interaction = true;
      }
      const PassageResult none;  // tensile contact is read from the cases below
      // An interaction group's step is /interaction_solver/dt_s: the key that sets it whether or not the file
      // has it, and the one the normalised campaign (what merge re-parses) always holds.
      for (const auto& w : passage_warnings(p.fe_of(g.variant), in, none, ia ? "/interaction_solver" : "/solver"))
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

std::map<std::string, CaseResult> rerun_governing_cases(const Prepared& p, const std::vector<Case>& cases, const json& summary) {
  std::map<std::string, CaseResult> out;
  for (const ConvergenceTarget& t : convergence_targets(summary)) {
    if (out.count(t.key)) continue;
    const auto it = std::find_if(cases.begin(), cases.end(), [&](const Case& cs) { return cs.key == t.key; });
    if (it != cases.end()) out.emplace(t.key, run_case(p, *it, true));
  }
  return out;
}

json convergence_check(const Prepared& p, const std::vector<Case>& cases, const json& summary,
                       const std::map<std::string, CaseResult>& governing) {
  const std::vector<ConvergenceTarget> targets = convergence_targets(summary);
  if (targets.empty()) return nullptr;

  // The refined campaign: every time step halved, bridge and rail elements halved (a halved element
  // still divides every span and the sleeper spacing into whole elements).
  Campaign fine = *p.campaign;
  fine.solver.dt_s /= 2;
  if (fine.interaction_solver) fine.interaction_solver->dt_s /= 2;
  fine.bridge.element_m /= 2;
  if (fine.track) fine.track->rail_elements_per_sleeper *= 2;
  for (auto& g : fine.groups) g.modal.steps_per_period *= 2;
  const std::unique_ptr<Prepared> refined = prepare(fine);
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
    const CaseResult r = run_case(*refined, *it);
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

}  // namespace viaduct::campaigns
