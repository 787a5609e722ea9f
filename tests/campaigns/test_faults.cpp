// Faults (issue 10): SIGKILL, SIGTERM and SIGINT at random points of a campaign, then --resume: the
// result is the uninterrupted run's, byte for byte, and the store passes PRAGMA integrity_check; a write
// failure (RLIMIT_FSIZE: every write past N bytes fails, as on a full disk) and a read-only folder give a
// clear error with the finished cases kept and nothing half-written; a second runner on the same folder
// is refused while the first one holds it.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <random>
#include <thread>

#include "helpers.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// 20 FE moving-force cases of a few tenths of a second each.
json faults_campaign() {
  return json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test: faults",
 "bridge": {"mass_includes_track": false, "spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0},
 "track": {"preset": "zhai2004", "approach_m": 10, "after_m": 10},
 "solver": {"dt_s": 0.001},
 "trains": [{"name": "forces", "trains": [{"train": "ICE2"}], "speeds": {"from_kmh": 160, "to_kmh": 300, "step_kmh": 7}}],
 "checks": {"line_speed_kmh": 250}
})");
}
constexpr int n_fault_cases = 21;

int rows(const fs::path& dir) {
  if (!fs::exists(dir / "results.sqlite")) return 0;
  const std::string n = campaign_test::sqlite_text(dir / "results.sqlite", "SELECT COUNT(*) FROM cases");
  return n.empty() ? 0 : std::stoi(n);
}
std::string integrity(const fs::path& dir) {
  return campaign_test::sqlite_text(dir / "results.sqlite", "PRAGMA integrity_check");
}

std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".tmp") != std::string::npos ||
          e.path().filename().string().find("viaduct-tmp") != std::string::npos)
        t.push_back(e.path().filename().string());
  return t;
}

std::vector<std::string> run_args(const fs::path& file, const fs::path& out, bool resume) {
  std::vector<std::string> a = {"run", file.string(), "-o", out.string(), "--threads", "2"};
  if (resume) a.push_back("--resume");
  return a;
}

struct Whole {
  fs::path dir;
  int status = -1;
  double seconds = 0;
};
const Whole& uninterrupted(const fs::path& file, const fs::path& dir) {
  static Whole w;
  if (w.status >= 0) return w;
  w.dir = dir;
  const auto t0 = std::chrono::steady_clock::now();
  w.status = campaign_test::run_viaduct(run_args(file, dir, false), dir.string() + ".log");
  w.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return w;
}

void same_as_uninterrupted(const fs::path& out, const Whole& whole) {
  CHECK(rows(out) == n_fault_cases);
  CHECK(integrity(out) == "ok");
  CHECK(campaign_test::read_file(out / "cases.csv") == campaign_test::read_file(whole.dir / "cases.csv"));
  CHECK(campaign_test::summary_results(out / "summary.json") == campaign_test::summary_results(whole.dir / "summary.json"));
  CHECK(temporaries(out).empty());
}

}  // namespace

TEST_CASE("SIGKILL, SIGTERM and SIGINT at random points, then --resume, give the uninterrupted result",
          "[campaigns][faults][resume][slow]") {
  const fs::path dir = campaign_test::temp_dir("signals");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const Whole& whole = uninterrupted(file, dir / "whole");
  REQUIRE((whole.status == 0 || whole.status == 1));
  REQUIRE(rows(whole.dir) == n_fault_cases);

  std::mt19937 rng(20261213);  // fixed: the same points on every run of the test
  std::uniform_real_distribution<double> when(0.0, whole.seconds);
  int n = 0;
  for (int sig : {SIGKILL, SIGTERM, SIGINT, SIGKILL, SIGTERM, SIGINT, SIGKILL}) {
    const double after_s = when(rng);
    const fs::path out = dir / ("run" + std::to_string(n++));
    INFO("signal " << sig << " after " << after_s << " s into " << out);
    const pid_t pid = campaign_test::spawn_viaduct(run_args(file, out, false), out.string() + ".log");
    std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
    kill(pid, sig);
    const int status = campaign_test::wait_exit(pid);
    // Killed, stopped cleanly (3), or finished before the signal.
    CHECK((status == 128 + sig || status == 3 || status == whole.status));
    if (fs::exists(out / "results.sqlite")) CHECK(integrity(out) == "ok");
    CHECK(campaign_test::run_viaduct(run_args(file, out, true), out.string() + ".resume.log") == whole.status);
    same_as_uninterrupted(out, whole);
  }
}

