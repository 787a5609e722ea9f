#pragma once
// The Eurocode verdicts of a complete campaign, formed from the statistics (campaigns/summary/aggregate.hpp):
// the deck acceleration (EN 1990 A2.4.4.2.1) over the nominal cells of every group, the passenger comfort
// (A2.4.4.3, passenger vehicles only), the speed range (EN 1991-2 6.4.6.2), each modal group's design checks
// from its stored cases and the FE groups' dynamic factors (campaigns/procedure/dynamic_factors.hpp), LM71's
// static checks, and the checks a planar model cannot make. Each names its governing case, limit and source.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/summary/aggregate.hpp"
#include "eurocode/checks.hpp"

namespace viaduct::campaigns {

// j: summary.json, which receives "dynamic_factors" and what the verdicts record beside themselves.
std::vector<eurocode::Verdict> campaign_verdicts(const Prepared& p, const std::vector<Case>& cases,
                                                 const std::vector<const CaseResult*>& by_index, const CellReduction& r,
                                                 nlohmann::json& j);

// A viaduct's "bridge/deck<d>/deck_acceleration" verdicts (issue 39) against the campaign's "deck_acceleration"
// (the one the post-run checks examine): the deck it governs on takes its value and status; another deck
// fails above the limit and otherwise passes only where the campaign's passes (docs/campaign.md "Viaducts").
// Idempotent; post_run_checks calls it again after its checks.
void reconcile_deck_accelerations(const Campaign& c, std::vector<eurocode::Verdict>& verdicts);

// A fractile p over the rail realisations is estimated only from R ≥ 1/(1 − p) of them; with fewer the note
// the verdicts carry and summarise warns with. "" when the campaign has enough (or no random band set).
std::string realisations_note(const Campaign& c);

}  // namespace viaduct::campaigns
