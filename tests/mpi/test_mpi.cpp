// `mpirun -np N viaduct run` (issue 9) against the single-process run of the same campaign: byte-identical
// cases.csv and summary.json, and a rank killed mid-run then --resume gives the uninterrupted run's store;
// the same for a line (issue 41: whole bridges handed out to the ranks).
// Built only with -DVIADUCT_WITH_MPI=ON; runs the built program under the mpirun CMake found.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "../campaigns/helpers.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using campaign_test::read_file;
using campaign_test::summary_results;

namespace {

// `mpirun -np N [--oversubscribe] [--allow-run-as-root] viaduct ARGS… --no-report`; the child's pid.
pid_t spawn_mpirun(int ranks, const std::vector<std::string>& viaduct_args, const fs::path& log) {
  std::vector<std::string> args = {VIADUCT_MPIEXEC, "-np", std::to_string(ranks), "--oversubscribe"};
  if (::geteuid() == 0) args.push_back("--allow-run-as-root");  // CI runs as root
  args.push_back(VIADUCT_EXE);
  args.insert(args.end(), viaduct_args.begin(), viaduct_args.end());
  args.push_back("--no-report");
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // its own group: a stray rank can be cleaned up with the group
    if (std::FILE* f = std::fopen(log.c_str(), "w")) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(args[0].c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int mpirun(int ranks, const std::vector<std::string>& viaduct_args, const fs::path& log) {
  return campaign_test::wait_exit(spawn_mpirun(ranks, viaduct_args, log));
}

// The store's rows without the wall times: what "the same store" means.
std::vector<std::string> stored_rows(const fs::path& db) {
  std::vector<std::string> rows;
  if (!fs::exists(db)) return rows;
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 2000);
    sqlite3_stmt* s = nullptr;
    // A store killed before its tables were created has no rows; one with a cases table must answer the
    // query (a query that no longer fits the schema must not compare two empty lists).
    bool has_cases = false;
    if (sqlite3_prepare_v2(h, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'cases'", -1, &s, nullptr) ==
        SQLITE_OK)
      has_cases = sqlite3_step(s) == SQLITE_ROW;
    sqlite3_finalize(s);
    s = nullptr;
    const int rc = has_cases
                       ? sqlite3_prepare_v2(h,
                                            "SELECT idx, key, \"group\", train, band, speed_kmh, realisation, seed, status, "
                                            "message, metrics FROM cases ORDER BY idx",
                                            -1, &s, nullptr)
                       : SQLITE_DONE;
    INFO(sqlite3_errmsg(h));
    CHECK((rc == SQLITE_OK || !has_cases));
    if (rc == SQLITE_OK)
      while (sqlite3_step(s) == SQLITE_ROW) {
        std::string row;
        for (int c = 0; c < 11; ++c) {
          const unsigned char* t = sqlite3_column_text(s, c);
          if (c) row += '|';
          if (t) row += reinterpret_cast<const char*>(t);
        }
        rows.push_back(row);
      }
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return rows;
}

// The pid of MPI rank `rank` among the children of `launcher` (mpirun starts the local ranks itself).
pid_t rank_pid(pid_t launcher, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_file(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    std::string state;
    pid_t ppid = 0;
    fields >> state >> ppid;
    if (ppid != launcher) continue;
    const std::string env = read_file(e.path() / "environ");
    std::size_t at = 0;
    while (at < env.size()) {
      const std::size_t end = env.find('\0', at);
      if (env.compare(at, (end == std::string::npos ? env.size() : end) - at, want) == 0) return std::stoi(name);
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
  return 0;
}

// FE moving forces of a long train, 51 cases of about 0.1–0.2 s each: a kill lands mid-campaign.
json slow_campaign() {
  return json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test: MPI kill and resume",
 "bridge": {"mass_includes_track": false, "spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 0.5},
 "track": {"preset": "zhai2004", "approach_m": 10, "after_m": 10},
 "solver": {"dt_s": 0.0005},
 "trains": [{"name": "forces", "trains": [{"train": "ICE2"}], "speeds": {"from_kmh": 150, "to_kmh": 300, "step_kmh": 3}}],
 "checks": {"line_speed_kmh": 250}
})");
}

}  // namespace

TEST_CASE("mpirun -np 2 on the smoke campaign gives the single-process run's cases.csv and summary.json",
          "[mpi][campaigns][slow]") {
  const fs::path dir = campaign_test::temp_dir("mpi-smoke");
  const std::string smoke = std::string(VIADUCT_SOURCE_DIR) + "/examples/smoke.json";
  const fs::path single = dir / "single", ranks = dir / "ranks";
  const int status = campaign_test::run_viaduct({"run", smoke, "-o", single.string(), "--threads", "2"}, dir / "single.log");
  REQUIRE((status == 0 || status == 1));
  CHECK(mpirun(2, {"run", smoke, "-o", ranks.string(), "--threads", "1"}, dir / "ranks.log") == status);
  INFO(read_file(dir / "ranks.log"));
  CHECK(read_file(ranks / "cases.csv") == read_file(single / "cases.csv"));
  CHECK(summary_results(ranks / "summary.json") == summary_results(single / "summary.json"));
  CHECK(read_file(ranks / "campaign.json") == read_file(single / "campaign.json"));
  CHECK(stored_rows(ranks / "results.sqlite") == stored_rows(single / "results.sqlite"));
  CHECK(read_file(dir / "ranks.log").find("MPI, 2 ranks") != std::string::npos);
}

TEST_CASE("Three ranks of two threads each, handed blocks, give the single-process bytes on the mixed campaign",
          "[mpi][campaigns]") {
  const fs::path dir = campaign_test::temp_dir("mpi-mixed");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, campaign_test::small_campaign().dump(1));
  const fs::path single = dir / "single", ranks = dir / "ranks";
  // One process one case at a time against the ranks' blocks (issue 20): the default rule, and 3 cases a
  // block on two ranks of one thread; every column bit-identical to its case alone.
  const int status = campaign_test::run_viaduct({"run", file.string(), "-o", single.string(), "--threads", "1", "--block", "1"},
                                                dir / "single.log");
  REQUIRE((status == 0 || status == 1));
  CHECK(mpirun(3, {"run", file.string(), "-o", ranks.string(), "--threads", "2"}, dir / "ranks.log") == status);
  const std::string log = read_file(dir / "ranks.log");
  INFO(log);
  CHECK(read_file(ranks / "cases.csv") == read_file(single / "cases.csv"));
  CHECK(summary_results(ranks / "summary.json") == summary_results(single / "summary.json"));
  CHECK(stored_rows(ranks / "results.sqlite") == stored_rows(single / "results.sqlite"));
  // Blocks were handed out: fewer blocks than cases.
  const auto at = log.find("viaduct run: MPI: ");
  REQUIRE(at != std::string::npos);
  std::size_t n_cases = 0, n_blocks = 0;
  REQUIRE(std::sscanf(log.c_str() + at, "viaduct run: MPI: %zu cases in %zu blocks", &n_cases, &n_blocks) == 2);
  CHECK(n_blocks < n_cases);
  const fs::path three = dir / "block3";
  CHECK(mpirun(2, {"run", file.string(), "-o", three.string(), "--threads", "1", "--block", "3"}, dir / "block3.log") == status);
  INFO(read_file(dir / "block3.log"));
  CHECK(read_file(three / "cases.csv") == read_file(single / "cases.csv"));
  CHECK(stored_rows(three / "results.sqlite") == stored_rows(single / "results.sqlite"));
}

TEST_CASE("Bad input under mpirun exits 2 on every rank with one message and no store", "[mpi][campaigns][input]") {
  const fs::path dir = campaign_test::temp_dir("mpi-bad");
  json c = slow_campaign();
  c["solver"]["dt_s"] = -1.0;
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, c.dump(1));
  CHECK(mpirun(2, {"run", file.string(), "-o", (dir / "out").string()}, dir / "bad.log") == 2);
  const std::string log = read_file(dir / "bad.log");
  INFO(log);
  const std::string needle = "input error at /solver/dt_s";
  REQUIRE(log.find(needle) != std::string::npos);
  CHECK(log.find(needle, log.find(needle) + 1) == std::string::npos);  // rank 0 alone reports
  CHECK(!fs::exists(dir / "out" / "results.sqlite"));
}

TEST_CASE("Threads beyond the host under mpirun are refused on every rank with one message", "[mpi][campaigns][input]") {
  const fs::path dir = campaign_test::temp_dir("mpi-threads");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, slow_campaign().dump(1));
  // 2 ranks × 64 threads on one host: beyond max(64, 4 × cores) on any machine with fewer than 32 cores.
  const int threads = std::max(64, 4 * static_cast<int>(std::thread::hardware_concurrency()));
  CHECK(mpirun(2, {"run", file.string(), "-o", (dir / "out").string(), "--threads", std::to_string(threads)}, dir / "log") == 2);
  const std::string log = read_file(dir / "log");
  INFO(log);
  const std::string needle = "input error at --threads: found " + std::to_string(threads) + " threads × 2 ranks on this host";
  REQUIRE(log.find(needle) != std::string::npos);
  CHECK(log.find(needle, log.find(needle) + 1) == std::string::npos);
  CHECK(!fs::exists(dir / "out" / "results.sqlite"));
}

