#include "campaigns/run/runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <set>

#include "campaigns/procedure/guards.hpp"
#include "campaigns/procedure/post_run.hpp"
#include "campaigns/procedure/summarise.hpp"
#include "campaigns/run/plan.hpp"
#include "campaigns/run/terminal.hpp"
#include "campaigns/store/output_lock.hpp"
#include "campaigns/store/store.hpp"
#include "engine/build_info.hpp"
#include "input/json_file.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"
#include "psd/errors.hpp"

namespace viaduct::campaigns {

namespace {

extern "C" void on_stop_signal(int) { stop_requested().store(true); }

// Progress on stderr: a redrawn bar on a terminal, a plain line every 10 s (and at the end) otherwise.
class Progress {
 public:
  // what: "" for a whole run, "shard 1/3" for a shard (its lines say so).
  Progress(std::size_t total, std::size_t already, bool quiet, const std::string& what = "")
      : total_(total),
        done_(already),
        start_done_(already),
        quiet_(quiet),
        tty_(isatty(fileno(stderr)) != 0),
        what_(what.empty() ? "" : what + ": "),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}
  void tick() {
    ++done_;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (quiet_) return;
    if ((tty_ && since > 0.2) || (!tty_ && since > 10.0) || done_ == total_) {
      last_ = now;
      print(now);
    }
  }
  // Ends a terminal's bar line; also when the case loop throws, so that the error starts a line.
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void finish() {
    if (!quiet_ && tty_ && !finished_) std::fputc('\n', stderr);
    finished_ = true;
  }

