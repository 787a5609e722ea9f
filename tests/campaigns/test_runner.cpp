// The runner, the store and the aggregates against invariants and direct computations.
#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "campaigns/procedure/summarise.hpp"
#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/file/parallel.hpp"
#include "campaigns/run/runner.hpp"
#include "campaigns/store/store.hpp"
#include "engine/build_info.hpp"
#include "engine/train_model.hpp"
#include "eurocode/modal_solver.hpp"
#include "helpers.hpp"
#include "psd/realisation.hpp"
#include "psd/variance.hpp"

using namespace viaduct;
using namespace viaduct::campaigns;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// One run of the small campaign per thread count, shared by the tests of this file.
const fs::path& run_dir(int threads) {
  static std::map<int, fs::path> dirs;
  if (!dirs.count(threads)) {
    RunOptions o;
    o.output_dir = campaign_test::temp_dir("threads" + std::to_string(threads)).string();
    o.threads = threads;
    o.quiet = true;
    const int status = run_campaign_cli(campaign_test::small_campaign(), o);
    REQUIRE((status == 0 || status == 1));
    dirs[threads] = o.output_dir;
  }
  return dirs[threads];
}

using campaign_test::sqlite_double;
using campaign_test::sqlite_text;

bool close(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)}); }

}  // namespace

// [slow]: 114 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("One and two threads give byte-identical cases.csv and summary.json", "[campaigns][runner][parallel][slow]") {
  const fs::path& a = run_dir(1);
  const fs::path& b = run_dir(2);
  const std::string ca = campaign_test::read_file(a / "cases.csv");
  CHECK(campaign_test::read_csv(a / "cases.csv").rows.size() == 34);
  CHECK(ca == campaign_test::read_file(b / "cases.csv"));
  CHECK(campaign_test::summary_results(a / "summary.json") == campaign_test::summary_results(b / "summary.json"));
  CHECK(campaign_test::read_file(a / "campaign.json") == campaign_test::read_file(b / "campaign.json"));
  const json s = json::parse(campaign_test::read_file(a / "summary.json"));
  CHECK(s["complete"] == true);
  CHECK(s["n_failed"] == 0);
}

TEST_CASE("Any block size gives the cases.csv, summary.json and stored metrics of one case at a time",
          "[campaigns][runner][block][slow]") {
  // Issue 20: the interaction group's bands × realisations at one speed share a time loop; each case
  // must come out as run alone. Blocks of 1 (one at a time), 3 (blocks that cut across bands) and 16
  // (everything at a speed in one block) against the default (run_dir, 16 halved for 2 threads).
  const fs::path& base = run_dir(1);
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const auto prepared = prepare(c);
  const std::vector<Case> cases = expand_cases(c);
  std::vector<const Case*> todo;
  for (const Case& k : cases) todo.push_back(&k);
  order_longest_first(todo);
  for (int block : {1, 3, 16}) {
    INFO("block " << block);
    // The blocks: interaction cases of one train and speed, at most `block` of them, every case once.
    const auto blocks = form_blocks(*prepared, todo, block);
    std::size_t n = 0, largest = 0;
    for (const auto& b : blocks) {
      n += b.size();
      if (c.groups[b[0]->group].name == "ia") largest = std::max(largest, b.size());
      if (b.size() > 1)
        for (const Case* k : b) CHECK(blockable(*prepared, *b[0], *k));
    }
    CHECK(n == todo.size());
    // The moving-force group's two speeds share one time loop (one model and step) from blocks of 2.
    std::size_t forces_together = 0;
    for (const auto& b : blocks)
      if (c.groups[b[0]->group].name == "forces") forces_together = std::max(forces_together, b.size());
    CHECK(forces_together == static_cast<std::size_t>(std::min(block, 2)));
    // The modal group's 2 trains × 7 speeds share blocks too (issue 41: stored together, one commit).
    std::size_t modal_together = 0;
    for (const auto& b : blocks)
      if (c.groups[b[0]->group].name == "hslm") modal_together = std::max(modal_together, b.size());
    CHECK(modal_together == static_cast<std::size_t>(std::min(block, 14)));
    CHECK(largest == static_cast<std::size_t>(std::min(block, 9)));  // the smooth rail + 2 bands × 4 realisations per speed
    RunOptions o;
    o.output_dir = campaign_test::temp_dir("block" + std::to_string(block)).string();
    o.threads = 2;
    o.block = block;
    o.quiet = true;
    const int status = run_campaign_cli(campaign_test::small_campaign(), o);
    REQUIRE((status == 0 || status == 1));
    CHECK(campaign_test::read_file(fs::path(o.output_dir) / "cases.csv") == campaign_test::read_file(base / "cases.csv"));
    CHECK(campaign_test::summary_results(fs::path(o.output_dir) / "summary.json") ==
          campaign_test::summary_results(base / "summary.json"));
    const std::string q =
        "SELECT group_concat(printf('%d %s %s %!.17g', case_id, metric, location, value), ';') FROM "
        "(SELECT * FROM metrics ORDER BY case_id, metric, location)";
    CHECK(sqlite_text(fs::path(o.output_dir) / "results.sqlite", q) == sqlite_text(base / "results.sqlite", q));
  }
}

