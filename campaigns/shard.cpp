#include "campaigns/shard.hpp"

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

#include "campaigns/output_lock.hpp"
#include "campaigns/plan.hpp"
#include "campaigns/store.hpp"
#include "engine/json_input.hpp"

namespace viaduct::campaigns {
namespace {

extern "C" void on_shard_stop_signal(int) { stop_requested().store(true); }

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
      meta[reinterpret_cast<const char*>(sqlite3_column_text(s, 0))] =
          reinterpret_cast<const char*>(sqlite3_column_text(s, 1));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return meta;
}

ShardSpec parse_shard(const std::string& text, const std::string& argument) {
  const auto bad = [&] {
    return InputError(argument, "found \"" + text + "\", expected i/N with 1 <= i <= N (e.g. 1/4 … 4/4)");
  };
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
    throw StoreConflict(file + " holds shard " + held->label() + ", not " + shard->label() +
                        ": use one output folder per shard");
  // A store without the shard record but with cases is a whole run's; without cases it is a shard run
  // killed between creating the store and recording the shard.
  if (!held && shard && stored_case_count(dir) > 0)
    throw StoreConflict(file + " holds a whole run, not shard " + shard->label() + ": use one output folder per shard");
}

int run_whole_campaign_cli(const nlohmann::json& root, const RunOptions& opt) {
  try {
    if (!opt.output_dir.empty()) refuse_shard_mismatch(opt.output_dir, std::nullopt);
  } catch (const std::exception& e) {
    std::cerr << "viaduct: " << e.what() << "\n";
    return dynamic_cast<const StoreConflict*>(&e) ? 2 : 3;
  }
  return run_campaign_cli(root, opt);
}

int run_shard_cli(const nlohmann::json& root, const RunOptions& opt, const ShardSpec& shard) {
  try {
    if (opt.output_dir.empty()) throw InputError("", "no output folder given, expected -o DIR");
    refuse_repair_without_resume(opt);
    const Campaign campaign = parse_campaign(root, opt.base_dir);
    const std::size_t n_cases = count_cases(campaign);
    if (n_cases > static_cast<std::size_t>(campaign.max_cases) && !opt.force)
      throw InputError("/max_cases", "found " + std::to_string(campaign.max_cases) + " while the campaign expands to " +
                                         std::to_string(n_cases) +
                                         " cases, expected at least that many (raise max_cases or pass --force)");
    // The whole run's guards (campaigns/runner.cpp): the plan's refusal, and one runner per folder.
    refuse_absurd_plan(plan_campaign(campaign, opt.threads, opt.output_dir, opt.block), opt.force);
    const std::vector<Case> cases = expand_cases(campaign);
    const std::vector<const Case*> mine = shard_cases(cases, shard);
    const std::unique_ptr<Prepared> prepared = prepare(campaign);

    const std::filesystem::path dir(opt.output_dir);
    std::filesystem::create_directories(dir);
    const OutputLock lock(dir);
    refuse_shard_mismatch(dir, shard);
    if (opt.repair) report_repair(dir.string(), repair_store(dir, campaign, mine, mine.size()));
    Store store(dir, campaign, mine.size(), opt.resume);
    // The merge re-parses the stored campaign: relative train files resolve against this folder.
    write_meta(dir, {{"shard", shard.label()},
                     {"base_dir", std::filesystem::absolute(opt.base_dir.empty() ? "." : opt.base_dir).lexically_normal().string()}});
    const std::set<std::string> done = store.finished_keys();
    std::vector<const Case*> todo;
    for (const Case* c : mine)
      if (!done.count(c->key)) todo.push_back(c);
    order_longest_first(todo);  // as the whole run does

    const int n_threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
    if (!opt.quiet)
      std::fprintf(stderr, "viaduct run: %s — shard %s: %zu of %zu cases (%zu to run) on %d thread%s → %s\n",
                   campaign.name.c_str(), shard.label().c_str(), mine.size(), cases.size(), todo.size(), n_threads,
                   n_threads == 1 ? "" : "s", opt.output_dir.c_str());

    stop_requested().store(false);
    struct sigaction sa {}, old_int{}, old_term{};
    sa.sa_handler = on_shard_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);

    // The runner's loop (campaigns/runner.cpp) over the shard's cases.
    const auto t0 = std::chrono::steady_clock::now();
    auto last_line = t0;
    std::size_t n_done = mine.size() - todo.size();
    std::string store_error;
    std::optional<InputError> case_input_error;  // rethrown once the signal handlers are restored
    try {
      store_error = run_case_loop(*prepared, todo, n_threads, [&](const Case& c, const CaseResult& r) {
        store.insert(c, campaign, r);
        ++n_done;
        const auto now = std::chrono::steady_clock::now();
        if (!opt.quiet && (now - last_line > std::chrono::seconds(10) || n_done == mine.size())) {
          last_line = now;
          std::fprintf(stderr, "viaduct run: shard %s: %zu/%zu cases\n", shard.label().c_str(), n_done, mine.size());
        }
      }, opt.block);
    } catch (const InputError& e) {
      case_input_error = e;
    }
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    if (case_input_error) throw *case_input_error;
    if (!store_error.empty()) throw std::runtime_error("results.sqlite: " + store_error);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const std::vector<CaseResult> results = store.load();
    int n_failed = 0;
    for (const auto& r : results) n_failed += r.status != "ok";
    const bool complete = results.size() == mine.size();
    write_file_atomically(dir / "cases.csv", cases_csv(campaign, cases, prepared->columns, results));
    write_file_atomically(dir / "campaign.json", campaign.normalised.dump(1) + "\n");
    const nlohmann::json manifest = {{"schema", "viaduct-shard/1"},
                                     {"campaign", campaign.name},
                                     {"campaign_hash", campaign.hash},
                                     {"shard", shard.label()},
                                     {"n_cases_campaign", cases.size()},
                                     {"n_cases_shard", mine.size()},
                                     {"n_finished", results.size()},
                                     {"n_failed", n_failed},
                                     {"complete", complete}};
    write_file_atomically(dir / "shard.json", manifest.dump(1) + "\n");

    if (!complete) {
      std::fprintf(stderr, "viaduct run: shard %s stopped with %zu of %zu cases finished (kept in %s/results.sqlite); "
                           "continue with --shard %s --resume\n", shard.label().c_str(), results.size(), mine.size(),
                   opt.output_dir.c_str(), shard.label().c_str());
      return 3;
    }
    if (!opt.quiet)
      std::printf("viaduct run: %s: shard %s, %zu of %zu cases, %.1f s on %d thread%s (%.1f cases/min this run), hash %s\n"
                  "  outputs in %s/ (results.sqlite, cases.csv, campaign.json, shard.json); combine the shards with "
                  "`viaduct merge DIR... -o OUT`\n",
                  campaign.name.c_str(), shard.label().c_str(), mine.size(), cases.size(), wall, n_threads,
                  n_threads == 1 ? "" : "s", wall > 0 ? todo.size() / wall * 60.0 : 0.0, campaign.hash.c_str(),
                  opt.output_dir.c_str());
    if (n_failed > 0) {
      std::fprintf(stderr, "viaduct run: %d case(s) failed (status and message in results.sqlite and cases.csv)\n", n_failed);
      return 3;
    }
    return 0;
  } catch (...) {
    return exit_status_of_current_error("run");
  }
}

}  // namespace viaduct::campaigns
