#pragma once
// What a campaign's scope requires that it may not hold: the rules a run is checked against before and
// after it runs (viaduct validate, the post-run checks): the HSLM set, HSLM-B spans, damping without a
// source, and the required checks a campaign holds nothing for.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/file/campaign.hpp"

namespace viaduct::campaigns {

// The HSLM-A trains of A1 … A10 ("A3, A7") that no group runs when some group runs one; "" when none or all
// run (EN 1991-2 Table 6.4: the HSLM check is the set of ten).
std::string missing_hslm_a(const Campaign& campaign);
// Some group runs HSLM-A on a single span shorter than 7 m, which EN 1991-2 Table 6.4 checks with HSLM-B.
// The span of a deck of one span under 7 m (a viaduct: any deck), else 0.
double short_simple_span_m(const Campaign& campaign);
bool short_span_under_hslm_a(const Campaign& campaign);
// Each nominal group whose ζ exceeds EN 1991-2 Table 6.6 + Δζ for the bridge's type and longest span
// ("hslm ζ = 3 % > 1.3 %; …"), "" when none does: without bridge.damping_source its deck acceleration
// cannot pass. A viaduct: deck by deck, each with its own ratio, row, spans and source (issue 39; "hslm
// deck 2 ζ = …"). `groups` (if given) receives {"group", "damping_ratio", "max_without_source"} per group
// (and "deck" on a viaduct); unsourced_only: only the decks without a damping source; only_deck >= 0: that
// deck alone.
std::string damping_above_table_6_6(const Campaign& campaign, nlohmann::json* groups = nullptr, bool unsourced_only = false,
                                    int only_deck = -1);
// What a campaign cannot pass before it runs, each with how to make it (viaduct validate, plan): the
// required checks it holds nothing for (comfort, speed range), damping without a source, the HSLM set.
std::vector<std::string> checks_it_cannot_make(const Campaign& campaign);

}  // namespace viaduct::campaigns