 private:
  void print(std::chrono::steady_clock::time_point now) {
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = el > 0 ? (done_ - start_done_) / el * 60.0 : 0.0;  // cases per minute
    const double eta = rate > 0 ? (total_ - done_) / rate * 60.0 : 0.0;
    const int m = static_cast<int>(eta / 60), s = static_cast<int>(eta) % 60;
    if (tty_) {
      const int width = 30, fill = total_ ? static_cast<int>(width * done_ / total_) : width;
      std::fprintf(stderr, "\r%s[%s%s] %zu/%zu cases  %.1f/min  ETA %d:%02d ", what_.c_str(), std::string(fill, '#').c_str(),
                   std::string(width - fill, '.').c_str(), done_, total_, rate, m, s);
    } else {
      std::fprintf(stderr, "viaduct run: %s%zu/%zu cases, %.1f cases/min, ETA %d:%02d\n", what_.c_str(), done_, total_, rate, m,
                   s);
    }
    std::fflush(stderr);
  }
  std::size_t total_, done_, start_done_;
  bool quiet_, tty_;
  bool finished_ = false;
  std::string what_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace

int exit_status_of_current_error(const char* activity) {
  try {
    throw;
  } catch (const InputError& e) {
    std::cerr << "viaduct: input error at " << e.printed_pointer() << ": " << e.message() << "\n";
    return 2;
  } catch (const StoreConflict& e) {
    std::cerr << "viaduct: " << printable(e.what(), true) << "\n";
    return 2;
  } catch (const FieldError& e) {
    std::cerr << "viaduct: input error at " << e.input_error("").printed_pointer() << ": " << printable(e.message(), true)
              << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "viaduct: input error: " << printable(e.what(), true) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "viaduct: " << activity << " failed: " << printable(e.what(), true) << "\n";
    return 3;
  }
}

static nlohmann::json run_provenance_of(const Campaign& campaign, const Summary& summary, int threads, const RunOptions& opt) {
  nlohmann::json p = run_provenance(threads, opt.ranks);
  if (opt.shards > 0) p["shards"] = opt.shards;
  p["input_hash"] = campaign.hash;
  const nlohmann::json& s = summary.json;
  p["n_warnings"] = s.contains("warnings") && s["warnings"].is_array() ? s["warnings"].size() : 0;
  p["n_failed"] = s.value("n_failed", 0);
  p["n_diverged"] = s.value("n_diverged", 0);
  return p;
}

void refuse_repair_without_resume(const RunOptions& opt) {
  if (opt.repair && !opt.resume)
    throw InputError("--repair",
                     "found --repair without --resume, expected --resume --repair (a repair keeps the "
                     "store's sound cases and runs the others again)");
}

void report_repair(const std::string& dir, const std::string& what) {
  // Printed even with --quiet: the store was rebuilt, the damaged file set aside.
  std::fprintf(stderr, "viaduct run: %s\n",
               printable(what.empty() ? dir + "/results.sqlite: nothing to repair (no store, or a sound one)" : what).c_str());
}

namespace {

// max_cases against the campaign's cases, and (adaptive sampling) against its largest stage, before
// anything is built.
void check_case_count(const Campaign& campaign, const std::vector<Case>& cases, const RunOptions& opt,
                      const PipelineSteps& steps) {
  const AdaptiveSampling& ad = campaign.uncertain.adaptive;
  if (!ad.enabled) return;
  // The stages run one after another on this process: shards and MPI ranks could not agree on them.
  if (!steps.what.empty() || opt.ranks > 1)
    throw InputError("/uncertain/adaptive", std::string("found adaptive sampling with ") +
                                                (opt.ranks > 1 ? "MPI ranks" : "--shard") +
                                                ", expected one process (give a fixed \"samples\" to spread a study)");
  // max_cases holds for the largest stage, checked before the first one runs.
  std::size_t per_run = 0;
  for (const Case& k : cases) per_run += campaign.groups[static_cast<std::size_t>(k.group)].run >= 0;
  per_run /= std::max<std::size_t>(1, campaign.uncertain.runs.size());
  const std::size_t most = cases.size() - per_run * campaign.uncertain.runs.size() + per_run * ad.max_samples;
  if (most > static_cast<std::size_t>(campaign.max_cases) && !opt.force)
    throw InputError("/max_cases", "found " + std::to_string(campaign.max_cases) + " while max_samples = " +
                                       std::to_string(ad.max_samples) + " expands to " + std::to_string(most) +
                                       " cases, expected at least that many (raise max_cases or pass --force)");
}

// SIGINT/SIGTERM while it lives: no new case starts, the finished ones are kept, and the exports are
// never left half-done (stop_requested()); the previous handlers come back when it goes.
// Nested (an adaptive study's stages inside the study's own): only the outermost clears the flag and
// installs the handlers, so that a signal between two stages is not forgotten by the next (issue 38).
class StopOnSignals {
 public:
  StopOnSignals() : outermost_(depth()++ == 0) {
    if (!outermost_) return;
    stop_requested().store(false);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopOnSignals() {
    --depth();
    if (!outermost_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  static std::atomic<int>& depth() {
    static std::atomic<int> d{0};
    return d;
  }
  bool outermost_;
  struct sigaction old_int_ {
  }, old_term_{};
};

// The selected cases the store has not finished, longest first.
std::vector<const Case*> cases_to_run(const std::vector<const Case*>& selected, const Store& store) {
  const std::set<std::string> done = store.finished_keys();
  std::vector<const Case*> todo;
  for (const Case* c : selected)
    if (!done.count(c->key)) todo.push_back(c);
  order_longest_first(todo);
  return todo;
}

// The case loop over `todo`, each result stored as it comes (the scale-out hook's loop where one is
// given: campaigns/run/mpi_runner.cpp); its wall time.
double run_cases(const Prepared& prepared, const std::vector<const Case*>& todo, std::size_t n_selected, Store& store,
                 const RunOptions& opt, const PipelineSteps& steps, int n_threads) {
  Progress progress(n_selected, n_selected - todo.size(), opt.quiet, steps.what);
  std::string store_error;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t n_stored = 0;
  const auto store_block = [&](const std::vector<const Case*>& block, const std::vector<CaseResult>& results) {
    if (block.empty()) return store.flush_if_due();  // the case loop's tick: commit what is due
    std::vector<const CaseResult*> rows;
    for (const CaseResult& r : results) rows.push_back(&r);
    store.insert_block(block, *prepared.campaign, rows);
    for (std::size_t k = 0; k < block.size(); ++k) {
      progress.tick();
      if (opt.on_case_stored) opt.on_case_stored(++n_stored, todo.size());
    }
  };
  // The scale-out hook's cases (MPI rank 0) each committed as it arrives, as before: between arrivals rank 0
  // may wait a long time, and no finished case waits in an open batch.
  const auto store_result = [&](const Case& c, const CaseResult& r) {
    store_block({&c}, {r});
    store.flush();
  };
  if (opt.case_loop) opt.case_loop(prepared, todo, store_result);
  else store_error = run_case_loop(prepared, todo, n_threads, store_block, opt.block);
  if (store_error.empty()) {
    try {
      store.index_metrics();  // the last batch, before anything reads the store, then the index by name
    } catch (const std::exception& e) {
      store_error = e.what();
    }
  }
  progress.finish();
  if (!store_error.empty())
    throw std::runtime_error("results.sqlite: " + store_error + " (every case stored before it is kept; continue with " +
                             steps.resume_hint + ")");
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_pipeline(const nlohmann::json& root, const RunOptions& opt, const PipelineSteps& steps) {
  try {
    if (opt.output_dir.empty()) throw InputError("", "no output folder given, expected -o DIR");
    refuse_repair_without_resume(opt);
    const Campaign campaign = parse_campaign(root, opt.base_dir);
    const std::size_t n_cases = count_cases(campaign);
    if (n_cases > static_cast<std::size_t>(campaign.max_cases) && !opt.force)
      throw InputError("/max_cases", "found " + std::to_string(campaign.max_cases) + " while the campaign expands to " +
                                         std::to_string(n_cases) +
                                         " cases, expected at least that many (raise max_cases or pass --force)");
    // Cases, time, memory and disk before anything is built (campaigns/run/plan.hpp): an absurd campaign
    // needs --force, one this machine cannot hold is refused.
    refuse_absurd_plan(plan_campaign(campaign, opt.threads, opt.output_dir, opt.block), opt.force);
    const std::vector<Case> cases = expand_cases(campaign);
    check_case_count(campaign, cases, opt, steps);
    std::vector<const Case*> selected;
    if (steps.select) selected = steps.select(cases);
    else
      for (const auto& c : cases) selected.push_back(&c);
    const std::unique_ptr<Prepared> prepared = prepare(campaign);

    const std::filesystem::path dir(opt.output_dir);
    std::filesystem::create_directories(dir);
    const OutputLock lock(dir);  // a second runner on this folder is refused, never interleaved
    if (steps.after_lock) steps.after_lock(dir);
    if (opt.repair) report_repair(opt.output_dir, repair_store(dir, campaign, selected, selected.size()));
    Store store(dir, campaign, selected.size(), opt.resume);
    if (steps.after_store) steps.after_store(dir);
    const std::vector<const Case*> todo = cases_to_run(selected, store);

    const int n_threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
    if (!opt.quiet) {
      const std::string counted = steps.what.empty() ? std::to_string(selected.size()) + " cases"
                                                     : steps.what + ": " + std::to_string(selected.size()) + " of " +
                                                           std::to_string(cases.size()) + " cases";
      std::fprintf(stderr, "viaduct run: %s — %s (%zu to run) on %d thread%s → %s\n", printable(campaign.name).c_str(),
                   counted.c_str(), todo.size(), n_threads, n_threads == 1 ? "" : "s", opt.output_dir.c_str());
    }
    const StopOnSignals stop_on_signals;  // from here until the exports are written
    const double wall_s = run_cases(*prepared, todo, selected.size(), store, opt, steps, n_threads);
    const PipelineRun run{campaign, cases, selected, *prepared, store, todo.size(), wall_s, n_threads};
    return steps.exports(run);
  } catch (...) {
    return exit_status_of_current_error("run");
  }
}

// A whole run's exports: cases.csv, metrics.csv, campaign.json, the summary with its verdicts (the
// governing cases rerun with histories, their convergence check), provenance, the optional JUnit file.
static int write_whole_run_exports(const PipelineRun& run, const RunOptions& opt) {
  const Campaign& campaign = run.campaign;
  const std::vector<Case>& cases = run.cases;
  Store& store = run.store;
  const Prepared* prepared = &run.prepared;
  const int n_threads = run.n_threads;
  const double wall = run.wall_s;
  const std::size_t n_run = run.n_run;
  {
    // The rows of this expansion only: an adaptive study's folder also holds the later stages' runs
    // (their indices lie beyond an earlier stage's cases), which the next stage resumes.
    std::vector<CaseResult> results = store.load();
    std::erase_if(results, [&](const CaseResult& r) {
      return r.index < 0 || static_cast<std::size_t>(r.index) >= cases.size() ||
             cases[static_cast<std::size_t>(r.index)].key != r.key;
    });
    const std::filesystem::path dir(opt.output_dir);
    write_file_atomically(dir / "cases.csv", cases_csv(campaign, cases, prepared->columns, results));
    write_file_atomically(dir / "metrics.csv", metrics_csv(campaign, cases, results));
    write_file_atomically(dir / "campaign.json", campaign.normalised.dump(1) + "\n");
    Summary summary = summarise(*prepared, cases, results);
    // A stop asked for after the last case (issue 38: Slurm's SIGTERM) starts no post-run work — the
    // governing reruns, the convergence and section checks cost several cases each: interrupted, as a
    // run stopped among its cases is; --resume finds every case stored and does them then.
    if (summary.complete && stop_requested().load()) {
      std::fprintf(stderr,
                   "viaduct run: stopped with all %zu cases finished (kept in %s/results.sqlite), before the checks "
                   "that rerun the governing cases; continue with --resume\n",
                   results.size(), opt.output_dir.c_str());
      return 3;
    }
    if (summary.complete) {
      // The verdicts' governing cases rerun with their histories, kept for the report whatever
      // keep_histories says, and compared with their refined reruns (issue 19).
      // Every rerun of the checks is made first, side by side on the run's threads (issue 41).
      const PostRunReruns reruns = post_run_reruns(summary, *prepared, cases, results, n_threads);
      for (const auto& [key, r] : reruns.governing)
        if (r.status == "ok" && !r.history_csv.empty()) store.insert_history(key, r.history_csv);
      post_run_checks(summary, *prepared, cases, results, reruns);
    }
    // What produced these results (issue 19). The one block of summary.json that differs between runs of
    // the same campaign (date, host, threads, ranks): byte comparisons of results leave it out.
    summary.json["provenance"] = run_provenance_of(campaign, summary, n_threads, opt);
    store.record_export(summary.json["provenance"],
                        summary.json.contains("verdicts") ? summary.json["verdicts"] : nlohmann::json(),
                        summary.json.contains("uncertainty") ? summary.json["uncertainty"] : nlohmann::json(),
                        summary.json.contains("design_load_effects") ? summary.json["design_load_effects"] : nlohmann::json());
    write_file_atomically(dir / "summary.json", summary.json.dump(1) + "\n");
    if (!opt.junit_path.empty()) write_file_atomically(opt.junit_path, junit_xml(campaign, summary.verdicts));

    if (!summary.complete) {
      std::fprintf(stderr,
                   "viaduct run: stopped with %zu of %zu cases finished (kept in %s/results.sqlite); "
                   "continue with --resume\n",
                   results.size(), cases.size(), opt.output_dir.c_str());
      return 3;
    }
    if (!opt.quiet) {
      print_run_result(campaign, cases, summary, wall, n_threads, n_run);
      std::printf("  outputs in %s/ (results.sqlite, cases.csv, summary.json, campaign.json)\n", opt.output_dir.c_str());
    }
    if (summary.n_failed > 0) {
      std::fprintf(stderr, "viaduct run: %d case(s) failed (status and message in results.sqlite and cases.csv)\n",
                   summary.n_failed);
      return 3;
    }
    return summary.passed() ? 0 : 1;
  }
}

// "uncertain": {"adaptive": …} (campaigns/file/uncertain.hpp): stages of initial, 2·initial … samples, each a
// whole run of the campaign with that N into the same folder (the next resumes the last: a Sobol'
// design's first N runs are any longer design's), until the summary says the target is reached or
// max_samples ran. Anything the parser refuses is refused by the first stage.
static int run_adaptive(nlohmann::json stage, const RunOptions& opt, const PipelineSteps& steps) {
  nlohmann::json& u = stage["uncertain"];
  nlohmann::json& a = u["adaptive"];
  const bool readable = a.is_object() && u.contains("samples") && u["samples"].is_number_integer() &&
                        (!a.contains("max_samples") || a["max_samples"].is_number_integer()) &&
                        (!a.contains("initial_samples") || a["initial_samples"].is_number_integer());
  if (!readable) return run_pipeline(stage, opt, steps);  // the parser names what is wrong
  const long max_n = a.contains("max_samples") ? a["max_samples"].get<long>() : u["samples"].get<long>();
  long n = a.contains("initial_samples") ? a["initial_samples"].get<long>() : std::min(16L, max_n);
  a["max_samples"] = max_n;
  a["initial_samples"] = n;
  RunOptions o = opt;
  // SIGINT/SIGTERM at any point of the study, also between two stages (Slurm's time limit used to be
  // lost there): the stage in hand stops as a single run does, and no further stage starts.
  const StopOnSignals stop_on_signals;
  for (;;) {
    u["samples"] = std::min(n, max_n);
    const int status = run_pipeline(stage, o, steps);
    if (status >= 2) return status;
    if (stop_requested().load()) {
      std::fprintf(stderr,
                   "viaduct run: adaptive sampling: stopped after the stage of %ld samples (kept in %s/results.sqlite); "
                   "continue with --resume\n",
                   std::min(n, max_n), opt.output_dir.c_str());
      return 3;
    }
    nlohmann::json s;
    try {
      s = read_json_file((std::filesystem::path(opt.output_dir) / "summary.json").string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "viaduct run: adaptive sampling: cannot read the stage's summary.json: %s\n",
                   printable(e.what()).c_str());
      return 3;
    }
    const nlohmann::json& ad = s["uncertainty"]["adaptive"];
    if (!ad.is_object() || ad.value("reached", false) || n >= max_n) return status;
    if (!opt.quiet)
      std::printf("viaduct run: adaptive sampling: %ld samples give a half width of %.4g > %.4g; continuing with %ld\n",
                  std::min(n, max_n), ad["stages"].back().value("half_width", 0.0), ad.value("half_width", 0.0),
                  std::min(2 * n, max_n));
    n *= 2;
    o.resume = true;
  }
}

int run_campaign_cli(const nlohmann::json& root, const RunOptions& opt) {
  PipelineSteps steps;
  steps.exports = [&opt](const PipelineRun& run) { return write_whole_run_exports(run, opt); };
  if (root.is_object() && root.contains("uncertain") && root["uncertain"].is_object() && root["uncertain"].contains("adaptive"))
    return run_adaptive(root, opt, steps);
  return run_pipeline(root, opt, steps);
}

}  // namespace viaduct::campaigns
