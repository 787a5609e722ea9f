#include "campaigns/guards.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/json_input.hpp"
#include "engine/simulate.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

json campaign_warnings(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *p.campaign;
  json out = json::array();
  std::set<std::string> seen;
  auto add = [&](const std::string& scope, const std::string& message) {
    if (seen.insert(message).second) out.push_back({{"scope", scope}, {"message", message}});
  };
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
      for (const auto& w : passage_warnings(p.fe_of(g.variant), in, none))
        add(g.name + "/" + t.name + (ia ? " at " + format_number(in.speed_m_per_s * 3.6) + " km/h" : ""), w);
    }
  }
  int n_tensile = 0;
  std::string first;
  for (const auto& r : results)
    for (const auto& [name, value] : r.metrics)
      if (name == "contact_loss" && value > 0) {
        if (!n_tensile) first = r.key;
        ++n_tensile;
      }
  if (n_tensile)
    add(first, "tensile contact force in " + std::to_string(n_tensile) +
                   " case(s) (contact_loss_cases, first " + first + "): rigid contact would have separated");
  (void)cases;
  return out;
}

json failed_cases(const std::vector<CaseResult>& results) {
  json out = json::array();
  for (const auto& r : results)
    if (r.status != "ok") out.push_back({{"key", r.key}, {"status", r.status}, {"message", r.message}});
  return out;
}

json convergence_check(const Prepared& p, const std::vector<Case>& cases, const json& summary) {
  const json& gov = summary.at("governing").at("overall");
  if (gov.is_null()) return nullptr;
  const std::string key = gov.at("case").get<std::string>(), metric = gov.at("metric").get<std::string>();
  const auto it = std::find_if(cases.begin(), cases.end(), [&](const Case& cs) { return cs.key == key; });
  if (it == cases.end()) return nullptr;

  // The refined campaign: every time step halved, bridge and rail elements halved (a halved element
  // still divides every span and the sleeper spacing into whole elements).
  Campaign fine = *p.campaign;
  fine.solver.dt_s /= 2;
  if (fine.interaction_solver) fine.interaction_solver->dt_s /= 2;
  fine.bridge.element_m /= 2;
  if (fine.track) fine.track->rail_elements_per_sleeper *= 2;
  for (auto& g : fine.groups) g.modal.steps_per_period *= 2;
  const std::unique_ptr<Prepared> refined = prepare(fine);
  const CaseResult base = [&] {
    CaseResult r = run_case(p, *it);  // the stored row is the same, bit for bit; rerun for independence of the store
    return r;
  }();
  const CaseResult r = run_case(*refined, *it);
  auto value_of = [&](const CaseResult& res) -> std::optional<double> {
    for (const auto& [name, v] : res.metrics)
      if (name == metric) return v;
    return std::nullopt;
  };
  json j = {{"case", key},
            {"metric", metric},
            {"dt_s", p.campaign->solver.dt_s},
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
  const auto v0 = value_of(base), v1 = value_of(r);
  if (r.status != "ok" || !v0 || !v1) {
    j["status"] = r.status;
    j["message"] = r.message;
    j["converged"] = false;
    return j;
  }
  j["status"] = "ok";
  j["value"] = *v0;
  j["refined_value"] = *v1;
  const double change = *v0 != 0 ? (*v1 - *v0) / std::abs(*v0) : (*v1 == 0 ? 0.0 : INFINITY);
  j["relative_change"] = change;
  j["converged"] = std::abs(change) <= convergence_tolerance;
  return j;
}

}  // namespace viaduct::campaigns
