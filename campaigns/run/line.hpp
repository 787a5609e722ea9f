#pragma once
// A whole line in one campaign (issue 41): a campaign whose `bridge` is a table of bridges, `"bridges"` —
// inline rows or `{"csv": "bridges.csv"}` beside the file — and whose trains, speeds, bounds, checks and
// irregularities are shared. Each bridge's campaign is the shared part with its row as `bridge` (and its
// own line speed where the row gives one); every one is validated before any runs, then each is run by the
// one pipeline into DIR/bridges/<name>/, exactly as `viaduct run` runs it alone. The line gets
// DIR/line_summary.json and DIR/line.csv: each bridge's outcome, governing check, utilisation, train and
// speed, and the line's outcome — "pass" only if every bridge passes (docs/campaign.md, "A whole line").

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaigns/run/merge.hpp"
#include "campaigns/run/plan.hpp"
#include "campaigns/run/runner.hpp"
#include "campaigns/run/shard.hpp"

namespace viaduct::campaigns {

inline constexpr const char* line_summary_schema = "viaduct-line-summary/1";
inline constexpr const char* line_shard_schema = "viaduct-line-shard/1";

// The columns of a bridge row, in the order line.csv and `viaduct init --line` write them.
const std::vector<std::string>& line_columns();

struct LineBridge {
  std::string name;
  double chainage_km = 0;
  std::string row;          // where the row is, for messages: "/bridges/3" or "bridges.csv row 4"
  nlohmann::json campaign;  // the bridge's own campaign: what `viaduct run` would run alone
  nlohmann::json columns;   // the row's columns as given (a CSV's converted), for messages
  std::string csv;          // the CSV's name as the line file gives it; "" inline
  std::size_t index = 0;    // the row's index in the table (0-based)
  // The line file's index of each of the campaign's groups (`for_bridges` leaves some out): a fault at
  // "/trains/<k>…" of the bridge's campaign is named at the line file's group.
  std::vector<int> trains_index;
};

// True for a campaign file with a table of bridges (a JSON object with "bridges").
bool is_line_campaign(const nlohmann::json& root);

// Reads the table (a CSV relative to base_dir) and builds each bridge's campaign; InputError naming the row
// and column ("/bridges/3/mass_kg_per_m", "bridges.csv row 4, column mass_kg_per_m") for a missing,
// non-numeric or unknown column, a name given twice, an empty table. Does not parse the campaigns.
std::vector<LineBridge> line_bridges(const nlohmann::json& root, const std::string& base_dir);

// Every bridge's campaign parsed, counted against max_cases (unless force), planned and its models built, as
// `viaduct run` would before its first case: an error names the bridge's row (its column where the fault
// is in the row). Nothing is written.
void validate_line(const std::vector<LineBridge>& bridges, const RunOptions& options);

// `viaduct plan LINE.json`: every bridge's campaign parsed (an error names its row, as validate_line) and
// planned as `viaduct run` would run it (options' threads, output folder and block).
LinePlan plan_line(const nlohmann::json& root, const std::vector<LineBridge>& bridges, const RunOptions& options);

// `viaduct run LINE.json -o DIR`: validates every bridge, then runs each into DIR/bridges/<name>/ (with
// --resume each resumes), `after_bridge(dir, status)` called after each (the report; returns the status),
// and writes DIR/line_summary.json and DIR/line.csv. Returns the exit status: 0 every bridge passes, 1 the
// line fails or is incomplete, 2 bad input, 3 a bridge's run failed or the line was stopped.
//
// `schedule` (MPI, campaigns/run/mpi_runner.hpp) decides where the bridges run, once every bridge is validated
// and the line's folder locked: it calls run_one(i) for the bridges this process runs and fills statuses[i]
// (-1: not run) for all; empty: every bridge here, one after another in the line's order. A bridge runs alone
// in its own folder whichever process runs it, so its bytes do not depend on the schedule.
using LineSchedule = std::function<void(const std::vector<LineBridge>& bridges, std::vector<int>& statuses,
                                        const std::function<int(std::size_t i)>& run_one)>;
int run_line_cli(const nlohmann::json& root, const RunOptions& options,
                 const std::function<int(const std::string& dir, int status)>& after_bridge, const LineSchedule& schedule = {});

// Bridge i run into DIR/bridges/<name>/ as `viaduct run` runs its campaign alone, then after_bridge (the
// report): its exit status. What run_line_cli does for each bridge, and an MPI rank for a bridge handed to it.
int run_line_bridge(const std::vector<LineBridge>& bridges, std::size_t i, const RunOptions& options,
                    const std::function<int(const std::string& dir, int status)>& after_bridge);

// The bridges' indices longest first by the plan's estimate (plan_campaign's one-thread CPU seconds; the
// line's order among equals): the order in which MPI hands them out (Graham's longest-processing-time rule).
std::vector<std::size_t> longest_first(const std::vector<LineBridge>& bridges, const RunOptions& options);

// `viaduct run LINE.json --shard i/N -o DIR` (docs/cluster.md): every bridge validated, then shard i of N of
// each bridge's cases (campaigns/run/shard.hpp: round robin over its expansion, so every shard holds its share
// of every bridge) into DIR/bridges/<name>/, and DIR/line_shard.json (viaduct-line-shard/1: the shard, the
// line's name and its bridges with their campaign hashes). No line summary: a shard is not a line. Exit
// status as run_shard_cli's: 0 every bridge's shard complete, 2 bad input, 3 a case failed or stopped.
int run_line_shard_cli(const nlohmann::json& root, const RunOptions& options, const ShardSpec& shard);

// DIR holds DIR/line_shard.json.
bool is_line_shard(const std::filesystem::path& dir);

// `viaduct merge DIR... -o OUT` of a line's shard folders: refused (exit 2, nothing written) unless every
// DIR holds a shard of the same line (same bridges, same campaign hashes), of the same N, each i once; then
// each bridge's shards merged into OUT/bridges/<name>/ by merge_cli (the bytes of the whole line's run),
// after_bridge called after each as run_line_cli does, and OUT/line_summary.json and line.csv written. Exit
// status as run_line_cli's.
int merge_line_cli(const std::vector<std::string>& shard_dirs, const MergeOptions& options,
                   const std::function<int(const std::string& dir, int status)>& after_bridge);

// The line's summary from each bridge's folder (its summary.json and run status; -1: not run).
nlohmann::json line_summary(const nlohmann::json& root, const std::vector<LineBridge>& bridges, const std::vector<int>& statuses,
                            const std::string& output_dir);
std::string line_csv(const nlohmann::json& summary);
// DIR/line_report.html and .pdf are the reports layer's (reports/line_report.hpp), from line_summary.json.

}  // namespace viaduct::campaigns
