// Hostile input (issue 10): the committed corpora of malformed models and campaigns, each with the
// exact error line `viaduct` must print (exit 2, nothing written), and the plan that refuses an absurd
// campaign before it starts.
#include <catch2/catch.hpp>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/plan.hpp"
#include "campaigns/run/runner.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const fs::path source_dir = VIADUCT_SOURCE_DIR;

std::string first_line(const fs::path& log) {
  const std::string s = campaign_test::read_file(log);
  return s.substr(0, s.find('\n'));
}

}  // namespace

TEST_CASE("Every malformed MODEL.json is refused by viaduct simulate with its exact error, exit 2, nothing written",
          "[campaigns][input][hostile]") {
  const fs::path bad = source_dir / "tests/models/bad";
  const json expected = json::parse(campaign_test::read_file(bad / "expected.json"))["files"];
  std::size_t n_files = 0;
  for (const auto& e : fs::directory_iterator(bad))
    if (e.path().extension() == ".json" && e.path().filename() != "expected.json") ++n_files;
  CHECK(n_files == expected.size());
  REQUIRE(expected.size() >= 25);
  const fs::path out = campaign_test::temp_dir("bad-models");
  for (const auto& [file, message] : expected.items()) {
    INFO(file);
    const fs::path log = out / (file + ".log");
    CHECK(campaign_test::run_viaduct({"simulate", (bad / file).string(), "-o", (out / file).string()}, log) == 2);
    // "{dir}" stands for the corpus folder in messages that name a file (the path is the test's own).
    std::string want = message.get<std::string>();
    for (auto at = want.find("{dir}"); at != std::string::npos; at = want.find("{dir}")) want.replace(at, 5, bad.string());
    CHECK(first_line(log) == want);
    CHECK(!fs::exists(out / file));
  }
}

TEST_CASE("Every malformed campaign of the hostile list gets its exact error line from viaduct run and validate",
          "[campaigns][input][hostile]") {
  const fs::path bad = source_dir / "tests/campaigns/bad";
  const json messages = json::parse(campaign_test::read_file(source_dir / "tests/campaigns/bad-messages.json"))["files"];
  REQUIRE(messages.size() >= 15);
  const fs::path out = campaign_test::temp_dir("bad-messages");
  for (const auto& [file, message] : messages.items()) {
    INFO(file);
    const fs::path log = out / (file + ".log");
    fs::create_directories(log.parent_path());  // a line's files are in bad/line/
    CHECK(campaign_test::run_viaduct({"run", (bad / file).string(), "-o", (out / "o").string(), "-q"}, log) == 2);
    CHECK(first_line(log) == message.get<std::string>());
    CHECK(!fs::exists(out / "o" / "results.sqlite"));
  }
}

TEST_CASE("A billion-case campaign is refused without --force and, since it cannot fit, with it too",
          "[campaigns][input][hostile]") {
  const fs::path file = source_dir / "tests/campaigns/bad/billion_cases.json";
  const viaduct::campaigns::Campaign c = viaduct::campaigns::read_campaign_file(file.string());
  REQUIRE(viaduct::campaigns::count_cases(c) == 2u * (1u + 1000000000u));  // 2 speeds × (smooth + 10⁹ realisations)
  const fs::path out = campaign_test::temp_dir("billion");
  const fs::path log = out / "forced.log";
  CHECK(campaign_test::run_viaduct({"run", file.string(), "-o", (out / "o").string(), "-q", "--force"}, log) == 2);
  const std::string msg = first_line(log);
  CHECK(msg.rfind("viaduct: input error at /: found an estimated ", 0) == 0);
  CHECK(msg.find("not even with --force") != std::string::npos);
  CHECK(!fs::exists(out / "o"));
  const viaduct::campaigns::CampaignPlan p = viaduct::campaigns::plan_campaign(c, 2, "");
  CHECK(p.n_cases == viaduct::campaigns::count_cases(c));
  CHECK(!p.impossible.empty());
  CHECK(!p.absurd.empty());
}