TEST_CASE("A second runner on the same output folder is refused while the first holds it", "[campaigns][faults][lock][slow]") {
  const fs::path dir = campaign_test::temp_dir("lock");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const Whole& whole = uninterrupted(file, dir / "whole");
  const fs::path out = dir / "shared";
  const pid_t first = campaign_test::spawn_viaduct(run_args(file, out, false), dir / "first.log");
  const auto t0 = std::chrono::steady_clock::now();
  while (rows(out) < 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  REQUIRE(rows(out) >= 1);
  const int second = campaign_test::run_viaduct(run_args(file, out, true), dir / "second.log");
  const bool first_still_running = waitpid(first, nullptr, WNOHANG) == 0;
  if (first_still_running) {  // else the first finished in between: nothing to refuse
    CHECK(second == 2);
    const std::string msg = campaign_test::read_file(dir / "second.log");
    CHECK(msg.find("viaduct: " + out.string() + " is in use by another viaduct run (pid " + std::to_string(first) + ")") !=
          std::string::npos);
    CHECK(campaign_test::wait_exit(first) == whole.status);
  }
  same_as_uninterrupted(out, whole);
}

TEST_CASE("A write failure mid-run (disk full) keeps the finished cases and writes nothing half",
          "[campaigns][faults][disk][slow]") {
  const fs::path dir = campaign_test::temp_dir("full");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const Whole& whole = uninterrupted(file, dir / "whole");
  const fs::path out = dir / "out";
  // 96 kB: the store's WAL holds its schema (five tables, three views, the meta rows) and a few cases,
  // then every write fails. Measured since issue 41 (cases committed in batches, the metrics index built
  // after the loop): 64–80 kB hold four cases, 96–144 kB twelve, 160 kB all 21 (the index then fails).
  const int status =
      campaign_test::wait_exit(campaign_test::spawn_viaduct(run_args(file, out, false), dir / "full.log", 96 * 1024));
  CHECK(status == 3);
  const std::string msg = campaign_test::read_file(dir / "full.log");
  CHECK(msg.find("viaduct: run failed: results.sqlite: ") != std::string::npos);
  CHECK(msg.find("(every case stored before it is kept; continue with --resume)") != std::string::npos);
  const int kept = rows(out);
  CHECK(kept >= 1);
  CHECK(kept < n_fault_cases);
  CHECK(integrity(out) == "ok");
  CHECK(!fs::exists(out / "cases.csv"));  // no export from a failed run
  CHECK(!fs::exists(out / "summary.json"));
  CHECK(temporaries(out).empty());
  // Space again: the run continues to the uninterrupted result.
  CHECK(campaign_test::run_viaduct(run_args(file, out, true), dir / "resume.log") == whole.status);
  same_as_uninterrupted(out, whole);
}

TEST_CASE("A read-only output folder gives a clear error and leaves the store as it was", "[campaigns][faults][readonly][slow]") {
  const fs::path dir = campaign_test::temp_dir("readonly");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const Whole& whole = uninterrupted(file, dir / "whole");
  const fs::path out = dir / "out";
  const pid_t pid = campaign_test::spawn_viaduct(run_args(file, out, false), dir / "part.log");
  const auto t0 = std::chrono::steady_clock::now();
  while (rows(out) < 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGKILL);
  campaign_test::wait_exit(pid);
  const int kept = rows(out);
  REQUIRE(kept >= 3);
  const std::string before = campaign_test::read_file(out / "results.sqlite");
  // Read-only for root too: a read-only bind mount of the folder over itself (root), else permissions.
  bool bound = false;
  if (geteuid() == 0) {
    bound = mount(out.c_str(), out.c_str(), nullptr, MS_BIND, nullptr) == 0 &&
            mount(nullptr, out.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY, nullptr) == 0;
    if (!bound) {
      umount(out.c_str());
      WARN("cannot bind-mount read-only here (no CAP_SYS_ADMIN): the read-only case is not exercised");
      return;
    }
  } else {
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
    for (const auto& e : fs::directory_iterator(out)) fs::permissions(e.path(), fs::perms::owner_read);
  }
  const int status = campaign_test::run_viaduct(run_args(file, out, true), dir / "ro.log");
  const std::string msg = campaign_test::read_file(dir / "ro.log");
  if (bound) umount(out.c_str());
  else {
    fs::permissions(out, fs::perms::owner_all);
    for (const auto& e : fs::directory_iterator(out)) fs::permissions(e.path(), fs::perms::owner_read | fs::perms::owner_write);
  }
  CHECK(status == 3);
  CHECK(msg.find("viaduct: run failed: cannot write to " + out.string() + " (") != std::string::npos);
  CHECK(rows(out) == kept);
  CHECK(integrity(out) == "ok");
  CHECK(campaign_test::run_viaduct(run_args(file, out, true), dir / "resume.log") == whole.status);
  same_as_uninterrupted(out, whole);
  (void)before;
}

namespace {
std::vector<fs::path> set_aside(const fs::path& out) {
  std::vector<fs::path> d;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string().rfind("results.damaged-", 0) == 0 && e.path().extension() == ".sqlite")
      d.push_back(e.path());
  return d;
}
}  // namespace