TEST_CASE("The case loop's tail: the last block halved where a thread would idle, its cases as in the whole block",
          "[campaigns][runner][block]") {
  // Issue 41: five blocks of 9 (one train, five speeds, the smooth rail + 2 bands x 4 realisations) on 2
  // threads leave one thread idle through the last; its halves (5 + 4) go to both threads. Results must
  // not depend on it: each case of a half comes out bit for bit as in the whole block.
  json j = campaign_test::small_campaign();
  j["trains"] = json::array({j["trains"][2]});
  j["trains"][0]["speeds"]["kmh"] = {150, 170, 190, 210, 230};
  const Campaign c = parse_campaign(j);
  const auto p = prepare(c);
  const std::vector<Case> cases = expand_cases(c);
  std::vector<const Case*> todo;
  for (const Case& k : cases) todo.push_back(&k);
  order_longest_first(todo);
  const auto whole = form_blocks(*p, todo, default_block_size);
  REQUIRE(whole.size() == 5);
  CHECK(blocks_for_threads(*p, todo, 1, 0) == whole);  // one thread: nothing to fill
  CHECK(blocks_for_threads(*p, todo, 2, 9) == whole);  // an explicit size is taken as given
  const auto tail = blocks_for_threads(*p, todo, 2, 0);
  REQUIRE(tail.size() == 6);
  for (std::size_t b = 0; b < 4; ++b) CHECK(tail[b] == whole[b]);
  std::vector<const Case*> halves = tail[4];
  halves.insert(halves.end(), tail[5].begin(), tail[5].end());
  CHECK(halves == whole[4]);
  CHECK(tail[4].size() == 5);
  const std::vector<CaseResult> together = run_case_block(*p, whole[4]);
  std::vector<CaseResult> apart = run_case_block(*p, tail[4]);
  for (CaseResult& r : run_case_block(*p, tail[5])) apart.push_back(std::move(r));
  REQUIRE(apart.size() == together.size());
  for (std::size_t k = 0; k < apart.size(); ++k) {
    INFO(together[k].key);
    CHECK(together[k].status == "ok");
    CHECK(apart[k].key == together[k].key);
    CHECK(apart[k].metrics == together[k].metrics);
  }
}

// [slow]: 59 s under the sanitizers (2026-12-25, -d yes; CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("summary.json and the store name what produced the results (provenance)", "[campaigns][runner][provenance][slow]") {
  for (int threads : {1, 2}) {
    const json s = json::parse(campaign_test::read_file(run_dir(threads) / "summary.json"));
    REQUIRE(s.contains("provenance"));
    const json& p = s["provenance"];
    for (const char* k : {"version", "git_revision", "build", "date_utc", "host", "threads", "ranks", "input_hash", "n_warnings",
                          "n_failed", "n_diverged"})
      CHECK(p.contains(k));
    CHECK(p["version"] == build_info().version);
    CHECK(!p["git_revision"].get<std::string>().empty());
    CHECK(p["build"].get<std::string>().find("flags") != std::string::npos);
    const std::string date = p["date_utc"];
    CHECK(date.size() == 20);
    CHECK(date.substr(0, 2) == "20");
    CHECK(date.back() == 'Z');
    CHECK(p["threads"] == threads);
    CHECK(p["ranks"] == 1);
    CHECK(p["input_hash"] == s["campaign_hash"]);
    CHECK(p["n_warnings"] == s["warnings"].size());
    CHECK(p["n_failed"] == s["n_failed"]);
    // The store: created by this version, the last run's provenance.
    const fs::path db = run_dir(threads) / "results.sqlite";
    CHECK(sqlite_text(db, "SELECT value FROM meta WHERE key = 'viaduct_version'") == build_info().version);
    CHECK(sqlite_text(db, "SELECT value FROM meta WHERE key = 'created_utc'").size() == 20);
    CHECK(json::parse(sqlite_text(db, "SELECT value FROM meta WHERE key = 'last_run'")) == p);
  }
}

