#include "campaigns/run/mpi_runner.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "campaigns/file/parallel.hpp"
#include "campaigns/run/line.hpp"
#include "campaigns/run/shard.hpp"

#ifdef VIADUCT_WITH_MPI
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <deque>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "campaigns/run/mpi_wire.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"
#endif

namespace viaduct::campaigns {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

int launcher_world_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"})
    if (const char* s = std::getenv(v)) {
      const int n = std::atoi(s);
      if (n > 0) return n;
    }
  return 1;
}

#ifndef VIADUCT_WITH_MPI

bool built_with_mpi() { return false; }

int run_campaign_mpi(const nlohmann::json& campaign, const RunOptions& options, bool& is_root) {
  is_root = true;
  const int n = launcher_world_size();
  if (n <= 1) return run_whole_campaign_cli(campaign, options);
  // N copies of a whole run into one folder would race on the store: refuse them all.
  std::fprintf(stderr,
               "viaduct: input error at mpirun: found %d processes, expected 1: this viaduct is built without "
               "MPI (configure with -DVIADUCT_WITH_MPI=ON), or split the campaign with --shard i/N\n",
               n);
  return 2;
}

int run_line_mpi(const nlohmann::json& line, const RunOptions& options, const LineReportHook& after_bridge, bool& is_root) {
  is_root = true;
  const int n = launcher_world_size();
  if (n <= 1) return run_line_cli(line, options, after_bridge);
  std::fprintf(stderr,
               "viaduct: input error at mpirun: found %d processes, expected 1: this viaduct is built without "
               "MPI (configure with -DVIADUCT_WITH_MPI=ON), or split the line with --shard i/N\n",
               n);
  return 2;
}

#else

bool built_with_mpi() { return true; }

namespace {

using namespace mpi_wire;

extern "C" void on_worker_stop_signal(int) { stop_requested().store(true); }

// ---- Rank 0: hands out the blocks, to the workers' slots and to its own threads, stores the results ----

using Block = std::vector<const Case*>;

struct Dispatch {
  std::mutex m;
  std::vector<Block> todo;  // longest first, as the cases were ordered
  std::size_t next = 0;
  bool failed = false;
  std::optional<InputError> input_error;
  std::string error;  // other failures (the store)
  const Block* take() {
    std::lock_guard<std::mutex> lock(m);
    if (failed || stop_requested().load() || next >= todo.size()) return nullptr;
    return &todo[next++];
  }
  void fail(const std::exception& e) {
    std::lock_guard<std::mutex> lock(m);
    if (!failed) {
      if (const auto* ie = dynamic_cast<const InputError*>(&e)) input_error = *ie;
      else error = e.what();
    }
    failed = true;
  }
};

// Serves every worker until each has said BYE; with a Prepared, also runs blocks on `threads` local
// threads and stores every result through `store`. Without one (rank 0 stopped before its loop: bad
// input, a store conflict) it only answers "none left", so the workers end. Throws the first error.
// The blocks are sized as on one process for every thread of the job (threads × ranks: the workers
// run as many as rank 0, run_campaign_mpi).
// Rank 0's side of the job: the blocks handed out to its own threads and the workers' slots, every
// result stored as it comes (serve).
class Coordinator {
 public:
  Coordinator(int n_ranks, const Prepared* prepared, const std::vector<const Case*>& todo, int threads, int block_size,
              bool quiet, const std::function<void(const Case&, const CaseResult&)>& store)
      : n_ranks_(n_ranks), prepared_(prepared), quiet_(quiet), store_(store) {
    if (prepared) {
      d_.todo = blocks_for_threads(*prepared, todo, threads * n_ranks, block_size);
      if (!quiet)
        std::fprintf(stderr, "viaduct run: MPI: %zu cases in %zu blocks (cases that share a step matrix run together)\n",
                     todo.size(), d_.todo.size());
    }
    for (const Case* c : todo) {
      if (static_cast<std::size_t>(c->index) >= by_index_.size()) by_index_.resize(c->index + 1, nullptr);
      by_index_[c->index] = c;
    }
    if (prepared)
      for (int t = 0; t < threads; ++t) start_thread();
  }
  // Left by an exception (a malformed message, a failed send): no block is handed out any more, and the
  // local threads end their current one and are joined (a joinable thread's destructor would abort).
  ~Coordinator() {
    bool joinable = false;
    for (const auto& t : pool_) joinable = joinable || t.joinable();
    if (!joinable) return;
    d_.fail(std::runtime_error("MPI: rank 0 stopped serving"));
    for (auto& t : pool_)
      if (t.joinable()) t.join();
  }
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  // Until every worker has said BYE, the local threads have ended and their results are stored.
  void run() {
    Nap nap;
    while (true) {
      bool busy = store_local_results();
      MPI_Status st;
      if (auto msg = poll(MPI_ANY_SOURCE, MPI_ANY_TAG, st)) {
        busy = true;
        Reader rd{*msg};
        if (st.MPI_TAG == tag_bye) on_bye(rd, st.MPI_SOURCE);
        else if (st.MPI_TAG == tag_work) on_work(rd, st.MPI_SOURCE);
      }
      if (byes_ == n_ranks_ - 1 && running_.load() == 0) {
        std::lock_guard<std::mutex> lock(results_m_);
        if (local_results_.empty()) break;
      }
      if (busy) nap.reset();
      else nap();
    }
  }

