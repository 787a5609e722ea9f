#pragma once
// The campaign runner: prepares the immutable, shared models once (track + bridge FE model, bare bridge
// and its modal bases, multibody trains, one psd synthesis plan per band set), then runs the cases with
// OpenMP (dynamic schedule, one case per chunk). Each case owns its state and its sampled profile
// (style.md rules 4–6): a case's metrics are a pure function of (campaign, case), so any thread count
// gives the same rows and any case re-run alone gives the same metrics. Finished cases go to the store
// one transaction each; reductions run in case order after the loop.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/expansion.hpp"
#include "engine/irregularity.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "psd/realisation.hpp"

namespace viaduct::campaigns {

// Metrics of one case, in the campaign's column order (metric_columns): names carry units and the
// section / vehicle / wheel they belong to, e.g. "a_filtered_ms2@x=18", "body_a_ms2@vehicle=3".
struct CaseResult {
  int index = 0;
  std::string key;
  std::string status = "ok";  // "ok" or "failed" (a numerical outcome, with its message)
  std::string message;
  std::vector<std::pair<std::string, double>> metrics;
  double wall_time_s = 0.0;  // stored in results.sqlite only, never in the byte-compared exports
  std::string history_csv;   // outputs.keep_histories (FE cases)
};

// Everything the cases share, built once, immutable afterwards (the modal bases point into `bare`, so
// a Prepared is not movable: hold it by unique_ptr).
struct Prepared {
  const Campaign* campaign = nullptr;
  std::unique_ptr<StructureModel> fe;    // track + bridge as given (bare when track is null)
  std::unique_ptr<StructureModel> bare;  // the deck with the track mass, no track DOFs: modal groups (modal_bridge)
  std::vector<std::unique_ptr<eurocode::ModalBasis>> modal;         // per group; null unless modal
  std::vector<std::vector<std::unique_ptr<TrainModel>>> multibody;  // [group][train]; null unless interaction
  std::vector<std::unique_ptr<psd::SynthesisPlan>> plans;           // per band set; null for smooth
  double profile_x0_m = 0.0;                                        // the rail's start (x of profile sample 0)
  double acceleration_cutoff_hz = 0.0;  // band limit of FE deck accelerations (EN 1990 A2.4.4.2.1(4)P), nominal bridge
  // Bridge variants v >= 1 (Campaign::variants): their models and cut-offs; [0] of each is unused.
  std::vector<std::unique_ptr<StructureModel>> variant_fe, variant_bare;
  std::vector<double> variant_cutoff_hz;
  const StructureModel& fe_of(int v) const { return v == 0 ? *fe : *variant_fe.at(static_cast<std::size_t>(v)); }
  const StructureModel& bare_of(int v) const { return v == 0 ? *bare : *variant_bare.at(static_cast<std::size_t>(v)); }
  double cutoff_of(int v) const { return v == 0 ? acceleration_cutoff_hz : variant_cutoff_hz.at(static_cast<std::size_t>(v)); }
  std::vector<std::string> columns;                                 // every metric column of the campaign, first-appearance order
  std::vector<std::vector<std::vector<std::string>>> case_columns;  // [group][train]: that case's metrics
  Prepared() = default;
  Prepared(const Prepared&) = delete;
  Prepared& operator=(const Prepared&) = delete;
};

// Throws InputError (a pointer into the campaign) for what only the built models can tell: vehicle or
// wheel indices beyond a train, an irregularity grid that breaks the sampling rule, …
std::unique_ptr<Prepared> prepare(const Campaign& campaign);

// The modal solver's options for a group's passages (sections, steps per period, free vibration, load
// distribution): what run_case solves and stores, and what the summary's envelope of those stored cases
// takes its static references with.
eurocode::ModalRunOptions modal_run_options(const Campaign& campaign, const TrainGroup& group);

// The common synthesis period of every band set: nested sets must share the bin grid (hence the phases)
// of psd/realisation.hpp, so the automatic period (which depends on each set's longest wavelength) is
// replaced by max(L + dx, 2·longest wavelength of any set or of the D1 scaling band).
double common_period_m(const Campaign& campaign, double profile_length_m);

// The irregularity profile of one case: realisation k of its band set with the defects added, on the
// rail's x axis. Smooth for the smooth set.
IrregularityProfile case_profile(const Prepared& prepared, const Case& c, psd::Profile* scratch = nullptr);

// Runs one case. Numerical failures become status "failed" with the message; bad input throws. With
// keep_history (or outputs.keep_histories) the case's time histories come back in history_csv — FE
// histories as recorded, modal ones as t_s, w_m@x=…, a_ms2@x=…, M_Nm@x=… per step.
CaseResult run_case(const Prepared& prepared, const Case& c, bool keep_history = false);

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
  // Scale-out (campaigns/mpi_runner.cpp): runs the cases still to do in place of the OpenMP loop, handing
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

// Set by SIGINT/SIGTERM during run_campaign_cli: no new case starts; finished cases are kept.
std::atomic<bool>& stop_requested();

// Orders cases longest first (the slowest speeds: the longest passages), so that no thread is left with
// a long case while the others idle at the end; results are stored by case, so the order changes nothing.
void order_longest_first(std::vector<const Case*>& todo);

// The case loop of a whole run and of a shard: the cases on n_threads OpenMP threads (dynamic, one at a
// time), each result handed to `store` inside one critical section (the SQLite store is not shared
// between threads). Stops early at stop_requested(), at the first InputError of a case (rethrown after
// the loop) or at the first exception from `store` (its message is returned; "" when none).
//
// Blocks (issue 20): interaction cases of one group, train and speed — the realisations and bands, which
// differ only in their rail — and moving-force cases of one group run block_size at a time through one
// time loop (run_case_block), each
// bit-identical to the case run alone; a block's results are stored together. block_size 1 runs one
// case at a time; 0 takes default_block_size, halved until there are at least two blocks per thread
// (bench/RESULTS.md: with AVX2, 16 columns per step cost least per case).
inline constexpr int default_block_size = 16;
std::string run_case_loop(const Prepared& prepared, const std::vector<const Case*>& todo, int n_threads,
                          const std::function<void(const Case&, const CaseResult&)>& store, int block_size = 0);

// Cases that can share one time loop: interaction cases of the same group, train and speed; moving-force
// cases of the same group (one model and time step), whatever their train and speed.
bool blockable(const Prepared& prepared, const Case& a, const Case& b);
// The cases in todo's order as blocks of at most block_size blockable cases (a block keeps the place of
// its first case, so longest-first scheduling holds).
std::vector<std::vector<const Case*>> form_blocks(const Prepared& prepared, const std::vector<const Case*>& todo, int block_size);
// form_blocks with block_size, or for 0 default_block_size halved until there are at least two blocks per
// thread (n_threads: every thread the blocks are shared by, across ranks too).
std::vector<std::vector<const Case*>> blocks_for_threads(const Prepared& prepared, const std::vector<const Case*>& todo,
                                                         int n_threads, int block_size);
// Runs a block's cases (run_case for a single case or a modal block); results in its order.
std::vector<CaseResult> run_case_block(const Prepared& prepared, const std::vector<const Case*>& block);

}  // namespace viaduct::campaigns
