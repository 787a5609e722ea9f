#pragma once
// The checks a deck with torsion makes beyond the planar ones (issue 40, docs/eurocode.md "Deck twist"):
//   * deck_twist, EN 1990 A2.4.4.2.2: the twist t of the rails over 3 m, s·|φ(x + 3) − φ(x)| (s the gauge),
//     under LM71 × Φ × α (SW/0 on a continuous deck, SW/2 under heavy traffic) on the tracks that give the
//     worst effect, against t1 4.5 / t2 3.0 / t3 1.5 mm/3m by the line speed (V ≤ 120 / ≤ 200 / > 200 km/h);
//   * deck_twist_total where checks.track_twist_mm_per_3m gives the track's own twist: that plus t against
//     tT = 7.5 mm/3m;
//   * torsional_frequency, EN 1991-2 Fig. 6.9: the lowest torsional frequency n_T against 1.2 n0 (info: the
//     chart's box; a campaign with torsion makes the dynamic analysis including torsion either way).
// A viaduct: deck_twist (deck_twist_total) the worst over its decks, torsional_frequency the chain's, and each
// deck's alone beside them, "bridge/deck<d>/deck_twist" ("…/deck_twist_total") and
// "bridge/deck<d>/torsional_frequency" (the deck alone under the track against its own n0).
// Static: on each bare deck alone (fork supports, no track model: the loads stand on the deck at e), by
// influence lines of the twist over every 3 m window from a unit load at every node.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/cases/cases.hpp"
#include "eurocode/checks.hpp"
#include "eurocode/static_load_models.hpp"

namespace viaduct::campaigns {

// Empty for a planar deck (deck_twist stays not_checkable_in_planar_model).
std::vector<eurocode::Verdict> torsion_verdicts(const Prepared& p);

// deck_twist_dynamic, EN 1990 A2.4.4.2.2 (the twist "from the dynamic analysis where it applies"): the
// largest statistic over the cells of the FE and interaction groups' deck_twist_m (the rails' twist over
// 3 m under the loaded track, w + e·φ at the two rails, max over the passage and the deck: the real trains
// and HSLM as run, neither Φ nor α), against the same t1 / t2 / t3 as deck_twist.
eurocode::Verdict dynamic_twist_verdict(const Prepared& p, double twist_m, std::optional<eurocode::GoverningCase> governing);
// The same check where no FE or interaction case recorded the twist (a campaign of modal groups only, which do
// not record it): not_checked, naming what would make it (EN 1990 A2.4.4.2.2(1): LM71 × Φ × α and HSLM).
eurocode::Verdict dynamic_twist_not_checked(const Prepared& p);
// The HSLM trains (EN 1990 A2.4.4.2.2(1) names HSLM beside LM71) that a modal group runs at a speed no FE or
// interaction group runs them at (modal cases record no twist): ", "-separated in the campaign's order, empty
// when every HSLM train's speeds are run in an FE or interaction group too.
// A dynamic twist that passes without them is incomplete: it rests on the other trains alone (a deck's
// torsional resonance under HSLM-A1 read 0.53 mm/3m on the FE model, examples/double_track_torsion.json).
std::string hslm_trains_without_twist(const Campaign& c);
// deck_twist_dynamic made incomplete (with the reason, and a warning in `summary`'s "warnings") where it
// passes and hslm_trains_without_twist names trains; a fail or not_checked is left as it is.
void require_hslm_twist(const Campaign& c, eurocode::Verdict& v, nlohmann::json& summary);

// EN 1990 A2.4.4.2.3(1) on a deck with torsion (issue 40): the deflection "along any track" is w + e·φ under
// the loaded track, LM71 × Φ × α on one track at a time (as the planar check loads one). Replaces the value
// of each single deck's "bridge/vertical_deflection" ("bridge@<variant>/…") by the worst over the tracks and
// the deck's nodes where it is larger (the bare deck's bending is the planar check's: uncoupled from the
// twist); on a viaduct each deck's "bridge/deck<d>/vertical_deflection" the same way, the deck alone under
// its own Φ (lm71_viaduct_checks'); a planar deck is left as it is.
void deflection_under_tracks(const Prepared& p, std::vector<eurocode::Verdict>& verdicts);

// The largest twist over 3 m (mm/3m) of one bare deck with torsion under `load` (× α where classified) on a
// line at eccentricity e_m, without Φ; the window's start in x_m. Exposed for tests and `viaduct verify`.
struct TwistPeak {
  double twist_mm_per_3m = 0.0;
  double x_m = 0.0;  // the window [x, x + 3 m]
};
TwistPeak deck_twist_peak(const BridgeInput& deck, double e_m, double gauge_m, const eurocode::VerticalLoadModel& load,
                          double alpha, double step_m = 0.05);

}  // namespace viaduct::campaigns
