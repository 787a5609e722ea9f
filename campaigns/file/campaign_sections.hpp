#pragma once
// The campaign file's sections, one parser each (internal to campaigns/: parse_campaign in
// campaigns/file/campaign.cpp calls them in order). Each reads its JSON strictly, reports InputError at the
// value's pointer and writes its normalised form (every default filled in) into `norm`.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/file/campaign.hpp"
#include "input/json_input.hpp"

namespace viaduct::campaigns::detail {

std::string fmt(double v);                                      // 10 significant digits, for messages
const std::vector<std::string>& keys(const std::string& path);  // the schema's keys at a path (campaign_keys)

// One item of a group's "trains": a library name, an HSLM set, an inline or file train (multibody for
// interaction groups).
std::vector<TrainEntry> library_entries(const nlohmann::json& item, const std::string& ptr, GroupSolver solver,
                                        const std::string& base_dir);
// "speeds": {"kmh": [...]}, {"from_kmh", "to_kmh", "step_kmh"} or {"eurocode": {...}}; sorted, distinct, in m/s.
std::vector<double> parse_speeds(const nlohmann::json& j, const std::string& ptr, const Campaign& c, nlohmann::json& norm);
IrregularitySpec parse_irregularities(const nlohmann::json& j, const std::string& ptr, const Campaign& c, nlohmann::json& norm);
eurocode::DesignLimits parse_limits(const nlohmann::json& j, const std::string& ptr, const std::string& base_dir,
                                    nlohmann::json& norm);
CheckSpec parse_checks(const nlohmann::json& j, const std::string& ptr, const Campaign& c, nlohmann::json& norm);
OutputSpec parse_output_spec(const nlohmann::json& j, const std::string& ptr, const BridgeInput& bridge, nlohmann::json& norm);
std::vector<BridgeVariant> parse_bounds(const nlohmann::json& j, const std::string& ptr, const std::optional<TrackInput>& track,
                                        const BridgeInput& bridge, nlohmann::json& norm);

// The normalised forms of the model sections (the campaign's hash is taken over them).
nlohmann::json bridge_json(const BridgeInput& b);
nlohmann::json track_json(const std::optional<TrackInput>& t);
nlohmann::json solver_json(const SolverSettings& s);

// /trains: every group, and every group again on each bridge variant v ≥ 1 ("<group>@<variant>")
// (file/train_groups.cpp); then /start, once the groups say whether any runs interaction.
void parse_train_groups(const JsonObject& o, Campaign& c, const std::string& base_dir, nlohmann::json& norm);
void parse_start_section(const JsonObject& o, bool any_interaction, Campaign& c, nlohmann::json& norm);

}  // namespace viaduct::campaigns::detail