TEST_CASE("A damaged store is named on --resume and in the report, and --repair reruns only what was lost",
          "[campaigns][faults][store][slow]") {
  const fs::path dir = campaign_test::temp_dir("damaged");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const fs::path out = dir / "out";
  const int first =
      campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "-q", "--no-report"}, dir / "first.log");
  REQUIRE((first == 0 || first == 1));
  const std::string csv = campaign_test::read_file(out / "cases.csv"),
                    summary = campaign_test::summary_results(out / "summary.json");
  // 8 KB of noise in the middle of the finished store (issue 18's probe).
  {
    std::fstream f(out / "results.sqlite", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(out / "results.sqlite") / 2));
    std::string noise(8192, '\0');
    std::uint64_t x = 88172645463325252ull;  // xorshift64
    for (char& ch : noise) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      ch = static_cast<char>(x & 0xff);
    }
    f.write(noise.data(), static_cast<std::streamsize>(noise.size()));
  }
  const fs::path log = dir / "resume.log";
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "-q"}, log) == 2);
  const std::string msg = campaign_test::read_file(log);
  INFO(msg);
  CHECK(msg.find("is damaged (SQLite quick_check") != std::string::npos);
  CHECK(msg.find("--resume --repair") != std::string::npos);
  CHECK(msg.find("start afresh") != std::string::npos);
  // The report refuses it as the run does (issue 38), naming the damage; no report is written.
  CHECK(campaign_test::run_viaduct({"report", out.string()}, dir / "report.log") == 2);
  CHECK(campaign_test::read_file(dir / "report.log").find("is damaged (SQLite quick_check") != std::string::npos);
  CHECK(!fs::exists(out / "report.html"));

  // --repair alone is a usage error; with --resume the sound rows are kept, the lost cases run again,
  // and the exports equal the undamaged run's byte for byte. The damaged file is kept.
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--repair", "-q"}, dir / "alone.log") == 2);
  CHECK(campaign_test::read_file(dir / "alone.log").find("input error at --repair: found --repair without --resume") !=
        std::string::npos);
  const fs::path repair_log = dir / "repair.log";
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "--repair", "-q", "--no-report"},
                                   repair_log) == first);
  const std::string said = campaign_test::read_file(repair_log);
  INFO(said);
  CHECK(said.find("viaduct run: repaired " + (out / "results.sqlite").string()) != std::string::npos);
  CHECK(said.find("the others run again") != std::string::npos);
  CHECK(set_aside(out).size() == 1);
  CHECK(rows(out) == n_fault_cases);
  CHECK(integrity(out) == "ok");
  CHECK(campaign_test::read_file(out / "cases.csv") == csv);
  CHECK(campaign_test::summary_results(out / "summary.json") == summary);
  // A second repair of the sound store does nothing.
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "--repair", "-q", "--no-report"},
                                   dir / "again.log") == first);
  CHECK(campaign_test::read_file(dir / "again.log").find("nothing to repair") != std::string::npos);
  CHECK(set_aside(out).size() == 1);
}

