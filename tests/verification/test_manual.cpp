// The verification manual's contract: the JSON keys, a failing check failing its case and the exit status,
// and `viaduct verify` writing the three files.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "verification/report.hpp"
#include "verification/suite.hpp"

using namespace viaduct::verification;
namespace fs = std::filesystem;

TEST_CASE("A check outside its tolerance fails its case and NaN never passes", "[verification][contract]") {
  CaseResult r;
  add_check(r, "a", 1.004, 1.0, 0.005);
  add_check(r, "b", 0.9, 1.0, 0.0, Criterion::at_least);
  finish(r);
  CHECK_FALSE(r.passed);
  CHECK(r.quantity == "b");  // the headline is the worst check
  CHECK(r.error == Approx(0.1));
  CaseResult n;
  add_check(n, "nan", not_a_number, 1.0, 1.0);
  finish(n);
  CHECK_FALSE(n.passed);
  CaseResult empty;
  finish(empty);
  CHECK_FALSE(empty.passed);  // a case that checks nothing cannot pass
  CaseResult ok;
  add_check(ok, "within", 1.004, 1.0, 0.005);
  add_check(ok, "bound", 2.0, 1.0, 0.0, Criterion::at_least);
  finish(ok);
  CHECK(ok.passed);
  SuiteResult s;
  s.cases = {ok, r};
  s.n_failed = 1;
  CHECK(exit_status(s) == 1);
  s.cases = {ok};
  s.n_failed = 0;
  CHECK(exit_status(s) == 0);
}

TEST_CASE("verification.json carries the contract's keys", "[verification][contract]") {
  SuiteOptions o;
  o.only = {"beam.simply_supported", "vehicle.manchester_frequencies"};
  const SuiteResult s = run_suite(o);
  const nlohmann::json j = to_json(s);
  for (const char* k : {"version", "date", "cases", "passed", "n_cases", "n_failed"}) CHECK(j.contains(k));
  REQUIRE(j["cases"].size() == 2);
  CHECK(j["n_cases"] == 2);
  for (const auto& c : j["cases"])
    for (const char* k :
         {"id", "title", "purpose", "reference", "source", "computed", "expected", "error", "tolerance", "passed"})
      CHECK(c.contains(k));
  CHECK(j["cases"][0]["id"] == "beam.simply_supported");
  CHECK(j["passed"] == true);
  const std::string md = markdown_summary(s, "viaduct verify --markdown docs/verification.md");
  CHECK(md.find(s.version) != std::string::npos);
  CHECK(md.find(s.date) != std::string::npos);
  CHECK(md.find("`beam.simply_supported`") != std::string::npos);
}

TEST_CASE("viaduct verify writes verification.json, .html and .pdf and exits 0", "[verification][cli]") {
  const fs::path dir = fs::path(VIADUCT_TEST_OUTPUT_DIR) / "verify-beams";
  fs::remove_all(dir);
  const std::string cmd = std::string(VIADUCT_EXE) + " verify -q --only beam. --only psd.band_variance -o " + dir.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(dir / "verification.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["n_cases"] == 5);
  CHECK(j["n_failed"] == 0);
  CHECK(fs::file_size(dir / "verification.html") > 1000);
  // With matplotlib (Debian's python3-matplotlib) the PDF is written too.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0)
    CHECK(fs::file_size(dir / "verification.pdf") > 1000);
  // An unknown case is a usage error (exit 2).
  const std::string bad = std::string(VIADUCT_EXE) + " verify -q --only no.such.case -o " + dir.string() + " 2>/dev/null";
  const int rc = std::system(bad.c_str());
  CHECK(WEXITSTATUS(rc) == 2);
}

TEST_CASE("Without matplotlib viaduct verify writes the JSON and the HTML with an install hint, and no PDF",
          "[verification][cli]") {
  const fs::path dir = fs::path(VIADUCT_TEST_OUTPUT_DIR) / "verify-no-matplotlib";
  fs::remove_all(dir);
  const std::string cmd = std::string(VIADUCT_EXE) + " verify -q --only beam.simply_supported --python /nonexistent/python3 -o " +
                          dir.string() + " 2> " + (dir.string() + ".err");
  REQUIRE(std::system(cmd.c_str()) == 0);  // the cases passed: a missing plotting library only warns
  CHECK(fs::exists(dir / "verification.json"));
  CHECK_FALSE(fs::exists(dir / "verification.pdf"));
  std::ifstream html(dir / "verification.html");
  const std::string text((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  CHECK(text.find("apt-get install -y python3-matplotlib") != std::string::npos);
  CHECK(text.find("beam.simply_supported") != std::string::npos);
}
