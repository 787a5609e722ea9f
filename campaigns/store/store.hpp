#pragma once
// The results store: DIR/results.sqlite (SQLite 3). Tables
//   meta(key, value)         schema "viaduct-results/3", campaign_hash, campaign (normalised JSON), n_cases,
//                            viaduct_version, git_revision, created_utc (when the store was created),
//                            last_run (provenance JSON of the last export), last_run_utc
//   cases(idx, key, "group", train, band, speed_kmh, realisation, seed, status, message, metrics,
//         wall_time_s, checksum)     metrics: JSON [[name, value], …], the checksummed record
//   metrics(case_id, metric, location, value, unit, checksum)   the same numbers, tidy (issue 19), indexed by
//                            name; each row checksummed and, when verified, compared with its case record
//   verdicts(id, status, value, limit_value, unit, utilisation, clause, limit_source, governing_cell,
//            governing_speed_kmh, governing_variant, governing_x_m, governing_vehicle, note, checksum)   at export
//   histories(key, csv, checksum)   the verdicts' governing cases always; every FE case with outputs.keep_histories
//   design_load_effects(kind, deck, x_m, design_moment_Nm, moment_governed_by, design_shear_N, shear_governed_by,
//            models_moment_Nm, models_shear_N, design_reaction_max_N, reaction_max_governed_by,
//            design_reaction_min_N, reaction_min_governed_by, uplift, models_reaction_max_N,
//            models_reaction_min_N, permanent_reaction_N, bearing_net_min_N, bearing_uplift, status, note,
//            checksum)   at export (issue 39): summary.json's Eq. (6.15) design values per deck section and support
//   views case_metrics (metrics with their case), envelope (max per group, train, band, metric,
//   location, with its case and speed), governing_cases (each verdict's governing cell's cases)
// Finished cases are committed in batches (WAL journal): a block of cases is committed with those before
// it once the last commit is Store::batch_seconds old, and by flush(), so a killed run loses at most the
// cases in flight and that much of the finished ones. A folder holding another campaign (different hash) is refused, never mixed.
// Exports (cases.csv, summary.json) are written to a temporary file and renamed.
// Damage (issue 18): every row carries a 64-bit FNV-1a checksum of its values, so a changed byte that
// SQLite's structure check cannot see (a digit inside a metric) is found as well as a broken page. An
// existing store is checked (PRAGMA quick_check and every row's checksum) before it is resumed, and every
// read verifies the rows it returns; damage is named with the recovery, `viaduct run --resume --repair`.
// Issue 38 (schema /3): the tidy tables' rows (metrics, verdicts, the uncertainty tables) carry checksums
// too, and the metrics rows must be their case records' (a /2 store is checked against the records alone
// and refused for writing). An existing results.sqlite that is not a Viaduct store, or a link in place of
// the store or its journals, is refused (StoreConflict) and left as it is; a new store beside a
// summary.json that is not a campaign's is refused.

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/cases/case_result.hpp"
#include "campaigns/cases/cases.hpp"  // store_tick_s

struct sqlite3;