// [slow]: 127 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("A changed value that SQLite's structure check cannot see is found by the row checksum",
          "[campaigns][faults][store][slow]") {
  const fs::path dir = campaign_test::temp_dir("checksum");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const fs::path out = dir / "out";
  const int first =
      campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "-q", "--no-report"}, dir / "first.log");
  REQUIRE((first == 0 || first == 1));
  const std::string csv = campaign_test::read_file(out / "cases.csv");
  // One digit of one metric, written through SQLite: the file stays structurally sound.
  const std::string metrics = campaign_test::sqlite_text(out / "results.sqlite", "SELECT metrics FROM cases WHERE idx = 7");
  const auto digit = metrics.find_first_of("123456789", metrics.find(','));
  REQUIRE(digit != std::string::npos);
  std::string changed = metrics;
  changed[digit] = changed[digit] == '9' ? '8' : static_cast<char>(changed[digit] + 1);
  REQUIRE(campaign_test::exec_sql(out / "results.sqlite", "UPDATE cases SET metrics = '" + changed + "' WHERE idx = 7") == "");
  REQUIRE(integrity(out) == "ok");
  const std::string key = campaign_test::sqlite_text(out / "results.sqlite", "SELECT key FROM cases WHERE idx = 7");

  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "-q"}, dir / "resume.log") == 2);
  const std::string msg = campaign_test::read_file(dir / "resume.log");
  INFO(msg);
  CHECK(msg.find("is damaged (1 row with a wrong checksum, the first " + key + ")") != std::string::npos);
  CHECK(campaign_test::run_viaduct({"report", out.string()}, dir / "report.log") == 2);
  CHECK(campaign_test::read_file(dir / "report.log").find("wrong checksum") != std::string::npos);

  const fs::path repair_log = dir / "repair.log";
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "--repair", "-q", "--no-report"},
                                   repair_log) == first);
  const std::string said = campaign_test::read_file(repair_log);
  INFO(said);
  CHECK(said.find("kept " + std::to_string(n_fault_cases - 1) + " of " + std::to_string(n_fault_cases) +
                  " cases (1 stored row damaged)") != std::string::npos);
  CHECK(campaign_test::read_file(out / "cases.csv") == csv);
}

TEST_CASE("A thread count beyond the machine is a usage error, not a crash", "[campaigns][faults][threads]") {
  const fs::path dir = campaign_test::temp_dir("threads-range");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  for (const char* cmd : {"run", "plan"}) {
    std::vector<std::string> args = {cmd, file.string(), "--threads", "100000"};
    if (std::string(cmd) == "run") args.insert(args.end(), {"-o", (dir / "out").string()});
    CHECK(campaign_test::run_viaduct(args, dir / "log") == 2);
    CHECK(campaign_test::read_file(dir / "log").find("not in range") != std::string::npos);
  }
  CHECK(!fs::exists(dir / "out" / "results.sqlite"));
}