  // The threads joined, the workers' notes and the scheduler's overhead said; throws the first error.
  void finish() {
    for (auto& t : pool_) t.join();
    if (prepared_ && !quiet_) {
      for (const auto& n : worker_notes_)
        std::fprintf(stderr, "viaduct run: %s (its share ran on the other ranks)\n", printable(n).c_str());
      // The scheduler's overhead as a worker sees it: the round trip to rank 0 for its next block.
      if (n_waits_ > 0)
        std::fprintf(stderr,
                     "viaduct run: MPI: %ld hand-outs to %d worker rank%s, %.3f ms wait per block on average "
                     "(a worker's thread between handing in a block and receiving the next)\n",
                     n_waits_, n_ranks_ - 1, n_ranks_ == 2 ? "" : "s", wait_s_ / n_waits_ * 1e3);
    }
    if (d_.input_error) throw *d_.input_error;
    if (!d_.error.empty()) throw std::runtime_error(d_.error);
  }

 private:
  void start_thread() {
    ++running_;
    pool_.emplace_back([this] {
      while (const Block* b = d_.take()) {
        try {
          std::vector<CaseResult> r = run_case_block(*prepared_, *b);
          std::lock_guard<std::mutex> lock(results_m_);
          for (std::size_t k = 0; k < r.size(); ++k) local_results_.emplace_back((*b)[k], std::move(r[k]));
        } catch (const std::exception& e) {
          d_.fail(e);
        }
      }
      --running_;
    });
  }
  // The local threads' finished results into the store; whether there were any.
  bool store_local_results() {
    bool any = false;
    for (;;) {
      std::pair<const Case*, CaseResult> item;
      {
        std::lock_guard<std::mutex> lock(results_m_);
        if (local_results_.empty()) break;
        item = std::move(local_results_.front());
        local_results_.pop_front();
      }
      store_one(*item.first, item.second);
      any = true;
    }
    return any;
  }
  void store_one(const Case& c, const CaseResult& r) {
    if (store_failed_) return;  // after a failed write, the error is what is reported
    try {
      store_(c, r);
    } catch (const std::exception& e) {
      store_failed_ = true;
      d_.fail(e);
    }
  }
  void on_bye(Reader& rd, int source) {
    ++byes_;
    const std::uint8_t flags = rd.u8();
    wait_s_ += rd.f64();
    n_waits_ += rd.i32();
    if (flags & has_error) worker_notes_.push_back("rank " + std::to_string(source) + ": " + rd.str());
  }
  // A worker's block (its results or its error) and, if it asks, its next block — handed out before
  // the store's commits, so that the worker computes meanwhile.
  void on_work(Reader& rd, int source) {
    const std::int32_t slot = rd.i32();
    const std::uint8_t flags = rd.u8();
    std::vector<CaseResult> results;
    if (flags & has_result)
      for (std::int32_t k = 0, n = rd.i32(); k < n; ++k) results.push_back(get_result(rd));
    if (flags & has_error) {
      const std::string pointer = rd.str(), message = rd.str();
      if (flags & is_failure) d_.fail(std::runtime_error("rank " + std::to_string(source) + ": " + message));
      else d_.fail(InputError(pointer, message));
    }
    if (flags & wants_more) {
      const Block* b = d_.take();
      Writer w;
      w.i32(slot);
      w.i32(b ? static_cast<std::int32_t>(b->size()) : 0);
      if (b)
        for (const Case* c : *b) w.i32(c->index);
      send(w, source, tag_assign);
    }
    for (const CaseResult& r : results) {
      const Case* c = static_cast<std::size_t>(r.index) < by_index_.size() ? by_index_[r.index] : nullptr;
      if (!c || c->key != r.key)
        d_.fail(
            std::runtime_error("MPI: rank " + std::to_string(source) + " returned case " + r.key + ", which was not handed out"));
      else store_one(*c, r);
    }
  }

