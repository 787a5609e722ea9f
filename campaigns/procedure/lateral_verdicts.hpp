#pragma once
// EN 1990 A2.4.4.2.4's lateral checks of a campaign (issue 40), where the bridge gives EI_lateral_Nm2: the
// first lateral frequency of every deck, and under checks.lateral_actions Table A2.8's change of angle at
// the abutments and between decks and the smallest horizontal radius of curvature of every deck, on the
// lateral beam (engine/lateral.hpp) of the nominal bridge with the track's mass. Static and modal: no case
// of the campaign is read, so they are formed from the campaign alone.

#include <nlohmann/json.hpp>
#include <vector>

#include "campaigns/file/campaign.hpp"
#include "eurocode/checks.hpp"

namespace viaduct::campaigns {

// Without EI_lateral_Nm2 on a planar deck nothing changes (the not_checkable_in_planar_model entries
// "lateral_frequency" and "transverse_deflection" stay); on a deck with torsion (GJ_Nm2) they become
// not_checked, their notes naming bridge.EI_lateral_Nm2 and the limit keys (inputs missing, not beyond the
// model). With it those two entries are replaced, where the first stood, by the
// lateral verdicts ("lateral_frequency", "transverse_angle_abutment", "transverse_radius" on one deck;
// "bridge/deck<d>/…" and "bridge/joint<d>-<d+1>/transverse_angle_between_decks" on a viaduct), each
// not_checked where its limit or the lateral actions are missing; j (summary.json) receives "lateral".
void lateral_verdicts(const Campaign& c, std::vector<eurocode::Verdict>& verdicts, nlohmann::json& j);

}  // namespace viaduct::campaigns