TEST_CASE("The store's tidy metrics, envelope and verdicts equal cases.csv and summary.json", "[campaigns][runner][tidy]") {
  const fs::path& dir = run_dir(2);
  const fs::path db = dir / "results.sqlite";
  const campaign_test::Csv wide = campaign_test::read_csv(dir / "cases.csv");
  const campaign_test::Csv tidy = campaign_test::read_csv(dir / "metrics.csv");
  REQUIRE(!wide.rows.empty());
  // Every non-blank cell of the wide table is one tidy row (file and table), in case order.
  std::size_t cells = 0;
  for (const auto& r : wide.rows)
    for (std::size_t k = 9; k < r.size(); ++k) cells += !r[k].empty();
  CHECK(tidy.rows.size() == cells);
  CHECK(sqlite_text(db, "SELECT COUNT(*) FROM metrics") == std::to_string(cells));
  CHECK(tidy.header == std::vector<std::string>{"case_id", "key", "group", "train", "band", "speed_kmh", "realisation", "metric",
                                                "location", "value", "unit"});
  // One value through all three: the wide column, the tidy file, the table (17 digits: exact).
  const int col = 9;  // the first metric column: the deck acceleration at the first section
  const std::string name = wide.header.at(9);
  REQUIRE(name.rfind("a_filtered_ms2@", 0) == 0);
  const std::string location = name.substr(name.find('@') + 1);
  std::size_t checked = 0;
  for (const auto& r : wide.rows) {
    if (r[static_cast<std::size_t>(col)].empty()) continue;
    const double in_table = sqlite_double(db, "SELECT value FROM metrics WHERE case_id = " + r[0] +
                                                  " AND metric = 'a_filtered_ms2' AND location = '" + location + "'");
    CHECK(in_table == std::stod(r[static_cast<std::size_t>(col)]));
    ++checked;
  }
  CHECK(checked > 0);
  CHECK(sqlite_text(db, "SELECT DISTINCT unit FROM metrics WHERE metric = 'a_filtered_ms2'") == "m/s2");
  // The envelope view's maximum of one metric over a group equals the maximum over cases.csv's rows.
  const std::string group = wide.rows.front()[static_cast<std::size_t>(wide.col("group"))];
  const std::string train = wide.rows.front()[static_cast<std::size_t>(wide.col("train"))];
  const std::string band = wide.rows.front()[static_cast<std::size_t>(wide.col("band"))];
  double max_csv = -1;
  for (const auto& r : wide.rows)
    if (r[1].size() && r[static_cast<std::size_t>(wide.col("group"))] == group &&
        r[static_cast<std::size_t>(wide.col("train"))] == train && r[static_cast<std::size_t>(wide.col("band"))] == band &&
        !r[static_cast<std::size_t>(col)].empty())
      max_csv = std::max(max_csv, std::stod(r[static_cast<std::size_t>(col)]));
  REQUIRE(max_csv > 0);
  CHECK(sqlite_double(db, "SELECT max_value FROM envelope WHERE \"group\" = '" + group + "' AND train = '" + train +
                              "' AND band = '" + band + "' AND metric = 'a_filtered_ms2' AND location = '" + location + "'") ==
        max_csv);
  // The verdicts table is summary.json's.
  const json s = json::parse(campaign_test::read_file(dir / "summary.json"));
  CHECK(sqlite_text(db, "SELECT COUNT(*) FROM verdicts") == std::to_string(s["verdicts"].size()));
  for (const auto& v : s["verdicts"]) {
    INFO(v["id"]);
    CHECK(sqlite_text(db, "SELECT status FROM verdicts WHERE id = '" + v["id"].get<std::string>() + "'") == v["status"]);
    if (v["value"].is_number())
      CHECK(sqlite_double(db, "SELECT value FROM verdicts WHERE id = '" + v["id"].get<std::string>() + "'") ==
            v["value"].get<double>());
  }
}

TEST_CASE("By default the governing case of every verdict taken from a case is rerun refined",
          "[campaigns][runner][convergence]") {
  const json s = json::parse(campaign_test::read_file(run_dir(2) / "summary.json"));
  REQUIRE(s.contains("convergence"));
  const json& k = s["convergence"];
  std::set<std::string> checks;
  for (const auto& c : k["checks"]) {
    INFO(c.dump());
    checks.insert(c["check"].get<std::string>());
    CHECK(c["status"] == "ok");
    CHECK(std::abs(c["relative_change"].get<double>()) < 0.5);  // a refinement, not another model
    // The unrefined value is the stored metric of that case (cases.csv, 17 digits).
    const auto csv = campaign_test::read_csv(run_dir(2) / "cases.csv");
    for (const auto& row : csv.rows)
      if (row[static_cast<std::size_t>(csv.col("key"))] == c["case"].get<std::string>())
        CHECK(std::stod(row[static_cast<std::size_t>(csv.col(c["metric"].get<std::string>()))]) == c["value"].get<double>());
  }
  CHECK(checks.count("deck_acceleration") == 1);
  bool comfort_checked = false;
  for (const auto& v : s["verdicts"])
    comfort_checked = comfort_checked || (v["id"] == "passenger_comfort" &&
                                          (v["status"] == "pass" || v["status"] == "fail" || v["status"] == "unresolved"));
  CHECK(checks.count("passenger_comfort") == (comfort_checked ? 1u : 0u));
  // The governing cases' histories are kept without outputs.keep_histories (the small campaign has none).
  const fs::path db = run_dir(2) / "results.sqlite";
  for (const auto& c : k["checks"]) {
    INFO(c["case"]);
    CHECK(sqlite_text(db, "SELECT COUNT(*) FROM histories WHERE key = '" + c["case"].get<std::string>() + "'") == "1");
    const std::string csv = sqlite_text(db, "SELECT csv FROM histories WHERE key = '" + c["case"].get<std::string>() + "'");
    CHECK(csv.rfind("t_s,", 0) == 0);
    CHECK(std::count(csv.begin(), csv.end(), '\n') > 100);  // every step
  }
  CHECK(sqlite_text(db, "SELECT COUNT(*) FROM histories") == std::to_string(k["checks"].size()));
  // "convergence": false turns it off (and is what the normalised campaign then says).
  json off = campaign_test::small_campaign();
  off["convergence"] = false;
  CHECK(parse_campaign(off).normalised["convergence"] == false);
  CHECK(!parse_campaign(campaign_test::small_campaign()).normalised.contains("convergence"));
}