TEST_CASE("A rank killed mid-run, then --resume under mpirun, gives the uninterrupted run's store and exports",
          "[mpi][campaigns][resume][slow]") {
  const fs::path dir = campaign_test::temp_dir("mpi-kill");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, slow_campaign().dump(1));
  const int n_cases = 51;
  const fs::path whole = dir / "whole";
  const int status =
      campaign_test::run_viaduct({"run", file.string(), "-o", whole.string(), "--threads", "1"}, dir / "whole.log");
  REQUIRE((status == 0 || status == 1));
  REQUIRE(stored_rows(whole / "results.sqlite").size() == n_cases);

  for (const int victim : {1, 0}) {  // a worker, then the rank that writes the store
    INFO("killed rank " << victim);
    const fs::path out = dir / ("killed" + std::to_string(victim));
    const pid_t launcher = spawn_mpirun(2, {"run", file.string(), "-o", out.string(), "--threads", "1"}, out.string() + ".log");
    const auto t0 = std::chrono::steady_clock::now();
    while (stored_rows(out / "results.sqlite").size() < 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const pid_t rank = rank_pid(launcher, victim);
    REQUIRE(rank > 0);
    ::kill(rank, SIGKILL);
    CHECK(campaign_test::wait_exit(launcher) != 0);  // mpirun takes the job down
    ::kill(-launcher, SIGKILL);                      // nothing of that job may stay behind
    const std::size_t kept = stored_rows(out / "results.sqlite").size();
    CHECK(kept >= 3);
    CHECK(kept < static_cast<std::size_t>(n_cases));  // really mid-campaign
    // Without --resume a stopped run is refused, with it the rest is handed out.
    CHECK(mpirun(2, {"run", file.string(), "-o", out.string(), "--threads", "1"}, out.string() + "-norestart.log") == 2);
    CHECK(stored_rows(out / "results.sqlite").size() == kept);
    CHECK(mpirun(2, {"run", file.string(), "-o", out.string(), "--threads", "1", "--resume"}, out.string() + "-resume.log") ==
          status);
    INFO(read_file(out.string() + "-resume.log"));
    CHECK(stored_rows(out / "results.sqlite") == stored_rows(whole / "results.sqlite"));
    CHECK(read_file(out / "cases.csv") == read_file(whole / "cases.csv"));
    CHECK(summary_results(out / "summary.json") == summary_results(whole / "summary.json"));
  }
}

