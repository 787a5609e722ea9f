#pragma once
// The cases of a campaign, computed: the immutable, shared models built once (track + bridge FE model, bare
// bridge and its modal bases, multibody trains, one psd synthesis plan per band set), then each case — or
// a block of cases through one time loop — on OpenMP threads. Each case owns its state and its sampled
// profile (style.md rules 4–6): a case's metrics are a pure function of (campaign, case), so any thread
// count gives the same rows and any case re-run alone gives the same metrics.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "campaigns/cases/case_result.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "engine/irregularity.hpp"
#include "engine/structure.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "psd/realisation.hpp"

namespace viaduct::campaigns {

// Everything the cases share, built once, immutable afterwards (the modal bases point into `bare`, so
// a Prepared is not movable: hold it by unique_ptr).
struct Prepared {
  const Campaign* campaign = nullptr;
  std::unique_ptr<StructureModel> fe;    // track + bridge as given (bare when track is null)
  std::unique_ptr<StructureModel> bare;  // the deck with the track mass, no track DOFs: modal groups (modal_bridge)
  std::vector<std::unique_ptr<eurocode::ModalBasis>> modal;  // per group; null unless modal
  // Per group: its passages' run-invariant part (modal_run_options; issue 41); null unless modal, or where
  // the options are refused (each case then reports why, as it runs).
  std::vector<std::unique_ptr<eurocode::ModalPassagePlan>> modal_plan;
  std::vector<std::vector<std::unique_ptr<TrainModel>>> multibody;  // [group][train]; null unless interaction
  std::vector<std::unique_ptr<psd::SynthesisPlan>> plans;           // per band set; null for smooth
  double profile_x0_m = 0.0;                                        // the rail's start (x of profile sample 0)
  double acceleration_cutoff_hz = 0.0;  // band limit of FE deck accelerations (EN 1990 A2.4.4.2.1(4)P), nominal bridge
  // Bridge variants v >= 1 (Campaign::variants): their models and cut-offs; [0] of each is unused.
  std::vector<std::unique_ptr<StructureModel>> variant_fe, variant_bare;
  std::vector<double> variant_cutoff_hz;
  const StructureModel& fe_of(int v) const { return v == 0 ? *fe : *variant_fe.at(static_cast<std::size_t>(v)); }
  // A deck of several tracks (issue 40): variant v's FE model with track k >= 1 loaded, at [v][k] ([v][0] unused).
  std::vector<std::vector<std::unique_ptr<StructureModel>>> track_fe;
  const StructureModel& fe_of(const TrainGroup& g) const {
    return g.loaded_track == 0 ? fe_of(g.variant)
                               : *track_fe.at(static_cast<std::size_t>(g.variant)).at(static_cast<std::size_t>(g.loaded_track));
  }
  const StructureModel& bare_of(int v) const { return v == 0 ? *bare : *variant_bare.at(static_cast<std::size_t>(v)); }
  // A deck with torsion (issue 40): variant v's modal deck with track k loaded at [v][k] (modal_track_bridge),
  // the modal groups' bridge; empty on a planar deck, whose modal groups run on bare_of.
  std::vector<std::vector<std::unique_ptr<StructureModel>>> modal_track;
  const StructureModel& modal_of(const TrainGroup& g) const {
    if (modal_track.empty()) return bare_of(g.variant);
    return *modal_track.at(static_cast<std::size_t>(g.variant)).at(static_cast<std::size_t>(g.loaded_track));
  }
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
// Prepared keeps a pointer to its campaign: a temporary campaign would dangle (ASan found it twice in tests).
std::unique_ptr<Prepared> prepare(Campaign&& campaign) = delete;

// A deck with torsion (issue 40): the lowest of a model's n_modes lowest modes with more than half its energy
// in the deck's twist (EN 1991-2 Fig. 6.9's n_T), its frequency and 1-based number; none without torsion or
// among those.
struct TorsionalMode {
  double frequency_hz = 0.0;
  int mode = 0;
};
std::optional<TorsionalMode> lowest_torsional_mode(const StructureModel& model, int n_modes = 24);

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

// Set by SIGINT/SIGTERM during a run (run/runner.hpp run_campaign_cli): no new case starts; finished cases are kept.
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
// `store` takes a block's cases and their results (in the block's order), one call per block, one call at a
// time; and, while cases run, an empty block at least every store_tick_s: the moment to commit what is due
// (campaigns/store/store.hpp Store::flush_if_due).
inline constexpr double store_tick_s = 0.05;
using StoreBlock = std::function<void(const std::vector<const Case*>& cases, const std::vector<CaseResult>& results)>;
std::string run_case_loop(const Prepared& prepared, const std::vector<const Case*>& todo, int n_threads, const StoreBlock& store,
                          int block_size = 0);

// Cases that can share one time loop: interaction cases of the same group, train and speed; moving-force
// cases of the same group (one model and time step), whatever their train and speed.
bool blockable(const Prepared& prepared, const Case& a, const Case& b);
// The cases in todo's order as blocks of at most block_size blockable cases (a block keeps the place of
// its first case, so longest-first scheduling holds).
std::vector<std::vector<const Case*>> form_blocks(const Prepared& prepared, const std::vector<const Case*>& todo, int block_size);
// form_blocks with block_size, or for 0 default_block_size halved until there are at least two blocks per thread (n_threads:
// every thread, across ranks too), then the last block halved while that shortens the estimated longest thread (issue 41).
std::vector<std::vector<const Case*>> blocks_for_threads(const Prepared& prepared, const std::vector<const Case*>& todo,
                                                         int n_threads, int block_size);
// Runs a block's cases (run_case for a single case or a modal block); results in its order. keep_history
// as run_case's, for every case of the block.
std::vector<CaseResult> run_case_block(const Prepared& prepared, const std::vector<const Case*>& block,
                                       bool keep_history = false);
// Cases run as the case loop runs them, on the calling thread: blockable ones together (form_blocks,
// default_block_size), each bit-identical to it alone. The post-run checks' reruns (issue 41); results in
// the cases' order.
std::vector<CaseResult> run_cases_in_blocks(const Prepared& prepared, const std::vector<Case>& cases, bool keep_history = false);

}  // namespace viaduct::campaigns