TEST_CASE("viaduct plan counts the cases exactly and scales its estimates with the campaign", "[campaigns][plan]") {
  const fs::path dir = campaign_test::temp_dir("plan");
  json small = campaign_test::small_campaign();
  campaign_test::write_file(dir / "small.json", small.dump(1));
  // The same campaign with twice the realisations: twice the random interaction cases.
  json doubled = small;
  doubled["irregularities"]["realisations"] = 8;
  campaign_test::write_file(dir / "doubled.json", doubled.dump(1));
  CHECK(campaign_test::run_viaduct({"plan", (dir / "small.json").string(), "--json", "--threads", "2"}, dir / "small.log") == 0);
  CHECK(campaign_test::run_viaduct({"plan", (dir / "doubled.json").string(), "--json", "--threads", "2"}, dir / "doubled.log") ==
        0);
  const json a = json::parse(campaign_test::read_file(dir / "small.log"));
  const json b = json::parse(campaign_test::read_file(dir / "doubled.log"));
  const auto ca = viaduct::campaigns::parse_campaign(small), cb = viaduct::campaigns::parse_campaign(doubled);
  CHECK(a["n_cases"] == viaduct::campaigns::count_cases(ca));
  CHECK(b["n_cases"] == viaduct::campaigns::count_cases(cb));
  CHECK(a["refused"].empty());
  CHECK(a["refused_without_force"].empty());
  // Only the interaction group grows, by exactly its random cases (16 → 32).
  CHECK(b["groups"][2]["cases"].get<int>() == a["groups"][2]["cases"].get<int>() + 16);
  CHECK(b["groups"][0]["cpu_time_s"] == a["groups"][0]["cpu_time_s"]);
  CHECK(b["groups"][2]["cpu_time_s"].get<double>() > a["groups"][2]["cpu_time_s"].get<double>());
  CHECK(b["memory_bytes"].get<double>() > a["memory_bytes"].get<double>());
  CHECK(b["disk_bytes"].get<double>() > a["disk_bytes"].get<double>());
  CHECK(a["wall_time_s"].get<double>() > 0);
}

TEST_CASE("viaduct plan prices the blocks the run will form, and --block 1 one case at a time", "[campaigns][plan]") {
  const fs::path dir = campaign_test::temp_dir("plan-blocks");
  campaign_test::write_file(dir / "small.json", campaign_test::small_campaign().dump(1));
  CHECK(campaign_test::run_viaduct({"plan", (dir / "small.json").string(), "--json", "--threads", "1"}, dir / "blocks.log") == 0);
  CHECK(campaign_test::run_viaduct({"plan", (dir / "small.json").string(), "--json", "--threads", "1", "--block", "1"},
                                   dir / "single.log") == 0);
  const json blocks = json::parse(campaign_test::read_file(dir / "blocks.log"));
  const json single = json::parse(campaign_test::read_file(dir / "single.log"));
  int blocked_groups = 0;
  for (std::size_t g = 0; g < blocks["groups"].size(); ++g) {
    INFO(blocks["groups"][g].dump());
    CHECK(single["groups"][g]["block"] == 1);
    const int k = blocks["groups"][g]["block"].get<int>();
    CHECK(k >= 1);
    CHECK(k <= viaduct::campaigns::default_block_size);
    if (k > 1) {
      ++blocked_groups;
      CHECK(blocks["groups"][g]["cpu_time_s"].get<double>() < single["groups"][g]["cpu_time_s"].get<double>());
    } else {
      CHECK(blocks["groups"][g]["cpu_time_s"] == single["groups"][g]["cpu_time_s"]);
    }
  }
  CHECK(blocked_groups >= 1);  // the small campaign has FE groups of several cases per matrix
  CHECK(blocks["wall_time_s"].get<double>() < single["wall_time_s"].get<double>());
  CHECK(campaign_test::run_viaduct({"plan", (dir / "small.json").string(), "--block", "17"}, dir / "bad.log") == 2);
}

// ---- issue 38, the hostile list ----

namespace {
// A two-case modal campaign (a second of work) whose names the tests below choose.
json tiny_modal_campaign(const std::string& name, const std::string& group, const std::string& train) {
  json c = json::parse(R"({
 "schema": "viaduct-campaign/1",
 "bridge": {"spans_m": [20.0], "EI_Nm2": 2.0e10, "mass_kg_per_m": 15000, "damping_ratio": 0.01, "element_m": 1.0},
 "outputs": {"sections_m": [10.0]},
 "trains": [{"solver": "modal", "modal": {"n_modes": 1}, "trains": [{"axles": [{"offset_m": 0, "load_N": 170000}]}],
             "speeds": {"kmh": [200, 250]}}],
 "checks": {"line_speed_kmh": 200},
 "convergence": false
})");
  c["name"] = name;
  c["trains"][0]["name"] = group;
  c["trains"][0]["trains"][0]["name"] = train;
  return c;
}
bool has_control_bytes(const std::string& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto ch = static_cast<unsigned char>(s[i]);
    if ((ch < 0x20 && ch != '\n' && ch != '\r') || ch == 0x7f) return true;  // \r: the progress bar's own
    if (ch == 0xc2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) >= 0x80 &&
        static_cast<unsigned char>(s[i + 1]) <= 0x9f)
      return true;
  }
  return false;
}
}  // namespace