// A run killed while it creates its store (before the first commit) leaves results.sqlite with no table,
// or, written by older versions, half a schema and no row: the next run, with or without --resume, takes it
// as new and gives the uninterrupted result (CI found the first: SIGTERM 0.1 s into a run, then --resume
// refused "damaged (no such table: cases)").
TEST_CASE("A store left by a run killed while creating it is taken as new, with or without --resume",
          "[campaigns][faults][store][slow]") {
  const fs::path dir = campaign_test::temp_dir("killed-at-birth");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const fs::path whole = dir / "whole";
  const int first =
      campaign_test::run_viaduct({"run", file.string(), "-o", whole.string(), "-q", "--no-report"}, dir / "whole.log");
  REQUIRE((first == 0 || first == 1));
  const std::string csv = campaign_test::read_file(whole / "cases.csv");
  const std::map<std::string, std::string> left = {
      {"empty-file", ""},
      {"wal-only", "PRAGMA journal_mode=WAL;"},
      {"half-schema",
       "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
       "CREATE TABLE cases(idx INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, \"group\" TEXT NOT NULL,"
       " train TEXT NOT NULL, band TEXT NOT NULL, speed_kmh REAL NOT NULL, realisation INTEGER NOT NULL,"
       " seed INTEGER NOT NULL, status TEXT NOT NULL, message TEXT NOT NULL, metrics TEXT NOT NULL,"
       " wall_time_s REAL NOT NULL, checksum TEXT NOT NULL);"}};
  for (const auto& [name, sql] : left)
    for (const bool resume : {true, false}) {
      const fs::path out = dir / (name + (resume ? "-resume" : "-fresh"));
      fs::create_directories(out);
      { std::ofstream(out / "results.sqlite"); }  // what sqlite3_open_v2 leaves: an empty file
      if (!sql.empty()) REQUIRE(campaign_test::exec_sql(out / "results.sqlite", sql) == "");
      std::vector<std::string> args = {"run", file.string(), "-o", out.string(), "-q", "--no-report"};
      if (resume) args.push_back("--resume");
      const fs::path log = dir / (out.filename().string() + ".log");
      const int status = campaign_test::run_viaduct(args, log);
      INFO(name << (resume ? " --resume: " : ": ") << campaign_test::read_file(log));
      CHECK(status == first);
      CHECK(rows(out) == n_fault_cases);
      CHECK(integrity(out) == "ok");
      CHECK(campaign_test::read_file(out / "cases.csv") == csv);
    }
  // Rows without the meta that says whose they are are never adopted (no crash leaves them so).
  const fs::path orphan = dir / "orphan-rows";
  fs::create_directories(orphan);
  fs::copy_file(whole / "results.sqlite", orphan / "results.sqlite");
  REQUIRE(campaign_test::exec_sql(orphan / "results.sqlite", "DELETE FROM meta") == "");
  const fs::path log = dir / "orphan-rows.log";
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", orphan.string(), "-q", "--no-report", "--resume"}, log) == 2);
  CHECK(campaign_test::read_file(log).find("cases stored without the campaign they belong to") != std::string::npos);
}

// ---- issue 38, the hostile list: the output folder is the user's ----

namespace {
// A finished run of the faults campaign in dir/out (its exit status).
int finished_run(const fs::path& dir, fs::path& file, fs::path& out) {
  file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  out = dir / "out";
  return campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "-q", "--no-report"}, dir / "first.log");
}
}  // namespace

