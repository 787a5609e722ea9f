#include "campaigns/procedure/scope.hpp"

#include "campaigns/cases/case_metrics.hpp"
#include "engine/passage.hpp"
#include "engine/structure.hpp"
#include "engine/sparse_ldlt.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/speed_range.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace viaduct::campaigns {

// The HSLM-A trains of A1 … A10 that no group runs, when some group runs one ("" when none or all run).
std::string missing_hslm_a(const Campaign& c) {
  std::set<std::string> run;
  for (const TrainGroup& g : c.groups)
    for (const TrainEntry& t : g.trains)
      if (t.name.rfind("HSLM-A", 0) == 0) run.insert(t.name);
  if (run.empty()) return "";
  std::string missing;
  for (int i = 1; i <= 10; ++i)
    if (!run.count("HSLM-A" + std::to_string(i))) missing += (missing.empty() ? "" : ", ") + ("A" + std::to_string(i));
  return missing;
}

double short_simple_span_m(const Campaign& c) {
  // A viaduct (issue 39): any deck of a single span under 7 m (each deck is a bridge of its own).
  for (int d = 0; d < c.bridge.n_decks(); ++d) {
    const BridgeInput one = c.bridge.n_decks() > 1 ? deck_alone(c.bridge, d) : c.bridge;
    if (one.spans_m.size() == 1 && one.spans_m[0] < 7.0) return one.spans_m[0];  // EN 1991-2 Table 6.4
  }
  return 0.0;
}

bool short_span_under_hslm_a(const Campaign& c) {
  bool hslm_a = false;
  for (const TrainGroup& g : c.groups)
    for (const TrainEntry& t : g.trains) hslm_a = hslm_a || t.name.rfind("HSLM-A", 0) == 0;
  return hslm_a && short_simple_span_m(c) > 0.0;  // EN 1991-2 Table 6.4
}

std::string damping_above_table_6_6(const Campaign& c, nlohmann::json* groups, bool unsourced_only, int only_deck) {
  std::string above;
  const int n_decks = c.bridge.n_decks();
  for (const TrainGroup& g : c.groups) {
    if (g.run >= 0 || g.speeds_m_per_s.empty()) continue;
    const auto kind = g.solver == GroupSolver::interaction ? eurocode::AnalysisKind::vehicle_bridge_interaction
                                                           : eurocode::AnalysisKind::moving_force;
    const BridgeInput bridge = variant_bridge(c, g.variant);
    // A viaduct's decks each with their own ratio, row, spans and source (issue 39); one deck: the bridge.
    for (int d = 0; d < n_decks; ++d) {
      if (only_deck >= 0 && d != only_deck) continue;
      const std::size_t i = static_cast<std::size_t>(d);
      const double zeta = g.solver != GroupSolver::modal        ? bridge.damping_ratio_of_deck(d)
                          : g.modal.deck_damping_ratios.empty() ? g.modal.damping_ratio
                                                                : g.modal.deck_damping_ratios.at(i);
      const double bound = eurocode::max_damping_without_source(
          bridge_type_of_deck(c, d), n_decks > 1 ? deck_alone(c.bridge, d).spans_m : c.bridge.spans_m, kind);
      if (groups) {
        groups->push_back({{"group", g.name}, {"damping_ratio", zeta}, {"max_without_source", bound}});
        if (n_decks > 1) groups->back()["deck"] = d + 1;
      }
      if (unsourced_only && !damping_source_of_deck(c, d).empty()) continue;
      const std::string who = g.base_name + (n_decks > 1 ? " deck " + std::to_string(d + 1) : std::string()) + " ";
      if (zeta > bound * (1.0 + 1e-9) && above.find(who) == std::string::npos)
        above += (above.empty() ? "" : "; ") + who + "ζ = " + label(100.0 * zeta) + " % > " + label(100.0 * bound) + " %";
    }
  }
  return above;
}

std::vector<std::string> checks_it_cannot_make(const Campaign& c) {
  std::vector<std::string> out;
  const bool interaction =
      std::any_of(c.groups.begin(), c.groups.end(), [](const TrainGroup& g) { return g.solver == GroupSolver::interaction; });
  if (!interaction)
    out.push_back(
        "passenger_comfort: no group runs the interaction solver (no car body); add a real passenger train "
        "with \"interaction\": true on a track model");
  if (!c.checks.line_speed_m_per_s && !c.speeds_line_speed_m_per_s)
    out.push_back("speed_range: no line speed; give checks.line_speed_kmh");
  if (const std::string above = damping_above_table_6_6(c, nullptr, true); !above.empty())
    out.push_back("deck_acceleration: damping above EN 1991-2 Table 6.6 + Δζ (" + above + "); give bridge.damping_source" +
                  (c.bridge.n_decks() > 1 ? " or the deck's own (bridge.decks[d].damping_source)" : ""));
  if (const std::string missing = missing_hslm_a(c); !missing.empty())
    out.push_back("deck_acceleration: HSLM-A without " + missing + " (EN 1991-2 Table 6.4: all ten)");
  if (c.bridge.n_decks() > 1) {  // a viaduct (issue 39, docs/campaign.md "Viaducts")
    if (!c.checks.limits.deck_end_displacement_m)
      out.push_back(
          "bridge/joint*/deck_end_displacement_between_decks, bridge/deck*/deck_end_displacement_abutment: EN 1991-2 "
          "6.5.4.5.2 has no default limit; give "
          "limits.deck_end_displacement_m with its source");
  }
  if (c.bridge.has_lateral()) {  // EN 1990 A2.4.4.2.4 (issue 40): limits without a default, actions without one
    const eurocode::DesignLimits& l = c.checks.limits;
    if (!l.lateral_frequency_hz)
      out.push_back(
          "lateral_frequency: EN 1990 A2.4.4.2.4(3) has no confirmed limit; give limits.lateral_frequency_hz with its source");
    if (c.checks.lateral_actions.empty())
      out.push_back(
          "transverse_deflection: no lateral action; give checks.lateral_actions (nosing, wind, centrifugal) with sources");
    else if (!l.transverse_angle_rad ||
             !(c.bridge.n_decks() > 1 ? l.transverse_radius_multi_deck_m : l.transverse_radius_single_deck_m))
      out.push_back(
          std::string(
              "transverse_angle_* / transverse_radius: Table A2.8 has no confirmed values; give limits.transverse_angle_rad "
              "and limits.") +
          (c.bridge.n_decks() > 1 ? "transverse_radius_multi_deck_m" : "transverse_radius_single_deck_m") +
          " with their sources");
  }
  if (short_span_under_hslm_a(c))
    out.push_back("deck_acceleration: a simple span under 7 m is checked with HSLM-B (EN 1991-2 Table 6.4), not in the library");
  return out;
}

}  // namespace viaduct::campaigns
