#pragma once
// Shared by the campaign tests: a small, fast campaign with every kind of group, temporary folders,
// file reading, a CSV reader and running the built `viaduct` program.
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace campaign_test {

// 20 m bridge on a 40 m track: two HSLM trains on the modal solver (14 cases), a multibody coach's axle
// loads as moving forces (2) and the same coach with interaction on the smooth rail and on 4
// realisations of two nested band sets (2 + 16): 34 cases, a few seconds.
inline nlohmann::json small_campaign() {
  return nlohmann::json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test: small mixed campaign",
 "bridge": {"mass_includes_track": false, "spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0},
 "track": {"preset": "zhai2004", "approach_m": 10, "after_m": 10},
 "solver": {"dt_s": 0.002},
 "interaction_solver": {"dt_s": 0.0002},
 "outputs": {"sections_m": [10.0, 5.0], "wheels": [0, 3]},
 "trains": [
  {"name": "hslm", "solver": "modal", "trains": ["HSLM-A1", "HSLM-A4"], "speeds": {"from_kmh": 150, "to_kmh": 300, "step_kmh": 25}},
  {"name": "forces", "trains": [{"train": "manchester"}], "speeds": {"kmh": [150, 250]}},
  {"name": "ia", "interaction": true, "trains": ["manchester"], "speeds": {"kmh": [150, 250]}}
 ],
 "irregularities": {"smooth": true, "psd": "german_low", "bands": ["D1", ["D1", "D2"]], "sigma_mm": 0.4,
                    "realisations": 4, "seed": 7, "dx_m": 0.1},
 "checks": {"line_speed_kmh": 250, "percentiles": [50, 90]}
})");
}

inline std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("viaduct-campaign-tests-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first column of the first row of a query on a store, read-only: as text ("" when nothing), or as
// the double SQLite stores (its printf does not round-trip: read numbers with this).
inline std::string sqlite_text(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::string out;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 2000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
      const unsigned char* t = sqlite3_column_text(st, 0);
      out = t ? reinterpret_cast<const char*>(t) : "";
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return out;
}
// Runs SQL on a store (read-write, to damage or trim it in a test); "" on success, else SQLite's message.
inline std::string exec_sql(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return "cannot open " + db.string();
  }
  sqlite3_busy_timeout(h, 5000);
  char* err = nullptr;
  const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err);
  const std::string msg = rc == SQLITE_OK ? "" : (err ? err : "error");
  sqlite3_free(err);
  sqlite3_close(h);
  return msg;
}
inline double sqlite_double(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  double out = std::nan("");
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
      out = sqlite3_column_double(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return out;
}

// summary.json without its provenance block (issue 19: date, host, threads, ranks differ between runs of
// one campaign); every other byte is a result and must be identical across threads, ranks, shards and
// resumes. An absent provenance is a finding: the block must be there.
inline std::string summary_results(const std::filesystem::path& p) {
  nlohmann::json j = nlohmann::json::parse(read_file(p));
  if (!j.contains("provenance")) return "summary.json without provenance: " + p.string();
  j.erase("provenance");
  return j.dump(1);
}

inline void write_file(const std::filesystem::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

// Rows of a CSV without quoted fields containing commas (cases.csv quotes none in these tests).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  }
};
inline Csv read_csv(const std::filesystem::path& p) {
  Csv c;
  std::istringstream in(read_file(p));
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (first) c.header = f;
    else c.rows.push_back(f);
    first = false;
  }
  return c;
}

// Starts the built viaduct with args; stdout and stderr to `log`. Returns the child's pid. A non-zero
// file_size_limit sets RLIMIT_FSIZE to that many bytes (SIGXFSZ ignored, so a write fails with EFBIG).
inline pid_t spawn_viaduct(const std::vector<std::string>& args, const std::filesystem::path& log, rlim_t file_size_limit = 0) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    if (file_size_limit > 0) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit r{file_size_limit, file_size_limit};
      setrlimit(RLIMIT_FSIZE, &r);
    }
    std::vector<char*> argv;
    std::string exe = VIADUCT_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    // These tests are about the store and the exports; the report (tests/reports) would only slow them.
    if (!copy.empty() && copy[0] == "run") copy.push_back("--no-report");
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// Waits for the child; its exit status, or 128 + signal.
inline int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

inline int run_viaduct(const std::vector<std::string>& args, const std::filesystem::path& log) {
  return wait_exit(spawn_viaduct(args, log));
}

}  // namespace campaign_test