// [slow]: 294 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("The tidy tables are checked like the case rows: a tampered metrics or verdicts row is refused by name",
          "[campaigns][faults][store][hostile][slow]") {
  const fs::path dir = campaign_test::temp_dir("tidy-checksum");
  fs::path file, out;
  const int first = finished_run(dir, file, out);
  REQUIRE((first == 0 || first == 1));
  const fs::path db = out / "results.sqlite";
  const std::string key = campaign_test::sqlite_text(db, "SELECT key FROM cases WHERE idx = 5");
  const std::string metric =
      campaign_test::sqlite_text(db, "SELECT metric FROM metrics WHERE case_id = 5 ORDER BY metric, location LIMIT 1");
  const std::string location =
      campaign_test::sqlite_text(db, "SELECT location FROM metrics WHERE case_id = 5 ORDER BY metric, location LIMIT 1");
  // Every tidy row carries its checksum.
  CHECK(campaign_test::sqlite_text(db, "SELECT COUNT(*) FROM metrics WHERE checksum IS NULL OR checksum = ''") == "0");
  CHECK(campaign_test::sqlite_text(db, "SELECT COUNT(*) FROM verdicts WHERE checksum IS NULL") == "0");

  SECTION("a value changed through SQLite (the views and viaduct.load() read it)") {
    REQUIRE(campaign_test::exec_sql(db, "UPDATE metrics SET value = value * 0.5 WHERE case_id = 5 AND metric = '" + metric +
                                            "' AND location = '" + location + "'") == "");
    const fs::path log = dir / "resume.log";
    CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "-q", "--no-report"}, log) == 2);
    const std::string msg = campaign_test::read_file(log);
    INFO(msg);
    CHECK(msg.find("is damaged (1 tidy row damaged, the first in table metrics, row (case " + key + ", " + metric + ", " +
                   location + "): wrong checksum)") != std::string::npos);
    CHECK(campaign_test::run_viaduct({"report", out.string()}, dir / "report.log") == 2);
    CHECK(campaign_test::read_file(dir / "report.log").find("table metrics, row (case " + key) != std::string::npos);
    // --repair rebuilds the tidy rows from the checksummed records: the store is sound again.
    CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "--repair", "-q", "--no-report"},
                                     dir / "repair.log") == first);
    CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "-q", "--no-report"},
                                     dir / "again.log") == first);
  }
  SECTION("a row removed") {
    // Found as well (no checksum of its own can show it): the tidy rows are the case record's, row for row.
    REQUIRE(campaign_test::exec_sql(db, "DELETE FROM metrics WHERE case_id = 5 AND metric = '" + metric + "' AND location = '" +
                                            location + "'") == "");
    const fs::path log = dir / "deleted.log";
    CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "-q", "--no-report"}, log) == 2);
    CHECK(campaign_test::read_file(log).find("table metrics, row (case " + key + ", " + metric + ", " + location +
                                             "): missing") != std::string::npos);
  }
  SECTION("a verdict changed") {
    REQUIRE(campaign_test::exec_sql(
                db, "UPDATE verdicts SET status = 'pass', utilisation = 0.1 WHERE id = 'deck_acceleration'") == "");
    const fs::path log = dir / "verdict.log";
    CHECK(campaign_test::run_viaduct({"report", out.string()}, log) == 2);
    CHECK(campaign_test::read_file(log).find("table verdicts, row deck_acceleration: wrong checksum") != std::string::npos);
  }
}

// [slow]: 85 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("A symbolic link in the output folder never redirects a write", "[campaigns][faults][hostile][slow]") {
  const fs::path dir = campaign_test::temp_dir("symlinks");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const fs::path victim = dir / "victim.txt";
  for (const char* name : {".lock", "results.sqlite", "results.sqlite-wal"}) {
    INFO(name);
    campaign_test::write_file(victim, "the user's file\n");
    const fs::path out = dir / (std::string("out") + name);
    fs::create_directories(out);
    fs::create_symlink(victim, out / name);
    const fs::path log = dir / (std::string(name) + ".log");
    CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "-q", "--no-report"}, log) == 2);
    CHECK(campaign_test::read_file(log).find("is a symbolic link") != std::string::npos);
    CHECK(campaign_test::read_file(victim) == "the user's file\n");
    CHECK(fs::is_symlink(out / name));
  }
  // A .lock that is a hard link of the user's file would be truncated through its other name.
  campaign_test::write_file(victim, "the user's file\n");
  const fs::path hard = dir / "out-hard";
  fs::create_directories(hard);
  fs::create_hard_link(victim, hard / ".lock");
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", hard.string(), "-q", "--no-report"}, dir / "hard.log") == 2);
  CHECK(campaign_test::read_file(dir / "hard.log").find("has other names") != std::string::npos);
  CHECK(campaign_test::read_file(victim) == "the user's file\n");
  // The exports replace a link of their name (the rename replaces the link, never writes through it).
  const fs::path ok = dir / "out-summary-link";
  fs::create_directories(ok);
  campaign_test::write_file(victim, "the user's file\n");
  fs::create_symlink(victim, ok / "cases.csv");
  const int status = campaign_test::run_viaduct({"run", file.string(), "-o", ok.string(), "-q", "--no-report"}, dir / "ok.log");
  CHECK((status == 0 || status == 1));
  CHECK(campaign_test::read_file(victim) == "the user's file\n");
  CHECK(!fs::is_symlink(ok / "cases.csv"));
}