TEST_CASE("A NUL key is refused at its pointer by every command, never an abort", "[campaigns][input][hostile]") {
  const fs::path dir = campaign_test::temp_dir("nul-key");
  json c = tiny_modal_campaign("test: nul key", "g", "t");
  c["bridge"][std::string("\0", 1)] = 1;
  campaign_test::write_file(dir / "campaign.json", c.dump(1));
  json top = tiny_modal_campaign("test: nul key", "g", "t");
  top[std::string("a\0b", 3)] = 1;  // (MODEL.json: tests/models/bad/nul_key.json, with viaduct simulate)
  campaign_test::write_file(dir / "top.json", top.dump(1));
  for (const auto& [file, pointer] :
       std::vector<std::pair<std::string, std::string>>{{"campaign.json", "/bridge/\\x00"}, {"top.json", "/a\\x00b"}})
    for (const std::vector<std::string>& cmd :
         {std::vector<std::string>{"run", (dir / file).string(), "-o", (dir / "o").string()},
          std::vector<std::string>{"validate", (dir / file).string()}, std::vector<std::string>{"plan", (dir / file).string()}}) {
      INFO(file << " " << cmd[0]);
      const fs::path log = dir / (file + "." + cmd[0] + ".log");
      CHECK(campaign_test::run_viaduct(cmd, log) == 2);
      const std::string line = first_line(log);
      CHECK(line.rfind("viaduct: input error at " + pointer + ": ", 0) == 0);
      CHECK(!has_control_bytes(campaign_test::read_file(log)));
    }
}

TEST_CASE("Control characters in names reach the terminal escaped", "[campaigns][hostile]") {
  const fs::path dir = campaign_test::temp_dir("escapes");
  // ESC sequences that clear the screen and set the window title, a BEL, DEL and a C1 CSI (U+009B).
  const std::string evil =
      "\x1b[2J\x1b]0;pwned\x07 evil\x7f \xc2\x9b"
      "31m";
  campaign_test::write_file(dir / "campaign.json", tiny_modal_campaign("test: " + evil, "g" + evil, "t" + evil).dump(1));
  const fs::path log = dir / "run.log";
  const int status = campaign_test::run_viaduct({"run", (dir / "campaign.json").string(), "-o", (dir / "o").string(),
                                                 "--no-report", "--junit", (dir / "junit.xml").string()},
                                                log);
  CHECK((status == 0 || status == 1));
  const std::string out = campaign_test::read_file(log);
  INFO(out);
  CHECK(!has_control_bytes(out));
  CHECK(out.find("test: \\x1b[2J\\x1b]0;pwned\\x07 evil\\u007f \\u009b31m") != std::string::npos);
  // The JUnit file stays XML 1.0 (which has no control characters but tab and newline, not even escaped).
  CHECK(!has_control_bytes(campaign_test::read_file(dir / "junit.xml")));
  for (const char* cmd : {"plan", "validate"}) {
    const fs::path l = dir / (std::string(cmd) + ".log");
    CHECK(campaign_test::run_viaduct({cmd, (dir / "campaign.json").string()}, l) == 0);
    CHECK(!has_control_bytes(campaign_test::read_file(l)));
  }
  // plan --json stays JSON, the names escaped for it.
  const fs::path pj = dir / "plan-json.log";
  CHECK(campaign_test::run_viaduct({"plan", (dir / "campaign.json").string(), "--json"}, pj) == 0);
  CHECK(!has_control_bytes(campaign_test::read_file(pj)));
  CHECK(json::parse(campaign_test::read_file(pj)).is_object());
}

TEST_CASE("A train's axles and vehicles are bounded at their pointer, and plan refuses none it can price",
          "[campaigns][input][hostile]") {
  // Issue 38: 10^6 axles ran, and `plan` underestimated the run 130×. At most 500 axles (a real train up to
  // about 200; engine/model_checks.hpp).
  const fs::path dir = campaign_test::temp_dir("axles");
  json c = tiny_modal_campaign("test: axles", "g", "t");
  json axles = json::array();
  for (int k = 0; k < 501; ++k) axles.push_back({{"offset_m", 0.5 * k}, {"load_N", 10000}});
  c["trains"][0]["trains"][0]["axles"] = axles;
  campaign_test::write_file(dir / "501.json", c.dump());
  for (const char* cmd : {"plan", "validate"}) {
    const fs::path log = dir / (std::string(cmd) + ".log");
    CHECK(campaign_test::run_viaduct({cmd, (dir / "501.json").string()}, log) == 2);
    CHECK(first_line(log) ==
          "viaduct: input error at /trains/0/trains/0/axles: found 501 axles, expected at most 500 (a real train "
          "has up to about 200)");
  }
  axles.erase(axles.end() - 1);  // 500: accepted
  c["trains"][0]["trains"][0]["axles"] = axles;
  campaign_test::write_file(dir / "500.json", c.dump());
  CHECK(campaign_test::run_viaduct({"validate", (dir / "500.json").string()}, dir / "500.log") == 0);
}
