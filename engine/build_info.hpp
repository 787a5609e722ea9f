#pragma once
// What built this program (issue 19: a result names the code that produced it): the project version, the
// git revision at build time ("-dirty" with uncommitted changes), and the build's type, compiler and
// flags (-march). Generated at build time by engine/build_info.cmake.
#include <nlohmann/json.hpp>
#include <string>

namespace viaduct {

struct BuildInfo {
  std::string version;       // "0.1.0"
  std::string git_revision;  // 40 hex digits, "…-dirty", or "unknown (…)"
  std::string build;         // "Release, GNU 12.2.0, -march=x86-64-v2 …"
};
const BuildInfo& build_info();

// A run's provenance, for summary.json, the store's meta and the report:
// {"version", "git_revision", "build", "date_utc", "host", "threads", "ranks"}. date_utc is now, ISO 8601.
nlohmann::json run_provenance(int threads, int ranks);

// Now in UTC through strftime: ISO 8601 "2026-12-16T18:06:39Z" by default. The one clock of dates that
// outputs record (provenance, report and verification dates, the damaged store's file name).
std::string utc_now(const char* strftime_format = "%Y-%m-%dT%H:%M:%SZ");

}  // namespace viaduct