  const int n_ranks_;
  const Prepared* prepared_;
  const bool quiet_;
  const std::function<void(const Case&, const CaseResult&)>& store_;
  Dispatch d_;
  std::vector<const Case*> by_index_;
  std::mutex results_m_;
  std::deque<std::pair<const Case*, CaseResult>> local_results_;
  std::vector<std::thread> pool_;
  std::atomic<int> running_{0};
  bool store_failed_ = false;
  int byes_ = 0;
  double wait_s_ = 0.0;  // the workers' time between asking for a case and receiving it
  long n_waits_ = 0;
  std::vector<std::string> worker_notes_;
};

void serve(int n_ranks, const Prepared* prepared, const std::vector<const Case*>& todo, int threads, int block_size, bool quiet,
           const std::function<void(const Case&, const CaseResult&)>& store) {
  Coordinator coordinator(n_ranks, prepared, todo, threads, block_size, quiet, store);
  coordinator.run();
  coordinator.finish();
}

int run_root(const nlohmann::json& root, const RunOptions& opt, int n_ranks) {
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  bool served = false;
  RunOptions o = opt;
  o.ranks = n_ranks;
  o.case_loop = [&](const Prepared& p, const std::vector<const Case*>& todo,
                    const std::function<void(const Case&, const CaseResult&)>& store) {
    served = true;
    serve(n_ranks, &p, todo, threads, opt.block, opt.quiet, store);
  };
  if (!opt.quiet)
    std::fprintf(stderr, "viaduct run: MPI, %d ranks × %d thread%s (rank 0 hands out the cases and writes the store)\n", n_ranks,
                 threads, threads == 1 ? "" : "s");
  const int status = run_whole_campaign_cli(root, o);
  if (!served) serve(n_ranks, nullptr, {}, 0, opt.block, true, {});  // release the workers
  return status;
}

// ---- The other ranks: compute what rank 0 hands out ----

// One compute thread's exchange with the worker's main thread (the only one that talks MPI,
// MPI_THREAD_FUNNELED): the block it is to run, and what it handed in.
struct WorkerSlot {
  std::vector<int> assigned;  // the case indices of a block to run, empty: none
  bool done = false;          // rank 0 has no more for this slot
  std::optional<std::vector<CaseResult>> result;
  std::optional<BlockError> error;
  std::chrono::steady_clock::time_point
      idle_since;  // handed in its last case (the first wait, rank 0 starting up, is not counted)
  bool counted = false;
};

struct WorkerSlots {
  std::vector<WorkerSlot> slots;
  std::mutex m;
  std::condition_variable work_cv, comm_cv;
  double wait_s = 0.0;  // a compute thread idle between handing in a case and receiving the next
  std::int32_t n_waits = 0;
  int finished = 0;  // slots rank 0 (or a stop) has closed
};

// A compute thread: runs each block its slot is given until the slot is done.
void compute_blocks(WorkerSlots& w, int t, const Prepared& prepared, const std::vector<Case>& cases) {
  std::unique_lock<std::mutex> lock(w.m);
  WorkerSlot& slot = w.slots[static_cast<std::size_t>(t)];
  while (true) {
    w.work_cv.wait(lock, [&] { return slot.done || !slot.assigned.empty(); });
    if (slot.done) return;
    const std::vector<int> indices = std::move(slot.assigned);
    slot.assigned.clear();
    lock.unlock();
    std::optional<std::vector<CaseResult>> r;
    std::optional<BlockError> err;
    try {
      // An index beyond this rank's expansion (a campaign read differently here) is an error sent to
      // rank 0, not an exception out of the thread.
      std::vector<const Case*> block;
      for (const int index : indices) block.push_back(&cases.at(static_cast<std::size_t>(index)));
      r = run_case_block(prepared, block);
    } catch (const InputError& e) {
      err = BlockError{e.pointer(), std::string(e.what()).substr(e.pointer().size() + 2), true};
    } catch (const std::exception& e) {
      err = BlockError{"", e.what(), false};
    }
    lock.lock();
    slot.result = std::move(r);
    slot.error = std::move(err);
    slot.idle_since = std::chrono::steady_clock::now();
    slot.counted = true;
    w.comm_cv.notify_one();
  }
}

// To rank 0: a slot's results or error, and whether it wants another block.
void send_work(int slot, const std::vector<CaseResult>* r, const BlockError* err, bool more) {
  Writer w;
  w.i32(slot);
  w.u8(static_cast<std::uint8_t>((r ? has_result : 0) | (more ? wants_more : 0) | (err ? has_error : 0) |
                                 (err && !err->input ? is_failure : 0)));
  if (r) {
    w.i32(static_cast<std::int32_t>(r->size()));
    for (const CaseResult& c : *r) put_result(w, c);
  }
  if (err) {
    w.str(err->pointer);
    w.str(err->message);
  }
  send(w, 0, tag_work);
}

// Sends what the compute threads handed in; a slot that stops asking (a stop request, an error) is
// done. True if there was anything.
bool hand_in(WorkerSlots& w) {
  bool busy = false;
  for (std::size_t t = 0; t < w.slots.size(); ++t) {
    std::optional<std::vector<CaseResult>> r;
    std::optional<BlockError> err;
    {
      std::lock_guard<std::mutex> lock(w.m);
      if (!w.slots[t].result && !w.slots[t].error) continue;
      r = std::move(w.slots[t].result);
      err = std::move(w.slots[t].error);
      w.slots[t].result.reset();
      w.slots[t].error.reset();
    }
    busy = true;
    const bool more = !stop_requested().load() && !err;
    send_work(static_cast<int>(t), r ? &*r : nullptr, err ? &*err : nullptr, more);
    if (!more) {
      std::lock_guard<std::mutex> lock(w.m);
      w.slots[t].done = true;
      ++w.finished;
      w.work_cv.notify_all();
    }
  }
  return busy;
}

// Gives a block rank 0 sent to its slot (an empty one closes the slot). True if one arrived.
bool take_assignment(WorkerSlots& w) {
  MPI_Status st;
  const auto msg = poll(0, tag_assign, st);
  if (!msg) return false;
  Reader rd{*msg};
  const int slot = rd.i32(), n = rd.i32();
  std::vector<int> block;
  for (int k = 0; k < n; ++k) block.push_back(rd.i32());
  std::lock_guard<std::mutex> lock(w.m);
  WorkerSlot& s = w.slots.at(static_cast<std::size_t>(slot));
  if (block.empty()) {
    s.done = true;
    ++w.finished;
  } else {
    s.assigned = std::move(block);
    if (s.counted) {
      w.wait_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - s.idle_since).count();
      ++w.n_waits;
    }
  }
  w.work_cv.notify_all();
  return true;
}