TEST_CASE("The dynamic factor against speed is the cells' peak over the static peak, the static peak the beam's",
          "[campaigns][runner][dynamic_factor]") {
  const json s = json::parse(campaign_test::read_file(run_dir(2) / "summary.json"));
  REQUIRE(s.contains("dynamic_factors"));
  REQUIRE(s["dynamic_factors"].size() == 3);  // every group: the modal one first, then the FE ones
  const json& d = s["dynamic_factors"][0];
  CHECK(d["group"] == "hslm");
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const TrainGroup& g = c.groups.at(0);
  const double L = 20.0, EI = 2.0e10;
  std::size_t compared = 0;
  for (std::size_t t = 0; t < d["trains"].size(); ++t) {
    const json& tr = d["trains"][t];
    REQUIRE(tr["train"] == g.trains.at(t).name);
    for (const auto& sec : tr["sections"]) {
      const double xs = sec["x_m"];
      // The static peak: the train crept over a simply supported beam, w(x_s) = Σ P δ(x_s, a)/EI with the
      // point-load influence line δ = b x (L² − b² − x²)/(6 L) for x ≤ a (b = L − a), by symmetry beyond.
      double best = 0;
      for (double lead = 0; lead <= L + 400.0; lead += 0.01) {
        double w = 0;
        for (const Axle& a : g.trains.at(t).axles) {
          const double pos = lead - a.offset_m;
          if (pos <= 0 || pos >= L) continue;
          const double x = std::min(xs, pos), far = std::max(xs, pos);  // x ≤ the load's position, then mirrored
          const double bb = L - far;
          w += a.load_N * bb * x * (L * L - bb * bb - x * x) / (6 * L * EI);
        }
        best = std::max(best, w);
      }
      INFO(tr["train"] << " x = " << xs);
      CHECK(sec["static_w_m"].get<double>() == Approx(best).epsilon(5e-3));  // the modal basis's truncation
      // φ'dyn(v) = the cell's peak displacement / the static peak − 1, speed by speed.
      for (std::size_t v = 0; v < d["speeds_kmh"].size(); ++v)
        for (const auto& cell : s["cells"])
          if (cell["group"] == "hslm" && cell["train"] == tr["train"] && cell["speed_kmh"] == d["speeds_kmh"][v]) {
            const double w = cell["metrics"]["w_m@x=" + std::string(xs == 10.0 ? "10" : "5")]["statistic"];
            CHECK(sec["phi_dyn_w"][v].get<double>() == Approx(w / sec["static_w_m"].get<double>() - 1.0).epsilon(1e-12));
            ++compared;
          }
    }
  }
  CHECK(compared == 2 * 2 * 7);  // 2 trains × 2 sections × 7 speeds
}

TEST_CASE("FE groups have a dynamic factor too: the cells' peak over the train crept statically over the FE model",
          "[campaigns][runner][dynamic_factor]") {
  // Issue 19: φ'dyn for the moving-force and interaction groups. The static peak is the FE model's
  // (track and deck), checked against the deck alone as a beam under the same axle loads: the track
  // spreads each load over a few sleepers, which lowers the deck's peak by a little (< 2 % here).
  const json s = json::parse(campaign_test::read_file(run_dir(2) / "summary.json"));
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const double L = 20.0, EI = 2.0e10;
  std::size_t compared = 0;
  for (const auto& d : s["dynamic_factors"]) {
    if (d["group"] == "hslm") continue;
    INFO(d["group"]);
    CHECK(d["band"] == "smooth");
    const TrainGroup* g = nullptr;
    for (const auto& gg : c.groups)
      if (gg.name == d["group"]) g = &gg;
    REQUIRE(g);
    for (std::size_t t = 0; t < d["trains"].size(); ++t) {
      const json& tr = d["trains"][t];
      // The moving-force group's axle loads; the interaction group's are its wheels' static loads (the
      // coach's weight over its wheels: the same numbers here).
      std::vector<Axle> axles = g->trains.at(t).axles;
      if (axles.empty()) {
        const TrainModel model = TrainModel::build(*g->trains.at(t).multibody);  // (a range over a temporary's member dangles)
        for (const Wheel& wh : model.wheels()) axles.push_back({wh.offset_m, wh.static_load_N});
      }
      REQUIRE(!axles.empty());
      for (const auto& sec : tr["sections"]) {
        const double xs = sec["x_m"];
        double best = 0;
        for (double lead = 0; lead <= L + 100.0; lead += 0.01) {
          double w = 0;
          for (const Axle& a : axles) {
            const double pos = lead - a.offset_m;
            if (pos <= 0 || pos >= L) continue;
            const double x = std::min(xs, pos), far = std::max(xs, pos);
            const double bb = L - far;
            w += a.load_N * bb * x * (L * L - bb * bb - x * x) / (6 * L * EI);
          }
          best = std::max(best, w);
        }
        INFO(tr["train"] << " x = " << xs);
        const double stat = sec["static_w_m"];
        CHECK(stat < best);
        CHECK(stat > 0.98 * best);
        CHECK(sec["static_M_Nm"].get<double>() > 0);
        for (std::size_t v = 0; v < d["speeds_kmh"].size(); ++v)
          for (const auto& cell : s["cells"])
            if (cell["group"] == d["group"] && cell["band"] == "smooth" && cell["train"] == tr["train"] &&
                cell["speed_kmh"] == d["speeds_kmh"][v]) {
              const double w = cell["metrics"]["w_m@x=" + std::string(xs == 10.0 ? "10" : "5")]["statistic"];
              CHECK(sec["phi_dyn_w"][v].get<double>() == Approx(w / stat - 1.0).epsilon(1e-12));
              CHECK(sec["phi_dyn_w"][v].get<double>() > -0.2);  // a dynamic peak near the static one at these speeds
              ++compared;
            }
      }
    }
  }
  CHECK(compared == 2 * 2 * 2);  // two FE groups × 2 sections × 2 speeds
}

