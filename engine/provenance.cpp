#include <unistd.h>

#include <ctime>

#include "engine/build_info.hpp"

namespace viaduct {

std::string utc_now(const char* strftime_format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  return std::strftime(buf, sizeof buf, strftime_format, &tm) > 0 ? buf : "";
}

nlohmann::json run_provenance(int threads, int ranks) {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  const BuildInfo& b = build_info();
  return {{"version", b.version},  {"git_revision", b.git_revision},     {"build", b.build},
          {"date_utc", utc_now()}, {"host", host[0] ? host : "unknown"}, {"threads", threads},
          {"ranks", ranks}};
}

}  // namespace viaduct