// Like rank 0: SIGINT/SIGTERM finish the cases in flight and send them, then stop asking.
void install_worker_stop_signals() {
  stop_requested().store(false);
  struct sigaction sa {};
  sa.sa_handler = on_worker_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void send_bye(const std::string& note, double wait_s, std::int32_t n_waits) {
  Writer w;
  w.u8(note.empty() ? 0 : has_error);
  w.f64(wait_s);
  w.i32(n_waits);
  if (!note.empty()) w.str(note);
  send(w, 0, tag_bye);
}

int run_worker(const nlohmann::json& root, const RunOptions& opt) {
  std::unique_ptr<Campaign> campaign;
  std::vector<Case> cases;
  std::unique_ptr<Prepared> prepared;
  std::string prepare_error;
  try {
    campaign = std::make_unique<Campaign>(parse_campaign(root, opt.base_dir));
    cases = expand_cases(*campaign);
    prepared = prepare(*campaign);
  } catch (const std::exception& e) {
    prepare_error = e.what();  // rank 0 meets the same and reports it; else it is told in the BYE
  }
  if (!prepared) {
    send_bye("could not prepare the campaign: " + prepare_error, 0.0, 0);
    return 0;
  }
  install_worker_stop_signals();
  // One slot per compute thread; this (the main) thread alone talks MPI (MPI_THREAD_FUNNELED).
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  WorkerSlots w;
  w.slots.resize(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back([&, t] { compute_blocks(w, t, *prepared, cases); });
  for (int t = 0; t < threads; ++t) send_work(t, nullptr, nullptr, true);
  Nap nap;
  while (w.finished < threads) {
    bool busy = hand_in(w);
    busy = take_assignment(w) || busy;
    if (busy) {
      nap.reset();
    } else {
      // Nap, but wake at once when a compute thread hands in a result.
      std::unique_lock<std::mutex> lock(w.m);
      w.comm_cv.wait_for(lock, nap.d, [&] {
        for (const auto& sl : w.slots)
          if (sl.result || sl.error) return true;
        return false;
      });
      nap.d = std::min(nap.d * 2, std::chrono::microseconds(1000));
    }
  }
  for (auto& t : pool) t.join();
  send_bye("", w.wait_s, w.n_waits);
  return 0;
}

}  // namespace

namespace {

// The start of the job's one MPI lifetime (MPI_Init_thread), whatever it runs: a campaign or a line's
// campaigns one after another over the same communicator. Sets rank, size and the threads per rank in `o`;
// returns -1 to go on, else the exit status (every rank alike, MPI already finalized).
int start_mpi_world(const RunOptions& opt, RunOptions& o, int& rank, int& size) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // The ranks on one host share its cores (issue 18): by default each takes its share; an explicit
  // --threads beyond the command line's bound per host, max(64, 4 × cores), is refused on every rank alike
  // (decided from the busiest host, so that no rank waits for one that stopped).
  o = opt;
  MPI_Comm host;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &host);
  int local = 1;
  MPI_Comm_size(host, &local);
  MPI_Comm_free(&host);
  const int cores = std::max(1, omp_get_num_procs());
  const int bound = std::max(64, 4 * cores);
  const bool refuse = o.threads > 0 && static_cast<long>(o.threads) * local > bound;
  int mine = refuse ? rank : size, first_refusing = size;  // one message: the lowest refusing rank's
  MPI_Allreduce(&mine, &first_refusing, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first_refusing < size) {
    if (rank == first_refusing)
      std::fprintf(stderr,
                   "viaduct: input error at --threads: found %d threads × %d ranks on this host = %ld, expected at "
                   "most %d (max(64, 4 × %d cores)): fewer ranks per host or fewer threads\n",
                   o.threads, local, static_cast<long>(o.threads) * local, bound, cores);
    MPI_Finalize();
    return 2;
  }
  if (o.threads == 0 && local > 1) {
    o.threads = std::max(1, cores / local);
    if (rank == 0 && !o.quiet)
      std::fprintf(stderr, "viaduct run: MPI: %d ranks share this host's %d cores: %d thread%s each (--threads overrides)\n",
                   local, cores, o.threads, o.threads == 1 ? "" : "s");
  }
  if (o.threads > 0) parallel_threads() = o.threads;  // parse and prepare too keep to the rank's share
  if (provided < MPI_THREAD_FUNNELED) {
    if (rank == 0) std::fprintf(stderr, "viaduct: run failed: the MPI library offers no thread support (MPI_THREAD_FUNNELED)\n");
    MPI_Finalize();
    return 3;
  }
  return -1;
}