namespace viaduct::campaigns {

// The folder holds results of a different campaign, or a partial run without --resume: bad usage (exit 2).
struct StoreConflict : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The store is damaged (structure or a row's checksum): named with the recovery, exit 2.
struct StoreDamaged : StoreConflict {
  using StoreConflict::StoreConflict;
};

class Store {
 public:
  // Opens or creates DIR/results.sqlite for this campaign. With an existing store: a different campaign
  // hash throws StoreConflict; the same campaign with unfinished cases needs `resume` (else
  // StoreConflict); a finished one opens (there is no work left). Other failures: std::runtime_error.
  Store(const std::filesystem::path& dir, const Campaign& campaign, std::size_t n_cases, bool resume);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  std::set<std::string> finished_keys() const;
  // A case, or a block's cases in its order, into the open batch (not thread-safe: callers serialise; the
  // runner calls it in a critical section). Issue 41: one commit per modal case bounded a modal campaign
  // at one core's commits. Readers through other connections see the rows once flushed.
  void insert(const Case& c, const Campaign& campaign, const CaseResult& r);
  void insert_block(const std::vector<const Case*>& cases, const Campaign& campaign,
                    const std::vector<const CaseResult*>& results);
  // Commits the open batch (throws on failure, the batch then rolled back); the destructor commits too,
  // silently. flush_if_due: only when the last commit is batch_seconds old (the case loop calls it at
  // least that often while cases run, so that no finished block waits longer).
  void flush();
  void flush_if_due();
  // flush(), then the tidy metrics' index by name (built once the cases are in: store_rows.hpp).
  void index_metrics();
  // One cadence with the case loop's ticker (campaigns/cases/cases.hpp store_tick_s, 50 ms): a batch is due
  // as often as the loop offers to commit it.
  static constexpr double batch_seconds = store_tick_s;
  // All stored cases, ordered by case index.
  std::vector<CaseResult> load() const;
  std::string stored_campaign() const;  // the normalised campaign as stored
  // A case's time histories (with its checksum), replacing any stored: the governing cases' (issue 19).
  void insert_history(const std::string& key, const std::string& csv);
  // At every export (issue 19): meta last_run (the provenance JSON) and last_run_utc, and the verdicts
  // table replaced by summary.json's verdicts.
  // With uncertain parameters (summary.json "uncertainty", issue 23) also the tables uncertain_runs(run,
  // parameter, pointer, value), uncertain_responses(check_id, run, value) and uncertainty(check_id,
  // estimate, value, lower, upper, n), replaced likewise.
  // With summary.json "design_load_effects" (issue 39) also the table design_load_effects (one row per deck
  // and section, kind "section", and per deck and support, kind "support"), replaced likewise.
  void record_export(const nlohmann::json& provenance, const nlohmann::json& verdicts,
                     const nlohmann::json& uncertainty = nlohmann::json(),
                     const nlohmann::json& design_load_effects = nlohmann::json());

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
  bool batch_open_ = false;
  std::chrono::steady_clock::time_point last_commit_ = std::chrono::steady_clock::now();  // or the store's opening
  void exec(const std::string& sql) const;
  void record_uncertainty(const nlohmann::json& uncertainty);
  void record_design_load_effects(const nlohmann::json& design_load_effects);
  void in_transaction(const std::function<void()>& body);  // BEGIN IMMEDIATE … COMMIT, rolled back on a throw
  void write_history(const std::string& key, const std::string& csv);
};

// "" for a sound store file, else what is damaged (SQLite's quick_check, or the rows with a wrong checksum).
std::string store_damage(const std::filesystem::path& file);

// Every case row of a store file (and its history), read-only, ordered by case index; each row's checksum
// verified (StoreDamaged names the first bad row). For merge, which reads the shards' stores.
std::vector<CaseResult> read_store_rows(const std::filesystem::path& file);

// `viaduct run --resume --repair`: when DIR/results.sqlite is damaged, sets it aside as
// results.damaged-<UTC time>.sqlite (nothing is deleted) and writes a new store holding every row that
// still reads, carries a valid checksum and belongs to one of `expected` (same index and key); the other
// cases are then run again by the resume. A store of another campaign is refused (StoreConflict) and a
// sound one is left as it is. Returns what was done, in a sentence ("" when there was nothing to repair).
std::string repair_store(const std::filesystem::path& dir, const Campaign& campaign, const std::vector<const Case*>& expected,
                         std::size_t n_cases);

// cases.csv: index,key,group,train,band,speed_kmh,realisation,seed,status, then every metric column;
// numbers with 17 significant digits (exact round trip), blank where a case has no such metric.
std::string cases_csv(const Campaign& campaign, const std::vector<Case>& cases, const std::vector<std::string>& columns,
                      const std::vector<CaseResult>& results);

// metrics.csv (issue 19): the long form of cases.csv, one row per case, metric and location —
// case_id,key,group,train,band,speed_kmh,realisation,metric,location,value,unit — in case order, the
// metric's order within a case; value with 17 significant digits, blank when not finite.
std::string metrics_csv(const Campaign& campaign, const std::vector<Case>& cases, const std::vector<CaseResult>& results);

void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace viaduct::campaigns
