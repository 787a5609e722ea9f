#pragma once
// Shards: `viaduct run CAMPAIGN.json --shard i/N -o DIR` runs a deterministic subset of the campaign's
// cases, for schedulers without MPI (a Slurm job array, N machines by hand). Shard i of N holds the cases
// whose expansion index k has k mod N = i − 1: round robin, so every shard gets its share of the slow
// and the fast cases (cases are expanded group by group and speed by speed, and a contiguous block would
// give one shard all the interaction cases). `viaduct merge` (campaigns/run/merge.hpp) combines the shards.
//
// A shard's folder holds results.sqlite (its cases only; meta also records `shard` = "i/N" and the
// campaign's base folder), cases.csv (its rows), campaign.json and shard.json. No summary.json: a shard
// is not a campaign, and its verdicts would be those of part of the cases.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/file/expansion.hpp"
#include "campaigns/run/runner.hpp"

namespace viaduct::campaigns {

struct ShardSpec {
  int index = 1;  // 1-based: 1 … count
  int count = 1;
  bool contains(int case_index) const { return case_index % count == index - 1; }
  std::string label() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// "i/N" with 1 ≤ i ≤ N. InputError at `argument` (e.g. "--shard") otherwise.
ShardSpec parse_shard(const std::string& text, const std::string& argument = "--shard");

// The cases of a shard, in expansion order.
std::vector<const Case*> shard_cases(const std::vector<Case>& cases, const ShardSpec& shard);

// DIR/results.sqlite's meta table, read-only (empty without a store).
std::map<std::string, std::string> stored_meta(const std::filesystem::path& dir);

// The shard recorded in DIR/results.sqlite's meta, if DIR holds a store written by a shard run.
std::optional<ShardSpec> stored_shard(const std::filesystem::path& dir);

// Refuses (StoreConflict, exit 2) to mix a shard and another run in one folder: DIR holds a store of
// another shard, a shard's store when `shard` is empty (a whole run), or a whole run's store when a
// shard is asked for. Nothing to say for an empty or new folder.
void refuse_shard_mismatch(const std::filesystem::path& dir, const std::optional<ShardSpec>& shard);

// `viaduct run` of the whole campaign (run_campaign_cli), refusing a folder that holds a shard (exit 2).
int run_whole_campaign_cli(const nlohmann::json& campaign, const RunOptions& options);

// `viaduct run … --shard i/N`: parse, expand, prepare, open or resume the shard's store, run its missing
// cases (OpenMP, dynamic), export cases.csv / campaign.json / shard.json. Exit status: 0 the shard is
// complete, 2 bad input or usage, 3 a case failed or the run stopped (continue with --resume).
int run_shard_cli(const nlohmann::json& campaign, const RunOptions& options, const ShardSpec& shard);

}  // namespace viaduct::campaigns