// The end of the job's MPI lifetime: every rank exits with rank 0's status; the others wait without
// spinning while rank 0 exports.
int finish_mpi_world(int status) {
  MPI_Request req;
  MPI_Ibcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD, &req);
  for (int done = 0;;) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  MPI_Finalize();
  return status;
}

// ---- A line (issue 41): whole bridges handed out longest first, each run by one rank alone ----
//
// LINE_ASK (worker → rank 0): the bridge it ran last (-1: none) and its exit status, and whether it wants
// another. LINE_BRIDGE (rank 0 → worker): the next bridge's index, -1 when none is left (or the line stops).

// Rank 0's side: its own bridges on a compute thread (the main thread alone talks MPI, MPI_THREAD_FUNNELED),
// the workers served from the same longest-first queue until each has been told "none left".
void schedule_line_bridges(int n_ranks, const std::vector<LineBridge>& bridges, std::vector<int>& statuses,
                           const std::function<int(std::size_t)>& run_one, const RunOptions& opt) {
  const std::vector<std::size_t> order = longest_first(bridges, opt);
  std::mutex m;
  std::size_t next = 0;
  bool halted = false;  // a bridge's folder refused (exit 2) or the run stopped: no further bridge starts
  const auto take = [&]() -> long {
    std::lock_guard<std::mutex> lock(m);
    if (halted || stop_requested().load() || next >= order.size()) return -1;
    return static_cast<long>(order[next++]);
  };
  const auto record = [&](std::size_t i, int status) {
    std::lock_guard<std::mutex> lock(m);
    statuses.at(i) = status;
    if (status == 2 || (status == 3 && stop_requested().load())) halted = true;
  };
  std::atomic<bool> local_done{false};
  std::thread local([&] {
    for (long i; (i = take()) >= 0;) {
      int status = 3;
      try {
        status = run_one(static_cast<std::size_t>(i));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "viaduct: run failed: bridge %s: %s\n", bridges[static_cast<std::size_t>(i)].name.c_str(), e.what());
      }
      record(static_cast<std::size_t>(i), status);
    }
    local_done.store(true);
  });
  int closed = 0;
  Nap nap;
  while (closed < n_ranks - 1 || !local_done.load()) {
    MPI_Status st;
    if (auto msg = poll(MPI_ANY_SOURCE, tag_line_ask, st)) {
      nap.reset();
      Reader rd{*msg};
      const std::int32_t ran = rd.i32(), status = rd.i32();
      const bool more = rd.u8() != 0;
      if (ran >= 0 && static_cast<std::size_t>(ran) < bridges.size()) record(static_cast<std::size_t>(ran), status);
      if (!more) {
        ++closed;
        continue;
      }
      const long i = take();
      if (i < 0) ++closed;
      else if (!opt.quiet)
        std::fprintf(stderr, "viaduct run: line: bridge %ld of %zu, %s, to rank %d\n", i + 1, bridges.size(),
                     bridges[static_cast<std::size_t>(i)].name.c_str(), st.MPI_SOURCE);
      Writer w;
      w.i32(static_cast<std::int32_t>(i));
      send(w, st.MPI_SOURCE, tag_line_bridge);
    } else {
      nap();
    }
  }
  local.join();
}