// [slow]: 63 s under the sanitizers on the shared machine (CI's sanitizer stage runs ~[slow]; ctest runs it).
TEST_CASE("Any single case re-run alone gives the stored metrics bit for bit", "[campaigns][runner][replay][slow]") {
  const fs::path& dir = run_dir(2);
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const auto cases = expand_cases(c);
  const Store store(dir, c, cases.size(), true);
  const auto rows = store.load();
  REQUIRE(rows.size() == cases.size());
  const auto prepared = prepare(c);  // a fresh model: nothing shared with the run
  // In reverse order, one at a time: no state can carry over from the cases before it in the run.
  for (auto it = cases.rbegin(); it != cases.rend(); ++it) {
    INFO(it->key);
    const CaseResult r = run_case(*prepared, *it);
    const CaseResult& stored = rows[static_cast<std::size_t>(it->index)];
    REQUIRE(stored.key == it->key);
    REQUIRE(r.status == "ok");
    REQUIRE(r.metrics.size() == stored.metrics.size());
    for (std::size_t k = 0; k < r.metrics.size(); ++k) {
      CHECK(r.metrics[k].first == stored.metrics[k].first);
      CHECK(r.metrics[k].second == stored.metrics[k].second);  // exact
    }
  }
}

TEST_CASE("Realisation k uses the same phases at every speed and in every nested band set", "[campaigns][runner][crn]") {
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const auto prepared = prepare(c);
  const auto cases = expand_cases(c);
  auto find = [&](const std::string& key) -> const Case& {
    for (const auto& cs : cases)
      if (cs.key == key) return cs;
    FAIL("no case " << key);
    return cases.front();
  };
  const double x0 = prepared->profile_x0_m, dx = c.irregularities.dx_m;
  const int n = static_cast<int>(prepared->plans[1]->n_out);
  for (int k = 0; k < 4; ++k) {
    const std::string r = "/r" + std::to_string(k);
    const auto d1_slow = case_profile(*prepared, find("ia/manchester/D1/150kmh" + r));
    const auto d1_fast = case_profile(*prepared, find("ia/manchester/D1/250kmh" + r));
    const auto d12 = case_profile(*prepared, find("ia/manchester/D1+D2/150kmh" + r));
    // D2 alone, synthesised independently on the campaign's grid and period with the same scaling rule.
    psd::ProfileOptions po = prepared->plans[2]->options;
    po.bands = {psd::band_D2()};
    const psd::Profile d2 = psd::realise(psd::make_plan(po), c.irregularities.seed, k);
    double max_diff = 0.0, max_z = 0.0;
    for (int j = 0; j < n; ++j) {
      const double x = x0 + j * dx;
      CHECK(d1_slow.at(x).z == d1_fast.at(x).z);  // exact: the profile does not depend on the speed
      max_diff = std::max(max_diff, std::abs(d12.at(x).z - d1_slow.at(x).z - d2.z_m[j]));
      max_z = std::max(max_z, std::abs(d12.at(x).z));
    }
    CHECK(max_z > 1e-4);  // a real profile (σ = 0.4 mm in D1)
    CHECK(max_diff < 1e-12 * max_z * 1e3);
  }
  // Different realisations differ.
  CHECK(case_profile(*prepared, find("ia/manchester/D1/150kmh/r0")).at(10.0).z !=
        case_profile(*prepared, find("ia/manchester/D1/150kmh/r1")).at(10.0).z);
}