// [slow]: 77 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("viaduct run removes only the temporaries a dead viaduct made, never a user's file",
          "[campaigns][faults][hostile][slow]") {
  const fs::path dir = campaign_test::temp_dir("user-tmp");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const fs::path out = dir / "out";
  fs::create_directories(out);
  // The user's own files, named as the old cleanup's pattern (*.tmp<digits>) matched them.
  for (const char* name : {"notes.tmp1", "cases.csv.tmp12345", "draft.tmp2024", ".summary.json.viaduct-tmp-12ab"})
    campaign_test::write_file(out / name, "mine\n");
  // A killed run's temporary (a pid that no process has) goes; a live process's stays.
  const std::string stale = ".cases.csv.viaduct-tmp-999999999", live = ".summary.json.viaduct-tmp-1";
  campaign_test::write_file(out / stale, "half");
  campaign_test::write_file(out / live, "half");
  const int status = campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "-q", "--no-report"}, dir / "run.log");
  CHECK((status == 0 || status == 1));
  for (const char* name : {"notes.tmp1", "cases.csv.tmp12345", "draft.tmp2024", ".summary.json.viaduct-tmp-12ab"}) {
    INFO(name);
    CHECK(campaign_test::read_file(out / name) == "mine\n");
  }
  CHECK(!fs::exists(out / stale));
  CHECK(fs::exists(out / live));  // pid 1 runs
}

TEST_CASE("A results.sqlite that is not this run's store is refused and left as it was", "[campaigns][faults][hostile]") {
  const fs::path dir = campaign_test::temp_dir("foreign-store");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  struct Foreign {
    std::string name, sql, text, expect;
  };
  const std::vector<Foreign> foreign = {
      {"text", "", "my notes, not a database\n", "is not a Viaduct results store (not an SQLite database)"},
      {"users-db", "CREATE TABLE customers(id INTEGER, name TEXT); INSERT INTO customers VALUES (1, 'a');", "",
       "is not a Viaduct results store (it holds customers)"},
      {"users-meta", "CREATE TABLE meta(key TEXT, value TEXT); INSERT INTO meta VALUES ('owner', 'me');", "",
       "is not a Viaduct results store (it holds meta, without Viaduct's schema in meta)"},
  };
  for (const Foreign& f : foreign)
    for (const bool resume : {false, true}) {
      INFO(f.name << (resume ? " --resume" : ""));
      const fs::path out = dir / (f.name + (resume ? "-resume" : ""));
      fs::create_directories(out);
      if (!f.text.empty()) campaign_test::write_file(out / "results.sqlite", f.text);
      else {
        { std::ofstream(out / "results.sqlite"); }  // exec_sql opens, never creates
        REQUIRE(campaign_test::exec_sql(out / "results.sqlite", f.sql) == "");
      }
      const std::string before = campaign_test::read_file(out / "results.sqlite");
      std::vector<std::string> args = {"run", file.string(), "-o", out.string(), "-q", "--no-report"};
      if (resume) args.push_back("--resume");
      const fs::path log = dir / (out.filename().string() + ".log");
      CHECK(campaign_test::run_viaduct(args, log) == 2);
      CHECK(campaign_test::read_file(log).find(f.expect) != std::string::npos);
      CHECK(campaign_test::read_file(out / "results.sqlite") == before);
      CHECK(!fs::exists(out / "summary.json"));
    }
}

