#include "campaigns/run/shard.hpp"

#include <optional>
#include <omp.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <set>

#include "campaigns/store/output_lock.hpp"
#include "campaigns/run/plan.hpp"
#include "campaigns/store/store.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"

namespace viaduct::campaigns {
namespace {

// Adds or replaces meta rows of DIR/results.sqlite (the Store has created the file and the table).
void write_meta(const std::filesystem::path& dir, const std::vector<std::pair<std::string, std::string>>& rows) {
  const std::filesystem::path file = dir / "results.sqlite";
  sqlite3* db = nullptr;
  auto fail = [&](const std::string& what) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error(file.string() + ": " + what + ": " + msg);
  };
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) fail("cannot open");
  sqlite3_busy_timeout(db, 10000);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)", -1, &s, nullptr) != SQLITE_OK)
    fail("cannot record the shard");
  for (const auto& [k, v] : rows) {
    sqlite3_reset(s);
    sqlite3_bind_text(s, 1, k.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, v.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s) != SQLITE_DONE) {
      sqlite3_finalize(s);
      fail("cannot record the shard");
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
}

int stored_case_count(const std::filesystem::path& dir) {
  sqlite3* db = nullptr;
  int n = 0;
  if (sqlite3_open_v2((dir / "results.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 10000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM cases", -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
      n = sqlite3_column_int(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return n;
}

}  // namespace

std::map<std::string, std::string> stored_meta(const std::filesystem::path& dir) {
  std::map<std::string, std::string> meta;
  const std::filesystem::path file = dir / "results.sqlite";
  if (!std::filesystem::exists(file)) return meta;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error("cannot open " + file.string() + ": " + msg);
  }
  sqlite3_busy_timeout(db, 10000);
  sqlite3_stmt* s = nullptr;
  // A store whose creation was cut short may have no meta table yet: that is an empty meta.
  if (sqlite3_prepare_v2(db, "SELECT key, value FROM meta", -1, &s, nullptr) == SQLITE_OK)
    while (sqlite3_step(s) == SQLITE_ROW)
      meta[reinterpret_cast<const char*>(sqlite3_column_text(s, 0))] = reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return meta;
}

ShardSpec parse_shard(const std::string& text, const std::string& argument) {
  const auto bad = [&] { return InputError(argument, "found \"" + text + "\", expected i/N with 1 <= i <= N (e.g. 1/4 … 4/4)"); };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  for (const std::string& part : {a, b})
    if (part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos) throw bad();
  ShardSpec s;
  s.index = std::stoi(a);
  s.count = std::stoi(b);
  if (s.count < 1 || s.index < 1 || s.index > s.count) throw bad();
  return s;
}

std::vector<const Case*> shard_cases(const std::vector<Case>& cases, const ShardSpec& shard) {
  std::vector<const Case*> out;
  for (const auto& c : cases)
    if (shard.contains(c.index)) out.push_back(&c);
  return out;
}

std::optional<ShardSpec> stored_shard(const std::filesystem::path& dir) {
  const auto meta = stored_meta(dir);
  const auto it = meta.find("shard");
  if (it == meta.end()) return std::nullopt;
  return parse_shard(it->second, (dir / "results.sqlite").string() + " meta shard");
}

void refuse_shard_mismatch(const std::filesystem::path& dir, const std::optional<ShardSpec>& shard) {
  if (!std::filesystem::exists(dir / "results.sqlite")) return;
  const std::optional<ShardSpec> held = stored_shard(dir);
  const std::string file = (dir / "results.sqlite").string();
  if (held && !shard)
    throw StoreConflict(file + " holds shard " + held->label() + " of a campaign, not a whole run: continue it with --shard " +
                        held->label() + ", or combine the shards with `viaduct merge`");
  if (held && shard && (held->index != shard->index || held->count != shard->count))
    throw StoreConflict(file + " holds shard " + held->label() + ", not " + shard->label() + ": use one output folder per shard");
  // A store without the shard record but with cases is a whole run's; without cases it is a shard run
  // killed between creating the store and recording the shard.
  if (!held && shard && stored_case_count(dir) > 0)
    throw StoreConflict(file + " holds a whole run, not shard " + shard->label() + ": use one output folder per shard");
}

int run_whole_campaign_cli(const nlohmann::json& root, const RunOptions& opt) {
  try {
    if (!opt.output_dir.empty()) refuse_shard_mismatch(opt.output_dir, std::nullopt);
  } catch (const std::exception& e) {
    std::cerr << "viaduct: " << printable(e.what(), true) << "\n";
    return dynamic_cast<const StoreConflict*>(&e) ? 2 : 3;
  }
  return run_campaign_cli(root, opt);
}

namespace {

// A shard's exports: its rows of cases.csv, campaign.json and shard.json (no summary: a shard is not a
// campaign).
int write_shard_exports(const PipelineRun& run, const RunOptions& opt, const ShardSpec& shard) {
  const Campaign& campaign = run.campaign;
  const std::filesystem::path dir(opt.output_dir);
  const std::vector<CaseResult> results = run.store.load();
  const std::size_t n_mine = run.selected.size();
  int n_failed = 0;
  for (const auto& r : results) n_failed += r.status != "ok";
  const bool complete = results.size() == n_mine;
  write_file_atomically(dir / "cases.csv", cases_csv(campaign, run.cases, run.prepared.columns, results));
  write_file_atomically(dir / "campaign.json", campaign.normalised.dump(1) + "\n");
  const nlohmann::json manifest = {{"schema", "viaduct-shard/1"},
                                   {"campaign", campaign.name},
                                   {"campaign_hash", campaign.hash},
                                   {"shard", shard.label()},
                                   {"n_cases_campaign", run.cases.size()},
                                   {"n_cases_shard", n_mine},
                                   {"n_finished", results.size()},
                                   {"n_failed", n_failed},
                                   {"complete", complete}};
  write_file_atomically(dir / "shard.json", manifest.dump(1) + "\n");

  if (!complete) {
    std::fprintf(stderr,
                 "viaduct run: shard %s stopped with %zu of %zu cases finished (kept in %s/results.sqlite); "
                 "continue with --shard %s --resume\n",
                 shard.label().c_str(), results.size(), n_mine, opt.output_dir.c_str(), shard.label().c_str());
    return 3;
  }
  if (!opt.quiet)
    std::printf(
        "viaduct run: %s: shard %s, %zu of %zu cases, %.1f s on %d thread%s (%.1f cases/min this run), hash %s\n"
        "  outputs in %s/ (results.sqlite, cases.csv, campaign.json, shard.json); combine the shards with "
        "`viaduct merge DIR... -o OUT`\n",
        printable(campaign.name).c_str(), shard.label().c_str(), n_mine, run.cases.size(), run.wall_s, run.n_threads,
        run.n_threads == 1 ? "" : "s", run.wall_s > 0 ? run.n_run / run.wall_s * 60.0 : 0.0, campaign.hash.c_str(),
        opt.output_dir.c_str());
  if (n_failed > 0) {
    std::fprintf(stderr, "viaduct run: %d case(s) failed (status and message in results.sqlite and cases.csv)\n", n_failed);
    return 3;
  }
  return 0;
}

}  // namespace

// The whole run's pipeline (campaigns/run/runner.hpp run_pipeline) over the shard's cases, refusing another
// run's folder, recording the shard and the campaign's base folder in meta (the merge re-parses the
// stored campaign: relative train files resolve against it).
int run_shard_cli(const nlohmann::json& root, const RunOptions& opt, const ShardSpec& shard) {
  PipelineSteps steps;
  steps.what = "shard " + shard.label();
  steps.resume_hint = "--shard " + shard.label() + " --resume";
  steps.select = [&shard](const std::vector<Case>& cases) { return shard_cases(cases, shard); };
  steps.after_lock = [&shard](const std::filesystem::path& dir) { refuse_shard_mismatch(dir, shard); };
  steps.after_store = [&](const std::filesystem::path& dir) {
    write_meta(dir,
               {{"shard", shard.label()},
                {"base_dir", std::filesystem::absolute(opt.base_dir.empty() ? "." : opt.base_dir).lexically_normal().string()}});
  };
  steps.exports = [&](const PipelineRun& run) { return write_shard_exports(run, opt, shard); };
  return run_pipeline(root, opt, steps);
}

}  // namespace viaduct::campaigns
