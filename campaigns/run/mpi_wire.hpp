#pragma once
// The MPI job's messages (internal to campaigns/run/mpi_runner.cpp, built only with VIADUCT_WITH_MPI):
// the tags and flags, a case result's flat byte encoding, sending and polling without a spinning wait.

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "campaigns/cases/case_result.hpp"

namespace viaduct::campaigns::mpi_wire {

// Message tags. WORK (worker → rank 0): a slot (one compute thread of a worker) asks for a block of
// cases, with the results of its last one if any. ASSIGN (rank 0 → worker): a block's case indices for
// the slot, none when none is left. BYE (worker → rank 0): the worker has no slot left waiting; the last
// message it sends. A block (issue 20: cases that share a step matrix, run through one time loop) is the
// unit handed out, so a rank's columns come out bit-identical to the case run alone, as on one process.
constexpr int tag_work = 1, tag_assign = 2, tag_bye = 3;
// A line (mpi_runner.cpp): LINE_ASK (worker → rank 0) and LINE_BRIDGE (rank 0 → worker), whole bridges.
constexpr int tag_line_ask = 4, tag_line_bridge = 5;
// has_error carries a JSON pointer and a message; with is_failure it is a run failure (exit 3), not bad
// input (exit 2).
constexpr std::uint8_t has_result = 1, wants_more = 2, has_error = 4, is_failure = 8;

// A flat byte encoding of CaseResult (doubles as their 8 bytes: the ranks of one job share a machine
// architecture, and the store needs the bits, not a decimal rendering).
struct Writer {
  std::vector<char> bytes;
  void raw(const void* p, std::size_t n) {
    bytes.insert(bytes.end(), static_cast<const char*>(p), static_cast<const char*>(p) + n);
  }
  void i32(std::int32_t v) { raw(&v, sizeof v); }
  void u8(std::uint8_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    const std::uint64_t n = s.size();
    raw(&n, sizeof n);
    raw(s.data(), s.size());
  }
};

struct Reader {
  const std::vector<char>& bytes;
  std::size_t at = 0;
  void raw(void* p, std::size_t n) {
    if (at + n > bytes.size()) throw std::runtime_error("MPI: a truncated message");
    std::memcpy(p, bytes.data() + at, n);
    at += n;
  }
  std::int32_t i32() {
    std::int32_t v;
    raw(&v, sizeof v);
    return v;
  }
  std::uint8_t u8() {
    std::uint8_t v;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    std::uint64_t n;
    raw(&n, sizeof n);
    if (at + n > bytes.size()) throw std::runtime_error("MPI: a truncated message");
    std::string s(bytes.data() + at, n);
    at += n;
    return s;
  }
};

inline void put_result(Writer& w, const CaseResult& r) {
  w.i32(r.index);
  w.str(r.key);
  w.str(r.status);
  w.str(r.message);
  w.i32(static_cast<std::int32_t>(r.metrics.size()));
  for (const auto& [name, value] : r.metrics) {
    w.str(name);
    w.f64(value);
  }
  w.f64(r.wall_time_s);
  w.str(r.history_csv);
}

inline CaseResult get_result(Reader& rd) {
  CaseResult r;
  r.index = rd.i32();
  r.key = rd.str();
  r.status = rd.str();
  r.message = rd.str();
  const int n = rd.i32();
  for (int k = 0; k < n; ++k) {
    std::string name = rd.str();
    r.metrics.emplace_back(std::move(name), rd.f64());
  }
  r.wall_time_s = rd.f64();
  r.history_csv = rd.str();
  return r;
}

inline void send(const Writer& w, int dest, int tag) {
  // MPI counts in int: a block's results with their histories (keep_histories) could pass 2 GB.
  if (w.bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI: a message of " + std::to_string(w.bytes.size()) +
                             " bytes (a block's results and histories), expected at most 2^31 - 1: run with a smaller --block");
  MPI_Send(w.bytes.data(), static_cast<int>(w.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

// A message if one is waiting (MPI_Iprobe), else nothing.
inline std::optional<std::vector<char>> poll(int source, int tag, MPI_Status& st) {
  int flag = 0;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return std::nullopt;
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::vector<char> buf(static_cast<std::size_t>(n));
  MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return buf;
}

// The communicating thread waits by polling with a growing nap rather than in a blocking MPI call:
// OpenMPI's blocking receives spin, and would take a core from the compute threads.
struct Nap {
  std::chrono::microseconds d{20};
  void reset() { d = std::chrono::microseconds(20); }
  void operator()() {
    std::this_thread::sleep_for(d);
    d = std::min(d * 2, std::chrono::microseconds(1000));
  }
};

// What ended a worker's block: bad input (exit 2, with its JSON pointer) or a run failure (exit 3: out of
// memory, a campaign that expands differently on this rank).
struct BlockError {
  std::string pointer, message;
  bool input = true;
};

}  // namespace viaduct::campaigns::mpi_wire