TEST_CASE("Aggregates equal a direct computation from the rows of cases.csv", "[campaigns][aggregate]") {
  const fs::path& dir = run_dir(1);
  const auto csv = campaign_test::read_csv(dir / "cases.csv");
  const json s = json::parse(campaign_test::read_file(dir / "summary.json"));
  // Group the rows by (group, train, band, speed) in file order.
  std::map<std::string, std::vector<const std::vector<std::string>*>> cells;
  for (const auto& row : csv.rows)
    cells[row[csv.col("group")] + "|" + row[csv.col("train")] + "|" + row[csv.col("band")] + "|" + row[csv.col("speed_kmh")]]
        .push_back(&row);
  REQUIRE(s["cells"].size() == cells.size());
  double deck_max = 0.0, comfort_max = 0.0;
  std::map<std::string, double> envelope;  // group|train|band|metric → max statistic over speed
  for (const auto& cell : s["cells"]) {
    char speed[40];
    std::snprintf(speed, sizeof speed, "%.17g", cell["speed_kmh"].get<double>());
    const std::string id =
        cell["group"].get<std::string>() + "|" + cell["train"].get<std::string>() + "|" + cell["band"].get<std::string>();
    const auto& rows = cells.at(id + "|" + speed);
    CHECK(cell["n"] == rows.size());
    for (const auto& [metric, st] : cell["metrics"].items()) {
      INFO(id << " " << speed << " " << metric);
      std::vector<double> v;
      for (const auto* r : rows) v.push_back(std::stod((*r)[csv.col(metric)]));
      const double n = static_cast<double>(v.size());
      double mean = 0.0;
      for (double x : v) mean += x / n;
      double var = 0.0;
      for (double x : v) var += (x - mean) * (x - mean);
      const double sd = v.size() > 1 ? std::sqrt(var / (n - 1.0)) : 0.0;
      std::sort(v.begin(), v.end());
      // Percentile, linear between order statistics: rank r = 1 + (n − 1)·p (1-based), as NumPy's default.
      auto pct = [&](double p) {
        const double rank = 1.0 + (n - 1.0) * p / 100.0;
        const int lo = static_cast<int>(rank);
        if (lo >= static_cast<int>(v.size())) return v.back();
        return v[lo - 1] + (rank - lo) * (v[lo] - v[lo - 1]);
      };
      CHECK(close(st["mean"].get<double>(), mean));
      CHECK(close(st["std"].get<double>(), sd));
      CHECK(st["min"].get<double>() == v.front());
      CHECK(st["max"].get<double>() == v.back());
      CHECK(close(st["p50"].get<double>(), pct(50)));
      CHECK(close(st["p90"].get<double>(), pct(90)));
      CHECK(close(st["statistic"].get<double>(), pct(95)));  // the default statistic, p95
      double& e = envelope[id + "|" + metric];
      e = std::max(e, pct(95));
      if (metric.rfind("a_filtered_ms2@x=", 0) == 0) deck_max = std::max(deck_max, pct(95));
      if (metric.rfind("body_a_ms2@vehicle=", 0) == 0) comfort_max = std::max(comfort_max, pct(95));
    }
  }
  for (const auto& env : s["envelopes"])
    for (const auto& [metric, e] : env["metrics"].items())
      CHECK(close(e["statistic"].get<double>(),
                  envelope.at(env["group"].get<std::string>() + "|" + env["train"].get<std::string>() + "|" +
                              env["band"].get<std::string>() + "|" + metric)));
  std::map<std::string, json> verdicts;
  for (const auto& v : s["verdicts"]) verdicts[v["id"].get<std::string>()] = v;
  REQUIRE(verdicts.count("deck_acceleration"));
  CHECK(close(verdicts["deck_acceleration"]["value"].get<double>(), deck_max));
  CHECK(verdicts["deck_acceleration"]["limit"].get<double>() == 3.5);  // ballasted, the default deck
  REQUIRE(verdicts.count("passenger_comfort"));
  // The verdict takes the larger value of its dt/2 rerun (issue 38).
  double refined = 1.0;
  for (const auto& c : s["convergence"]["checks"])
    if (c["check"] == "passenger_comfort" && c.contains("refined_value"))
      refined = std::max(1.0, c["refined_value"].get<double>() / c["value"].get<double>());
  CHECK(close(verdicts["passenger_comfort"]["value"].get<double>(), comfort_max * refined));
  CHECK(s["governing"]["overall"]["statistic"].get<double>() == verdicts["deck_acceleration"]["value"].get<double>());
}

TEST_CASE("The modal group's cases agree with eurocode's HSLM envelope", "[campaigns][aggregate][modal]") {
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const auto prepared = prepare(c);
  const auto csv = campaign_test::read_csv(run_dir(2) / "cases.csv");
  eurocode::EnvelopeOptions eo;
  for (const auto& t : c.groups[0].trains) eo.trains.push_back({t.name, t.axles});
  eo.speeds_m_per_s = c.groups[0].speeds_m_per_s;
  eo.run.sections_m = c.outputs.sections_m;
  const auto env = eurocode::run_modal_envelope(*prepared->modal[0], eo);
  for (std::size_t s = 0; s < c.outputs.sections_m.size(); ++s) {
    char x[16];
    std::snprintf(x, sizeof x, "%.6g", c.outputs.sections_m[s]);
    double a = 0.0, w = 0.0;
    for (const auto& row : csv.rows)
      if (row[csv.col("group")] == "hslm") {
        a = std::max(a, std::stod(row[csv.col(std::string("a_filtered_ms2@x=") + x)]));
        w = std::max(w, std::stod(row[csv.col(std::string("w_m@x=") + x)]));
      }
    CHECK(close(a, env.sections[s].acceleration_ms2.value));
    CHECK(close(w, env.sections[s].displacement_m.value));
  }
}

