#pragma once
// A campaign's deck with torsion and several tracks (issue 40, docs/campaign.md "Torsion and several
// tracks"): the bridge's GJ_Nm2, torsional_inertia_kgm2_per_m and "tracks" as MODEL.json reads them, the
// deck's width and the rails' gauge, and the groups run with each track loaded in turn (EN 1991-2 6.4.6:
// one track loaded at a time for the dynamic analysis): "<group>@track<k>" for k = 0, 1, … where the deck
// carries two tracks or more. Internal to campaigns/file (parse_campaign calls these in order).

#include <nlohmann/json.hpp>
#include <string>

#include "campaigns/file/campaign.hpp"
#include "input/json_input.hpp"

namespace viaduct::campaigns::detail {

// From the campaign's /bridge: deck_width_m and gauge_m read into c (they are the campaign's, not the
// engine's) and taken out of the returned copy; loaded_track refused (a campaign loads every track in turn).
nlohmann::json read_deck_tracks(const nlohmann::json& bridge, const std::string& pointer, Campaign& c);
// After parse_bridge and settle_track_mass: a deck with torsion needs its width, every track (its half gauge
// included) lies on it, and a deck without torsion reads neither key. Writes the keys into the normalised
// bridge.
void check_deck_tracks(Campaign& c, const BridgeInput& given, nlohmann::json& bridge_norm);
// After parse_train_groups: with two tracks or more every group (modal ones too) runs once per loaded track,
// "<group>@track<k>".
void expand_track_groups(const JsonObject& o, Campaign& c);

}  // namespace viaduct::campaigns::detail