// Tells every worker that asks "none left" (rank 0 refused the line before its first bridge).
void release_line_workers(int n_ranks) {
  Nap nap;
  for (int closed = 0; closed < n_ranks - 1;) {
    MPI_Status st;
    if (auto msg = poll(MPI_ANY_SOURCE, tag_line_ask, st)) {
      Reader rd{*msg};
      (void)rd.i32();
      (void)rd.i32();
      ++closed;
      if (rd.u8() == 0) continue;
      Writer w;
      w.i32(-1);
      send(w, st.MPI_SOURCE, tag_line_bridge);
    } else {
      nap();
    }
  }
}

// A worker: asks for a bridge, runs it alone into its folder (its own threads, its own store), hands in
// its status with the next ask, until rank 0 has none left.
void run_line_worker(const nlohmann::json& line, const RunOptions& opt, const LineReportHook& after_bridge) {
  std::vector<LineBridge> bridges;
  try {
    bridges = line_bridges(line, opt.base_dir);
  } catch (const std::exception&) {
    // rank 0 reads the same table, reports it and hands out nothing
  }
  install_worker_stop_signals();
  std::int32_t ran = -1, status = 0;
  for (;;) {
    const bool more = !stop_requested().load();
    Writer w;
    w.i32(ran);
    w.i32(status);
    w.u8(more ? 1 : 0);
    send(w, 0, tag_line_ask);
    if (!more) return;
    Nap nap;
    std::optional<std::vector<char>> msg;
    MPI_Status st;
    while (!(msg = poll(0, tag_line_bridge, st))) nap();
    Reader rd{*msg};
    const std::int32_t i = rd.i32();
    if (i < 0) return;
    ran = i;
    if (static_cast<std::size_t>(i) >= bridges.size()) {
      std::fprintf(stderr, "viaduct: run failed: MPI: bridge %d handed out, this rank read %zu bridges\n", i + 1, bridges.size());
      status = 3;
      continue;
    }
    try {
      status = run_line_bridge(bridges, static_cast<std::size_t>(i), opt, after_bridge);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "viaduct: run failed: bridge %s: %s\n", bridges[static_cast<std::size_t>(i)].name.c_str(), e.what());
      status = 3;
    }
  }
}

}  // namespace