namespace {

// A line of four small bridges (issue 41): HSLM-A1 on the modal solver at a few speeds; spans of
// 15 to 30 m, so that the longest-first order (the longest span first) is not the line's.
json small_line() {
  return json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test: MPI line",
 "trains": [{"name": "hslm", "solver": "modal", "trains": ["HSLM-A1"]}],
 "speeds": {"eurocode": {"max_line_speed_kmh": 250, "step_kmh": 25, "refine_step_kmh": 5}},
 "checks": {"line_speed_kmh": 250, "statistic": "max"},
 "convergence": false,
 "bridges": [
  {"name": "A", "chainage_km": 1.5, "spans_m": 20, "EI_Nm2": 1.5e11, "mass_kg_per_m": 15000, "damping_ratio": 0.01},
  {"name": "B", "chainage_km": 4.25, "spans_m": [15], "EI_Nm2": 6.0e10, "mass_kg_per_m": 12000, "damping_ratio": 0.015},
  {"name": "C", "chainage_km": 7, "spans_m": [25], "n0_hz": 5.5, "mass_kg_per_m": 18000, "damping_ratio": 0.01,
   "line_speed_kmh": 200},
  {"name": "D", "chainage_km": 9.5, "spans_m": [30], "n0_hz": 4.5, "mass_kg_per_m": 16000, "damping_ratio": 0.01}
 ]
})");
}

}  // namespace