// [slow]: 94 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("simulate and run never overwrite each other's summary.json", "[campaigns][faults][hostile][slow]") {
  const fs::path dir = campaign_test::temp_dir("cross-outputs");
  fs::path file, out;
  const int first = finished_run(dir, file, out);
  REQUIRE((first == 0 || first == 1));
  const std::string summary = campaign_test::read_file(out / "summary.json");
  const fs::path model = dir / "model.json";
  campaign_test::write_file(model, R"({"bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000,
    "damping_ratio": 0.01, "element_m": 1.0}, "train": "ICE2", "speed_kmh": 200, "solver": {"dt_s": 0.002}})");
  const fs::path log = dir / "simulate.log";
  CHECK(campaign_test::run_viaduct({"simulate", model.string(), "-o", out.string()}, log) == 2);
  CHECK(campaign_test::read_file(log).find("viaduct: input error at -o: found " + (out / "results.sqlite").string() +
                                           ": the folder holds a campaign's run") != std::string::npos);
  CHECK(campaign_test::read_file(out / "summary.json") == summary);
  // A folder with a campaign's summary.json alone (its store moved away) is refused as well.
  const fs::path lone = dir / "lone";
  fs::create_directories(lone);
  fs::copy_file(out / "summary.json", lone / "summary.json");
  CHECK(campaign_test::run_viaduct({"simulate", model.string(), "-o", lone.string()}, dir / "lone.log") == 2);
  CHECK(campaign_test::read_file(lone / "summary.json") == summary);
  // The other way round: a campaign run into a passage's folder would overwrite its summary.json.
  const fs::path passage = dir / "passage";
  REQUIRE(campaign_test::run_viaduct({"simulate", model.string(), "-o", passage.string()}, dir / "passage.log") == 0);
  const std::string passage_summary = campaign_test::read_file(passage / "summary.json");
  CHECK(campaign_test::run_viaduct({"simulate", model.string(), "-o", passage.string()}, dir / "passage2.log") == 0);
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", passage.string(), "-q", "--no-report"}, dir / "run.log") == 2);
  CHECK(campaign_test::read_file(dir / "run.log").find("is not a campaign's summary") != std::string::npos);
  CHECK(!fs::exists(passage / "results.sqlite"));
}

TEST_CASE("A FIFO in place of summary.json hangs no command", "[campaigns][faults][hostile]") {
  // Reading it would block for ever: report, simulate and run refuse it without opening it.
  const fs::path dir = campaign_test::temp_dir("fifo-summary");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, faults_campaign().dump(1));
  const fs::path out = dir / "out";
  fs::create_directories(out);
  REQUIRE(::mkfifo((out / "summary.json").c_str(), 0644) == 0);
  CHECK(campaign_test::run_viaduct({"report", out.string()}, dir / "report.log") == 2);
  CHECK(campaign_test::read_file(dir / "report.log").find("summary.json: not a regular file") != std::string::npos);
  const fs::path model = dir / "model.json";
  campaign_test::write_file(model, R"({"bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000,
    "damping_ratio": 0.01, "element_m": 1.0}, "train": "ICE2", "speed_kmh": 200, "solver": {"dt_s": 0.002}})");
  CHECK(campaign_test::run_viaduct({"simulate", model.string(), "-o", out.string()}, dir / "simulate.log") == 2);
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "-q", "--no-report"}, dir / "run.log") == 2);
  CHECK(fs::is_fifo(out / "summary.json"));
}

// [slow]: 84 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("A viaduct-results/2 store stays readable and checked, and is refused for --resume with the reason",
          "[campaigns][faults][store][hostile][slow]") {
  const fs::path dir = campaign_test::temp_dir("store-v2");
  fs::path file, out;
  const int first = finished_run(dir, file, out);
  REQUIRE((first == 0 || first == 1));
  // The store as the previous version wrote it: no checksum columns on the tidy tables.
  const fs::path db = out / "results.sqlite";
  REQUIRE(campaign_test::exec_sql(db,
                                  "ALTER TABLE metrics DROP COLUMN checksum; ALTER TABLE verdicts DROP COLUMN checksum;"
                                  "UPDATE meta SET value = 'viaduct-results/2' WHERE key = 'schema'") == "");
  CHECK(campaign_test::run_viaduct({"report", out.string(), "--no-pdf"}, dir / "report.log") == 0);
  const fs::path log = dir / "resume.log";
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", out.string(), "--resume", "-q", "--no-report"}, log) == 2);
  CHECK(campaign_test::read_file(log).find("(viaduct-results/2, this one writes viaduct-results/3, which also checksums the tidy "
                                           "tables") != std::string::npos);
  // Its tidy rows are still checked, against the case records.
  REQUIRE(campaign_test::exec_sql(db, "UPDATE metrics SET value = value * 3 WHERE case_id = 0") == "");
  CHECK(campaign_test::run_viaduct({"report", out.string(), "--no-pdf"}, dir / "tampered.log") == 2);
  CHECK(campaign_test::read_file(dir / "tampered.log").find("value differs from the case's record") != std::string::npos);
}