int run_campaign_mpi(const nlohmann::json& root, const RunOptions& opt, bool& is_root) {
  RunOptions o;
  int rank = 0, size = 1;
  const int refused = start_mpi_world(opt, o, rank, size);
  is_root = rank == 0;
  if (refused >= 0) return refused;
  int status = 0;
  if (size == 1) {
    status = run_whole_campaign_cli(root, o);
  } else if (rank == 0) {
    status = run_root(root, o, size);
  } else {
    RunOptions quiet = o;
    quiet.quiet = true;
    status = run_worker(root, quiet);
  }
  return finish_mpi_world(status);
}

int run_line_mpi(const nlohmann::json& line, const RunOptions& opt, const LineReportHook& after_bridge, bool& is_root) {
  RunOptions o;
  int rank = 0, size = 1;
  const int refused = start_mpi_world(opt, o, rank, size);
  is_root = rank == 0;
  if (refused >= 0) return refused;
  int status = 0;
  if (size == 1) {
    status = run_line_cli(line, o, after_bridge);
  } else if (rank == 0) {
    o.ranks = 1;  // each bridge runs on one rank alone: its summary.json as a single process's
    if (!o.quiet)
      std::fprintf(stderr, "viaduct run: MPI line, %d ranks × %d thread%s: whole bridges handed out longest first\n", size,
                   o.threads > 0 ? o.threads : omp_get_max_threads(), o.threads == 1 ? "" : "s");
    bool scheduled = false;
    status = run_line_cli(
        line, o, after_bridge,
        [&](const std::vector<LineBridge>& bridges, std::vector<int>& statuses, const std::function<int(std::size_t)>& run_one) {
          scheduled = true;
          schedule_line_bridges(size, bridges, statuses, run_one, o);
        });
    if (!scheduled) release_line_workers(size);
  } else {
    RunOptions quiet = o;
    quiet.quiet = true;
    run_line_worker(line, quiet, after_bridge);
  }
  return finish_mpi_world(status);
}

#endif

}  // namespace viaduct::campaigns