// [slow]: two whole line runs, one of them under mpirun (measured: 7.9 s wall at load average 13 on 2 cores).
TEST_CASE("mpirun -np 2 on a line hands out whole bridges and gives the one-process line's bytes",
          "[mpi][campaigns][line][slow]") {
  const fs::path dir = campaign_test::temp_dir("mpi-line");
  const fs::path file = dir / "line.json";
  campaign_test::write_file(file, small_line().dump(1));
  const fs::path single = dir / "single", ranks = dir / "ranks";
  const int status = campaign_test::run_viaduct({"run", file.string(), "-o", single.string(), "--threads", "2", "--no-report"},
                                                dir / "single.log");
  INFO(read_file(dir / "single.log"));
  REQUIRE((status == 0 || status == 1));
  CHECK(mpirun(2, {"run", file.string(), "-o", ranks.string(), "--threads", "1"}, dir / "ranks.log") == status);
  const std::string log = read_file(dir / "ranks.log");
  INFO(log);
  CHECK(log.find("MPI line, 2 ranks") != std::string::npos);
  CHECK(log.find(", to rank 1") != std::string::npos);  // the worker ran a bridge of its own
  CHECK(read_file(ranks / "line_summary.json") == read_file(single / "line_summary.json"));
  CHECK(read_file(ranks / "line.csv") == read_file(single / "line.csv"));
  for (const char* b : {"A", "B", "C", "D"}) {
    INFO("bridge " << b);
    const fs::path one = single / "bridges" / b, many = ranks / "bridges" / b;
    REQUIRE(fs::exists(many / "cases.csv"));
    CHECK(read_file(many / "cases.csv") == read_file(one / "cases.csv"));
    CHECK(summary_results(many / "summary.json") == summary_results(one / "summary.json"));
    CHECK(stored_rows(many / "results.sqlite") == stored_rows(one / "results.sqlite"));
  }
}

TEST_CASE("A bad bridge row under mpirun exits 2 on every rank with one message and no bridge run",
          "[mpi][campaigns][line][input]") {
  const fs::path dir = campaign_test::temp_dir("mpi-line-bad");
  json line = small_line();
  line["bridges"][2]["mass_kg_per_m"] = "heavy";
  const fs::path file = dir / "line.json";
  campaign_test::write_file(file, line.dump(1));
  CHECK(mpirun(2, {"run", file.string(), "-o", (dir / "out").string()}, dir / "bad.log") == 2);
  const std::string log = read_file(dir / "bad.log");
  INFO(log);
  const std::string needle = "input error at /bridges/2/mass_kg_per_m";
  REQUIRE(log.find(needle) != std::string::npos);
  CHECK(log.find(needle, log.find(needle) + 1) == std::string::npos);  // rank 0 alone reports
  CHECK(!fs::exists(dir / "out" / "bridges" / "A" / "results.sqlite"));
  CHECK(!fs::exists(dir / "out" / "line_summary.json"));
}

