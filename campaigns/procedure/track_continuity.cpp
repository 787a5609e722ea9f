// Each deck of a viaduct in the chain against alone (campaigns/procedure/track_continuity.hpp).
#include "campaigns/procedure/track_continuity.hpp"

#include <cmath>
#include <optional>

#include "campaigns/cases/case_metrics.hpp"
#include "engine/structure.hpp"

namespace viaduct::campaigns {

using json = nlohmann::json;

json track_continuity_rerun(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *p.campaign;
  if (c.bridge.n_decks() < 2) return nullptr;
  const bool fe = std::any_of(c.groups.begin(), c.groups.end(), [](const TrainGroup& g) {
    return g.solver != GroupSolver::modal && g.run < 0 && !g.speeds_m_per_s.empty();
  });
  if (!fe) return nullptr;
  const std::vector<DeckExtent> decks = deck_extents(c.bridge);
  json out = json::array();
  for (int d = 0; d < static_cast<int>(decks.size()); ++d) {
    const DeckExtent& e = decks[static_cast<std::size_t>(d)];
    json entry = {{"deck", d + 1}, {"x_begin_m", e.x_begin_m}, {"x_end_m", e.x_end_m}};
    std::vector<double> line;
    for (double x : c.outputs.sections_m)
      if (deck_of(c.bridge, x) == d) line.push_back(x);
    // The deck's peak in the chain: the smooth-rail FE or interaction case with the largest a at its sections.
    const CaseResult* best = nullptr;
    double peak = 0.0, at_x = 0.0;
    for (const CaseResult& r : results) {
      if (r.status != "ok" || r.index < 0 || static_cast<std::size_t>(r.index) >= cases.size()) continue;
      const Case& k = cases[static_cast<std::size_t>(r.index)];
      const TrainGroup& g = c.groups[static_cast<std::size_t>(k.group)];
      if (g.solver == GroupSolver::modal || g.run >= 0 || g.variant != 0) continue;
      if (!(k.band < 0 || c.irregularities.band_sets[static_cast<std::size_t>(k.band)].smooth)) continue;
      for (double x : line)
        if (const auto v = stored_metric(r.metrics, metric_name::at_section(metric_name::deck_acceleration, x));
            v && std::isfinite(*v) && (!best || *v > peak))
          best = &r, peak = *v, at_x = x;
    }
    if (!best) {
      entry["status"] = "not_computed";
      entry["note"] = line.empty() ? "no section on the deck (outputs.sections_m)"
                                   : "no smooth-rail FE or interaction case with a deck acceleration at the deck's sections";
      out.push_back(std::move(entry));
      continue;
    }
    const Case& k = cases[static_cast<std::size_t>(best->index)];
    const TrainGroup& g = c.groups[static_cast<std::size_t>(k.group)];
    entry["case"] = k.key;
    entry["group"] = g.name;
    entry["train"] = g.trains[static_cast<std::size_t>(k.train)].name;
    entry["speed_kmh"] = k.speed_m_per_s * 3.6;
    entry["in_chain"] = {{"deck_acceleration_ms2", peak}, {"x_m", at_x}};
    // The same case over the deck alone: its sections from its own start; the chain's n0, n3 (so its
    // acceleration cut-off), time step and free vibration after the train.
    Campaign alone = c;
    alone.bridge = deck_alone(c.bridge, d);
    alone.outputs.sections_m.clear();
    for (double x : line) alone.outputs.sections_m.push_back(x - e.x_begin_m);
    if (static_cast<std::size_t>(d) < c.deck_n0_hz.size()) alone.deck_n0_hz = {c.deck_n0_hz[static_cast<std::size_t>(d)]};
    for (std::vector<double>& n0s : alone.variant_deck_n0_hz)  // each variant's, this deck's (as deck_n0_hz)
      if (static_cast<std::size_t>(d) < n0s.size()) n0s = {n0s[static_cast<std::size_t>(d)]};
    try {
      const std::unique_ptr<Prepared> q = prepare(alone);
      const CaseResult r = run_case(*q, k);
      if (r.status != "ok") throw std::runtime_error(r.message);
      std::optional<double> v;
      double x_alone = 0.0;
      for (double x : alone.outputs.sections_m)
        if (const auto a = stored_metric(r.metrics, metric_name::at_section(metric_name::deck_acceleration, x));
            a && std::isfinite(*a) && (!v || *a > *v))
          v = a, x_alone = x + e.x_begin_m;
      if (!v) throw std::runtime_error("no deck acceleration at the deck's sections");
      entry["alone"] = {{"deck_acceleration_ms2", *v}, {"x_m", x_alone}};
      entry["ratio_in_chain_to_alone"] = *v > 0 ? json(peak / *v) : json();
      entry["status"] = "info";
    } catch (const std::exception& ex) {
      entry["status"] = "failed";
      entry["note"] = std::string("the rerun over the deck alone failed: ") + ex.what();
    }
    out.push_back(std::move(entry));
  }
  return {{"status", "info"},
          {"note",
           "each deck's largest deck acceleration at its sections over the FE and interaction groups' smooth-rail cases "
           "in the chain, beside the same case (group, train, speed) rerun over the deck alone with the same solver, "
           "track (over the deck and the embankments at both ends), time step and cut-off: the difference is the "
           "neighbouring decks' and the track's coupling over the joints; informative, no verdict"},
          {"decks", out}};
}

}  // namespace viaduct::campaigns
