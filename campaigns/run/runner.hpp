#pragma once
// The run: one pipeline for `viaduct run`, a shard and MPI — validate and plan, expand, prepare, lock the
// folder, open or resume the store, the case loop (campaigns/cases/cases.hpp), then the exports: the
// summary (campaigns/procedure/summarise.hpp), the post-run checks, cases.csv, summary.json, JUnit.
// Finished cases go to the store one transaction each; reductions run in case order after the loop.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "campaigns/cases/cases.hpp"

namespace viaduct::campaigns {

// ---- The whole run ----

struct RunOptions;
// --repair needs --resume (InputError at "--repair"); the line printed after a repair_store.
void refuse_repair_without_resume(const RunOptions& opt);
void report_repair(const std::string& dir, const std::string& what);

struct RunOptions {
  std::string output_dir;  // required
  std::string base_dir;    // relative file names in the campaign (train libraries)
  int threads = 0;         // 0: OpenMP default
  bool resume = false;     // continue a stopped run of the same campaign in output_dir
  bool repair = false;     // with resume: a damaged store is rebuilt from its sound rows (repair_store)
  bool force = false;      // run even when the expansion exceeds max_cases
  std::string junit_path;  // optional JUnit XML of the checks
  bool quiet = false;      // no progress and no summary on stdout/stderr
  int ranks = 1;           // MPI ranks of the run (summary.json provenance)
  int shards = 0;          // shards a merge combined (0: not a merge)
  int block = 0;           // cases per block (run_case_loop); 0: default_block_size, 1: one at a time
  // Scale-out (campaigns/run/mpi_runner.cpp): runs the cases still to do in place of the OpenMP loop, handing
  // each finished one to `store` (written to the store, progress ticked); may throw. Empty: the loop.
  std::function<void(const Prepared&, const std::vector<const Case*>& todo,
                     const std::function<void(const Case&, const CaseResult&)>& store)>
      case_loop;
  // Called after each case this run stores (one at a time, from the thread that stored it), with the
  // cases stored so far by this run and the number it has to run: a caller's own progress display
  // (the Python module's callback). Empty: none.
  std::function<void(std::size_t finished, std::size_t to_run)> on_case_stored;
};

// The whole pipeline behind `viaduct run` (and `viaduct demo`): parse and validate, expand, refuse too
// many cases without force, open or resume the store, run the missing cases, export cases.csv and
// summary.json, optional JUnit. Prints errors as `viaduct: input error at <pointer>: …` on stderr.
// Returns the exit status: 0 all checks pass, 1 a check fails or is unresolved (not converged), 2 bad
// input or usage, 3 the run failed
// (a case failed, the store could not be written, or the run was stopped by SIGINT/SIGTERM).
int run_campaign_cli(const nlohmann::json& campaign, const RunOptions& options);

class Store;

// One campaign pipeline (issue 21) for a whole run, a shard and MPI (RunOptions::case_loop): validate
// and plan (refusing an absurd campaign), expand, select the run's cases, prepare, lock the folder,
// repair, open or resume the store, run the missing cases longest first with progress, SIGINT/SIGTERM
// handled until the exports are written, then the caller's exports. The differences are the steps.
struct PipelineRun {
  const Campaign& campaign;
  const std::vector<Case>& cases;            // the whole expansion
  const std::vector<const Case*>& selected;  // the run's own cases: every case, or a shard's
  const Prepared& prepared;
  Store& store;
  std::size_t n_run = 0;  // cases this invocation ran
  double wall_s = 0.0;    // of its case loop
  int n_threads = 1;
};
struct PipelineSteps {
  std::string what;                      // "" for a whole run, "shard 1/3": in the progress messages
  std::string resume_hint = "--resume";  // how to continue, in the store-failure message
  std::function<std::vector<const Case*>(const std::vector<Case>&)> select;  // empty: every case
  std::function<void(const std::filesystem::path& dir)> after_lock;          // e.g. refuse another run's folder
  std::function<void(const std::filesystem::path& dir)> after_store;         // e.g. record the shard in meta
  std::function<int(const PipelineRun&)> exports;  // writes the outputs, returns the exit status (may throw)
};
// Returns the exit status; errors are printed and mapped as exit_status_of_current_error("run").
int run_pipeline(const nlohmann::json& campaign, const RunOptions& options, const PipelineSteps& steps);

// The exit status of `viaduct run`, a shard run or a merge for the exception being handled (call it
// inside a catch block): 2 with `viaduct: input error at <pointer>: …` for bad input or a conflicting
// store, 3 with `viaduct: <activity> failed: …` for anything else derived from std::exception.
int exit_status_of_current_error(const char* activity);

}  // namespace viaduct::campaigns