// summarise reads the modal group's stored cases; it solves none again (issue 21). Its design checks are
// those of the envelope eurocode solves; a failed case drops out (the checks incomplete), and a group
// whose cases all failed still shows every check, without a value.
TEST_CASE("The modal design checks come from the stored cases", "[campaigns][aggregate][modal]") {
  const Campaign c = parse_campaign(campaign_test::small_campaign());
  const auto prepared = prepare(c);
  const auto cases = expand_cases(c);
  const auto rows = Store(run_dir(2), c, cases.size(), false).load();
  REQUIRE(rows.size() == cases.size());
  const TrainGroup& g = c.groups[0];
  REQUIRE(g.solver == GroupSolver::modal);
  eurocode::EnvelopeOptions eo;
  for (const auto& t : g.trains) eo.trains.push_back({t.name, t.axles});
  eo.speeds_m_per_s = g.speeds_m_per_s;
  eo.run = modal_run_options(c, g);
  std::map<std::string, eurocode::Verdict> solved;
  for (const auto& v :
       eurocode::design_checks(*prepared->modal[0], eurocode::run_modal_envelope(*prepared->modal[0], eo), design_check_input(c)))
    solved[g.name + "/" + v.id] = v;
  auto verdicts_of = [&](const std::vector<CaseResult>& r) {
    std::map<std::string, eurocode::Verdict> m;
    for (const auto& v : summarise(*prepared, cases, r).verdicts) m[v.id] = v;
    return m;
  };
  const std::string dyn = g.name + "/dynamic_factor_eq_6_15_moment";
  const auto read = verdicts_of(rows);
  REQUIRE(read.count(dyn));
  CHECK(read.at(dyn).value == solved.at(dyn).value);  // bit for bit: the same passages, stored exactly
  CHECK(read.at(dyn).governing->train == solved.at(dyn).governing->train);
  CHECK(read.at(dyn).governing->speed_m_per_s == solved.at(dyn).governing->speed_m_per_s);

  // The governing case failed: the verdict moves to another case and is incomplete, not dropped.
  auto holed = rows;
  int failed = 0;
  for (auto& r : holed) {
    const Case& cs = cases[static_cast<std::size_t>(r.index)];
    if (cs.group == 0 && g.trains[cs.train].name == solved.at(dyn).governing->train &&
        cs.speed_m_per_s == solved.at(dyn).governing->speed_m_per_s) {
      r.status = "failed";
      r.metrics.clear();
      ++failed;
    }
  }
  REQUIRE(failed == 1);
  const auto h = verdicts_of(holed);
  REQUIRE(h.count(dyn));
  CHECK(h.at(dyn).value < solved.at(dyn).value);
  CHECK(h.at(dyn).status == eurocode::CheckStatus::incomplete);  // an info comparison over holes is no comparison
  CHECK(h.at(g.name + "/vertical_deflection").status == eurocode::CheckStatus::incomplete);

  // Every modal case failed: the group's checks are still there.
  auto none = rows;
  for (auto& r : none)
    if (cases[static_cast<std::size_t>(r.index)].group == 0) {
      r.status = "failed";
      r.metrics.clear();
    }
  const auto n = verdicts_of(none);
  REQUIRE(n.count(dyn));
  CHECK(n.at(dyn).status == eurocode::CheckStatus::incomplete);
  CHECK_FALSE(n.at(dyn).has_value);
  CHECK(n.count(g.name + "/vertical_deflection"));
}

TEST_CASE("The store refuses another campaign and a finished campaign runs no case again", "[campaigns][store]") {
  const fs::path dir = campaign_test::temp_dir("store");
  json small = campaign_test::small_campaign();
  small["trains"] = json::array({small["trains"][0]});  // the modal group: fast
  RunOptions o;
  o.output_dir = dir.string();
  o.quiet = true;
  const int first = run_campaign_cli(small, o);
  REQUIRE((first == 0 || first == 1));
  const std::string csv = campaign_test::read_file(dir / "cases.csv");
  const Campaign c = parse_campaign(small);
  const auto wall_before = Store(dir, c, expand_cases(c).size(), false).load();
  fs::remove(dir / "cases.csv");
  CHECK(run_campaign_cli(small, o) == first);  // no --resume needed: nothing is left to do
  CHECK(campaign_test::read_file(dir / "cases.csv") == csv);
  const auto wall_after = Store(dir, c, expand_cases(c).size(), false).load();
  REQUIRE(wall_after.size() == wall_before.size());
  for (std::size_t k = 0; k < wall_after.size(); ++k) CHECK(wall_after[k].wall_time_s == wall_before[k].wall_time_s);

  json other = small;
  other["bridge"]["damping_ratio"] = 0.02;
  CHECK(run_campaign_cli(other, o) == 2);
  CHECK(campaign_test::read_file(dir / "cases.csv") == csv);  // untouched
  const std::string stored = Store(dir, c, expand_cases(c).size(), false).stored_campaign();
  CHECK(json::parse(stored) == c.normalised);
}