// [slow]: three line runs of FE moving-force cases (measured: 20 s wall at load average 13 on 2 cores, ≈ 7 CPU-s).
TEST_CASE("A rank killed mid-line, then --resume under mpirun, gives the one-process line's bytes",
          "[mpi][campaigns][line][resume][slow]") {
  const fs::path dir = campaign_test::temp_dir("mpi-line-kill");
  // Two bridges of slow_campaign's FE moving forces, 21 cases each: each rank runs one, and a kill lands
  // in both.
  json line = slow_campaign();
  line.erase("bridge");
  line["name"] = "test: MPI line kill and resume";
  line["trains"][0]["speeds"]["step_kmh"] = 7.5;
  line["convergence"] = false;  // the post-run reruns are not what this test is about
  line["bridges"] = json::parse(R"([
 {"name": "P", "chainage_km": 1, "spans_m": [20], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 0.5,
  "mass_includes_track": false},
 {"name": "Q", "chainage_km": 2, "spans_m": [18], "EI_Nm2": 1.8e10, "mass_kg_per_m": 14000, "damping_ratio": 0.01, "element_m": 0.5,
  "mass_includes_track": false}
])");
  const fs::path file = dir / "line.json";
  campaign_test::write_file(file, line.dump(1));
  const fs::path whole = dir / "whole", out = dir / "killed";
  const int status = campaign_test::run_viaduct({"run", file.string(), "-o", whole.string(), "--threads", "1", "--no-report"},
                                                dir / "whole.log");
  INFO(read_file(dir / "whole.log"));
  REQUIRE((status == 0 || status == 1));
  const std::size_t n_cases = stored_rows(whole / "bridges" / "P" / "results.sqlite").size() +
                              stored_rows(whole / "bridges" / "Q" / "results.sqlite").size();
  REQUIRE(n_cases == 42);

  const pid_t launcher = spawn_mpirun(2, {"run", file.string(), "-o", out.string(), "--threads", "1"}, dir / "killed.log");
  const auto stored = [&](const char* b) { return stored_rows(out / "bridges" / b / "results.sqlite").size(); };
  const auto t0 = std::chrono::steady_clock::now();
  while ((stored("P") < 3 || stored("Q") < 3) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const pid_t rank = rank_pid(launcher, 1);
  REQUIRE(rank > 0);
  ::kill(rank, SIGKILL);
  CHECK(campaign_test::wait_exit(launcher) != 0);  // mpirun takes the job down
  ::kill(-launcher, SIGKILL);
  const std::size_t kept = stored("P") + stored("Q");
  CHECK(kept >= 6);
  CHECK(kept < n_cases);  // really mid-line
  CHECK(!fs::exists(out / "line_summary.json"));
  CHECK(mpirun(2, {"run", file.string(), "-o", out.string(), "--threads", "1", "--resume"}, dir / "resume.log") == status);
  INFO(read_file(dir / "resume.log"));
  CHECK(read_file(out / "line_summary.json") == read_file(whole / "line_summary.json"));
  CHECK(read_file(out / "line.csv") == read_file(whole / "line.csv"));
  for (const char* b : {"P", "Q"}) {
    INFO("bridge " << b);
    CHECK(stored_rows(out / "bridges" / b / "results.sqlite") == stored_rows(whole / "bridges" / b / "results.sqlite"));
    CHECK(read_file(out / "bridges" / b / "cases.csv") == read_file(whole / "bridges" / b / "cases.csv"));
  }
}
