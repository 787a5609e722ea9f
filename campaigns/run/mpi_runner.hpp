#pragma once
// `mpirun -np N viaduct run CAMPAIGN.json -o DIR`: one campaign across N processes (docs/cluster.md).
//
// Every rank parses, expands and prepares the campaign itself (the shared models are built per process,
// read-only, as with threads). Rank 0 runs run_campaign_cli as a single process would — validation, the
// store (it is the only writer of DIR/results.sqlite; it alone resumes, counts and exports), progress and
// exports — with its OpenMP loop replaced by a dispatcher (RunOptions::case_loop): it hands out case
// indices one at a time to whichever thread asks (dynamic balancing: cases differ in cost by an order of
// magnitude with train, solver and speed), on the other ranks and on its own threads, and stores each
// result as it arrives. Workers compute with --threads threads each and send back the serialised result.
// A result is a pure function of (campaign, case) and the exports are written from the store in case
// order, so cases.csv and summary.json are byte-identical to a single-process run.
//
// A rank that dies takes the job down (mpirun stops every rank); the store keeps every case committed
// so far, and `mpirun … viaduct run … --resume` hands out only the cases not stored.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "campaigns/run/runner.hpp"

namespace viaduct::campaigns {

// True when the process was started by an MPI launcher (mpirun / mpiexec, or srun with PMI/PMIx).
bool launched_by_mpi();
// The number of processes the launcher started, from its environment; 1 when unknown.
int launcher_world_size();
// Whether this build has the MPI runner (CMake option VIADUCT_WITH_MPI).
bool built_with_mpi();

// The MPI run (MPI_Init … MPI_Finalize inside). Every rank returns rank 0's exit status (as
// run_campaign_cli); `is_root` tells the caller whether it is rank 0 (the one to write the report).
// Without VIADUCT_WITH_MPI: one process runs run_campaign_cli, several are refused (exit 2).
int run_campaign_mpi(const nlohmann::json& campaign, const RunOptions& options, bool& is_root);

// `mpirun -np N viaduct run LINE.json -o DIR` (issue 41): one MPI lifetime for the whole line. Rank 0
// validates every bridge and locks DIR as run_line_cli does, then hands out whole bridges longest first
// (the plan's estimate) to whichever rank asks, itself included; a rank runs its bridge alone into
// DIR/bridges/<name>/ — its own store, threads, post-run reruns, exports and, through after_bridge, report —
// so every bridge's bytes are those of the one-process line run. Rank 0 then writes line_summary.json and
// line.csv from the folders. DIR must be on a file system every rank sees (a cluster's shared one). Every
// rank returns rank 0's status; is_root as run_campaign_mpi's. Without VIADUCT_WITH_MPI: run_line_cli, or
// several processes refused (exit 2).
using LineReportHook = std::function<int(const std::string& dir, int status)>;
int run_line_mpi(const nlohmann::json& line, const RunOptions& options, const LineReportHook& after_bridge, bool& is_root);

}  // namespace viaduct::campaigns
