// A run killed with SIGKILL and resumed equals an uninterrupted run; SIGTERM stops cleanly.
#include <catch2/catch.hpp>

#include <sqlite3.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "helpers.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// FE moving forces of a long train: each case a few tenths of a second, so a kill lands mid-campaign.
json slow_campaign() {
  return json::parse(R"({
 "schema": "viaduct-campaign/1",
 "name": "test: kill and resume",
 "bridge": {"mass_includes_track": false, "spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0},
 "track": {"preset": "zhai2004", "approach_m": 10, "after_m": 10},
 "solver": {"dt_s": 0.001},
 "trains": [{"name": "forces", "trains": [{"train": "ICE2"}], "speeds": {"from_kmh": 150, "to_kmh": 300, "step_kmh": 6}}],
 "checks": {"line_speed_kmh": 250}
})");
}

int stored_rows(const fs::path& db) {
  if (!fs::exists(db)) return 0;
  sqlite3* h = nullptr;
  int n = 0;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 2000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT COUNT(*) FROM cases", -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
      n = sqlite3_column_int(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return n;
}

// Starts `viaduct run` and sends `sig` once at least `rows` cases are stored.
int interrupt_after(const fs::path& file, const fs::path& out, int rows, int sig) {
  const pid_t pid =
      campaign_test::spawn_viaduct({"run", file.string(), "-o", out.string(), "--threads", "2"}, out.string() + ".log");
  const auto t0 = std::chrono::steady_clock::now();
  while (stored_rows(out / "results.sqlite") < rows && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, sig);
  return campaign_test::wait_exit(pid);
}

}  // namespace

TEST_CASE("SIGKILL mid-campaign then --resume gives the store and exports of an uninterrupted run",
          "[campaigns][store][resume][slow]") {
  const fs::path dir = campaign_test::temp_dir("kill");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, slow_campaign().dump(1));
  const int n_cases = 26;

  const fs::path whole = dir / "whole";
  const int status =
      campaign_test::run_viaduct({"run", file.string(), "-o", whole.string(), "--threads", "1"}, dir / "whole.log");
  REQUIRE((status == 0 || status == 1));
  REQUIRE(stored_rows(whole / "results.sqlite") == n_cases);

  const fs::path killed = dir / "killed";
  int killed_status = -1;  // as in the SIGTERM test: an attempt the signal missed is repeated
  for (int attempt = 0; attempt < 5 && (killed_status != 128 + SIGKILL || stored_rows(killed / "results.sqlite") == n_cases);
       ++attempt) {
    fs::remove_all(killed);
    killed_status = interrupt_after(file, killed, 3, SIGKILL);
  }
  CHECK(killed_status == 128 + SIGKILL);
  const int kept = stored_rows(killed / "results.sqlite");
  CHECK(kept >= 3);
  CHECK(kept < n_cases);  // really mid-campaign
  // A stopped run is not continued by accident …
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", killed.string()}, dir / "norestart.log") == 2);
  CHECK(stored_rows(killed / "results.sqlite") == kept);
  // … but with --resume, and the result is that of the uninterrupted run.
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", killed.string(), "--resume", "--threads", "2"},
                                   dir / "resume.log") == status);
  CHECK(stored_rows(killed / "results.sqlite") == n_cases);
  CHECK(campaign_test::read_file(killed / "cases.csv") == campaign_test::read_file(whole / "cases.csv"));
  CHECK(campaign_test::summary_results(killed / "summary.json") == campaign_test::summary_results(whole / "summary.json"));
}

TEST_CASE("SIGTERM stops the run cleanly and keeps the finished cases", "[campaigns][store][resume][slow]") {
  const fs::path dir = campaign_test::temp_dir("term");
  const fs::path file = dir / "campaign.json";
  campaign_test::write_file(file, slow_campaign().dump(1));
  const fs::path out = dir / "out";
  // The signal must land mid-run: a block commits several cases at once (and blocks finishing within
  // Store::batch_seconds together), and on a fast machine the whole case loop can end inside one polling
  // interval; such an attempt (exit 0/1, or the stop landing after the last case, in the post-run work:
  // every case stored) tests nothing here and is repeated in a fresh folder.
  int status = -1;
  for (int attempt = 0; attempt < 5 && (status != 3 || stored_rows(out / "results.sqlite") == 26); ++attempt) {
    fs::remove_all(out);
    status = interrupt_after(file, out, 2, SIGTERM);
  }
  CHECK(status == 3);  // exit 3: the run did not complete
  const int kept = stored_rows(out / "results.sqlite");
  CHECK(kept >= 2);
  CHECK(kept < 26);
  const json s = json::parse(campaign_test::read_file(out / "summary.json"));
  CHECK(s["complete"] == false);
  CHECK(s["n_finished"] == kept);
  CHECK(s["verdicts"].empty());  // no verdict on part of a campaign
  CHECK(campaign_test::read_csv(out / "cases.csv").rows.size() == static_cast<std::size_t>(kept));
}
