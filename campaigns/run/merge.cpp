#include "campaigns/run/merge.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/runner.hpp"
#include "campaigns/run/shard.hpp"
#include "campaigns/store/store.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"

namespace viaduct::campaigns {
namespace {

namespace fs = std::filesystem;

struct ShardStore {
  std::string dir;  // as given on the command line (messages name it)
  std::map<std::string, std::string> meta;
  ShardSpec shard;
  std::vector<CaseResult> rows;  // ordered by case index, histories included
};

ShardStore read_shard(const std::string& dir) {
  ShardStore st;
  st.dir = dir;
  if (!fs::exists(fs::path(dir) / "results.sqlite"))
    throw InputError(dir, "found no results.sqlite, expected the output folder of `viaduct run CAMPAIGN.json --shard i/N`");
  st.meta = stored_meta(dir);
  if (!st.meta.count("campaign_hash") || !st.meta.count("campaign"))
    throw InputError(dir, "found a results.sqlite without a campaign, expected the output folder of a shard run");
  if (!st.meta.count("shard"))
    throw InputError(dir, "found the store of a whole run, expected a shard's (`viaduct run … --shard i/N`)");
  st.shard = parse_shard(st.meta.at("shard"), dir + "/results.sqlite meta shard");
  st.rows = read_store_rows(fs::path(dir) / "results.sqlite");  // every checksum verified
  return st;
}

// Every shard of one campaign, each of the same count once, none missing: the count N.
int check_shard_set(const std::vector<ShardStore>& shards) {
  const ShardStore& first = shards.front();
  const std::string hash = first.meta.at("campaign_hash");
  const int n = first.shard.count;
  std::map<int, std::string> seen;  // shard index → folder
  for (const auto& s : shards) {
    if (s.meta.at("campaign_hash") != hash)
      throw InputError(s.dir, "found shard " + s.shard.label() + " of another campaign (hash " + s.meta.at("campaign_hash") +
                                  "), expected the campaign of " + first.dir + " (hash " + hash +
                                  "): shards of different campaigns are never merged");
    if (s.shard.count != n)
      throw InputError(s.dir, "found shard " + s.shard.label() + ", expected a shard of " + std::to_string(n) + " as " +
                                  first.dir + " (shard " + first.shard.label() + ")");
    if (const auto it = seen.find(s.shard.index); it != seen.end())
      throw InputError(s.dir, "found shard " + s.shard.label() + " again (also in " + it->second + "), expected each shard once");
    seen[s.shard.index] = s.dir;
  }
  if (static_cast<int>(seen.size()) != n) {
    std::string given, missing;
    for (const auto& [i, d] : seen) given += (given.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(n);
    for (int i = 1; i <= n; ++i)
      if (!seen.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(n);
    throw InputError("DIR...", "found shard" + std::string(seen.size() == 1 ? " " : "s ") + given + ", expected every shard 1/" +
                                   std::to_string(n) + " … " + std::to_string(n) + "/" + std::to_string(n) + ": missing " +
                                   missing);
  }
  return n;
}

// Each shard holds exactly its own cases of this campaign, all of them.
void check_shard_rows(const std::vector<ShardStore>& shards, const std::vector<Case>& cases) {
  for (const auto& s : shards) {
    const std::size_t expected = shard_cases(cases, s.shard).size();
    for (const auto& r : s.rows)
      if (r.index < 0 || static_cast<std::size_t>(r.index) >= cases.size() || !s.shard.contains(r.index) ||
          cases[static_cast<std::size_t>(r.index)].key != r.key)
        throw InputError(s.dir, "found case " + std::to_string(r.index) + " (" + r.key + "), expected only the cases of shard " +
                                    s.shard.label() + " of this campaign");
    if (s.rows.size() != expected)
      throw InputError(s.dir, "found shard " + s.shard.label() + " with " + std::to_string(s.rows.size()) + " of " +
                                  std::to_string(expected) +
                                  " cases, expected a finished shard: continue it with "
                                  "`viaduct run CAMPAIGN.json --shard " +
                                  s.shard.label() + " -o " + s.dir + " --resume`");
  }
}

// The merged store, built aside in out/.merge-<pid> and renamed into place (never half-written).
void write_merged_store(const fs::path& out, const Campaign& campaign, const std::vector<Case>& cases,
                        const std::vector<ShardStore>& shards) {
  fs::create_directories(out);
  const fs::path tmp = out / (".merge-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    std::vector<const CaseResult*> by_index(cases.size(), nullptr);
    for (const auto& s : shards)
      for (const auto& r : s.rows) by_index[static_cast<std::size_t>(r.index)] = &r;
    {
      Store store(tmp, campaign, cases.size(), false);
      for (std::size_t k = 0; k < cases.size(); ++k) store.insert(cases[k], campaign, *by_index[k]);
      store.index_metrics();
    }  // closed: SQLite folds the WAL back into the file
    fs::rename(tmp / "results.sqlite", out / "results.sqlite");
    fs::remove_all(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace

namespace {

// Every check of a merge, before anything is written: the shard set whole and of one campaign, every row there.
struct CheckedShards {
  std::vector<ShardStore> shards;
  int n = 0;
  nlohmann::json normalised;
  std::string base_dir;
  Campaign campaign;
  std::vector<Case> cases;
};

CheckedShards checked_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("DIR...", "found no shard folder, expected the N output folders of --shard 1/N … N/N");
  CheckedShards c;
  for (const auto& d : dirs) c.shards.push_back(read_shard(d));
  c.n = check_shard_set(c.shards);
  const ShardStore& first = c.shards.front();
  const std::string hash = first.meta.at("campaign_hash");
  // The campaign as the shards ran it: re-parsed from the stored normalised form, which must hash alike.
  c.normalised = nlohmann::json::parse(first.meta.at("campaign"));
  c.base_dir = first.meta.count("base_dir") ? first.meta.at("base_dir") : "";
  c.campaign = parse_campaign(c.normalised, c.base_dir);
  if (c.campaign.hash != hash)
    throw std::runtime_error(first.dir + "/results.sqlite: its campaign re-parses to hash " + c.campaign.hash + ", not " + hash +
                             " (another Viaduct version?)");
  c.cases = expand_cases(c.campaign);
  check_shard_rows(c.shards, c.cases);
  return c;
}

}  // namespace

void check_merge(const std::vector<std::string>& dirs) { (void)checked_shards(dirs); }

int merge_cli(const std::vector<std::string>& dirs, const MergeOptions& opt) {
  try {
    if (opt.output_dir.empty()) throw InputError("-o", "no output folder given, expected -o OUT");
    // Every check before anything is written.
    CheckedShards checked = checked_shards(dirs);
    const std::vector<ShardStore>& shards = checked.shards;
    const int n = checked.n;
    const ShardStore& first = shards.front();
    const std::string hash = first.meta.at("campaign_hash");
    const nlohmann::json& normalised = checked.normalised;
    const std::string& base_dir = checked.base_dir;
    const Campaign& campaign = checked.campaign;
    const std::vector<Case>& cases = checked.cases;
    const fs::path out(opt.output_dir);
    if (fs::exists(out / "results.sqlite"))
      throw StoreConflict((out / "results.sqlite").string() + " exists: merge into a new folder");
    write_merged_store(out, campaign, cases, shards);
    // The exports: the whole-run code on the complete store.
    RunOptions ro;
    ro.output_dir = opt.output_dir;
    ro.base_dir = base_dir;
    ro.threads = opt.threads;
    ro.resume = true;
    ro.force = true;  // the shards ran it: max_cases was settled then
    ro.junit_path = opt.junit_path;
    ro.quiet = opt.quiet;
    ro.shards = n;
    if (!opt.quiet)
      std::fprintf(stderr, "viaduct merge: %d shard%s of %s (hash %s) → %s\n", n, n == 1 ? "" : "s",
                   printable(campaign.name).c_str(), hash.c_str(), opt.output_dir.c_str());
    return run_campaign_cli(normalised, ro);
  } catch (...) {
    return exit_status_of_current_error("merge");
  }
}

}  // namespace viaduct::campaigns