TEST_CASE("Percentiles and statistics follow their definitions", "[campaigns][aggregate]") {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};  // sorted 1 2 3 4
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  CHECK(percentile_sorted(sorted, 0) == 1.0);
  CHECK(percentile_sorted(sorted, 100) == 4.0);
  CHECK(percentile_sorted(sorted, 50) == Approx(2.5));
  CHECK(percentile_sorted(sorted, 95) == Approx(3.85));  // h = 3·0.95 = 2.85 → 3 + 0.85
  Statistic s;
  s.kind = Statistic::Kind::mean_plus_k_std;
  s.value = 2.0;
  CHECK(statistic_of(v, s) == Approx(2.5 + 2.0 * std::sqrt(5.0 / 3.0)));
  s.kind = Statistic::Kind::max;
  CHECK(statistic_of(v, s) == 4.0);
}

TEST_CASE("The checked statistic is the one the campaign names", "[campaigns][aggregate]") {
  const fs::path& dir = run_dir(1);
  const Campaign base = parse_campaign(campaign_test::small_campaign());
  const auto rows = Store(dir, base, expand_cases(base).size(), false).load();
  const auto csv = campaign_test::read_csv(dir / "cases.csv");
  for (const std::string stat : {"mean", "max", "mean+1.5std", "p50"}) {
    INFO(stat);
    json r = campaign_test::small_campaign();
    r["checks"]["statistic"] = stat;
    const Campaign c = parse_campaign(r);
    const auto prepared = prepare(c);
    const Summary s = summarise(*prepared, expand_cases(c), rows);
    // Direct: per cell and section the statistic of a_filtered over the realisations, then the max.
    std::map<std::string, std::vector<double>> cells;
    for (const auto& row : csv.rows)
      for (std::size_t k = 0; k < csv.header.size(); ++k)
        if (csv.header[k].rfind("a_filtered_ms2@x=", 0) == 0)
          cells[row[csv.col("group")] + row[csv.col("train")] + row[csv.col("band")] + row[csv.col("speed_kmh")] + csv.header[k]]
              .push_back(std::stod(row[k]));
    double expected = 0.0;
    for (auto& [id, v] : cells) {
      double mean = 0.0, var = 0.0;
      for (double x : v) mean += x / v.size();
      for (double x : v) var += (x - mean) * (x - mean);
      const double sd = v.size() > 1 ? std::sqrt(var / (v.size() - 1.0)) : 0.0;
      std::sort(v.begin(), v.end());
      const double median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
      const double value = stat == "mean" ? mean : stat == "max" ? v.back() : stat == "p50" ? median : mean + 1.5 * sd;
      expected = std::max(expected, value);
    }
    REQUIRE(!s.verdicts.empty());
    CHECK(s.verdicts.front().id == "deck_acceleration");
    CHECK(close(s.verdicts.front().value, expected));
  }
}

TEST_CASE("JUnit XML has one test case per verdict and failures as failures", "[campaigns][junit]") {
  const fs::path dir = campaign_test::temp_dir("junit");
  json r = campaign_test::small_campaign();
  r["trains"] = json::array({r["trains"][0]});
  RunOptions o;
  o.output_dir = (dir / "out").string();
  o.junit_path = (dir / "checks.xml").string();
  o.quiet = true;
  const int status = run_campaign_cli(r, o);
  const json s = json::parse(campaign_test::read_file(dir / "out" / "summary.json"));
  const std::string xml = campaign_test::read_file(dir / "checks.xml");
  int fails = 0;
  for (const auto& v : s["verdicts"]) {
    CHECK(xml.find("name=\"" + v["id"].get<std::string>() + "\"") != std::string::npos);
    fails += v["status"] == "fail" || v["status"] == "unresolved";  // both a JUnit <failure> and exit 1
  }
  auto count = [&](const std::string& what) {
    int n = 0;
    for (auto at = xml.find(what); at != std::string::npos; at = xml.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(count("<testcase ") == static_cast<int>(s["verdicts"].size()));
  CHECK(count("<failure ") == fails);
  CHECK(status == (fails > 0 ? 1 : 0));
}

TEST_CASE("The parse and prepare's parallel loops keep to the run's threads, on any thread of the process",
          "[campaigns][threads]") {
  // Each index's OpenMP thread, from a loop started on a thread of its own (a line's bridges are parsed and
  // prepared there): with one run thread every index runs on thread 0; the lowest index's error is rethrown.
  auto threads_used = [](int n_indices) {
    std::vector<int> tid(static_cast<std::size_t>(n_indices), -1);
    std::thread t([&] { each_in_parallel(n_indices, [&](int i) { tid[static_cast<std::size_t>(i)] = omp_get_thread_num(); }); });
    t.join();
    return std::set<int>(tid.begin(), tid.end());
  };
  const int before = parallel_threads().load();
  parallel_threads() = 1;
  CHECK(threads_used(64) == std::set<int>{0});
  parallel_threads() = 2;
  CHECK(threads_used(64).size() <= 2);
  parallel_threads() = before;
  CHECK_THROWS_WITH(each_in_parallel(8,
                                     [](int i) {
                                       if (i >= 3) throw std::runtime_error("index " + std::to_string(i));
                                     }),
                    "index 3");
}
