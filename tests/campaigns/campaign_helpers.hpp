#pragma once
// Shared by the in-process campaign tests (they link the campaigns library; helpers.hpp alone is also
// used by tests that only run the `viaduct` program): a campaign's refusal, a run and its verdicts.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "campaigns/file/campaign.hpp"
#include "campaigns/run/runner.hpp"
#include "helpers.hpp"
#include "input/json_input.hpp"

namespace campaign_test {

// The InputError a campaign is refused with, none if it parses; its pointer or whole message,
// "(accepted)" if it parses.
inline std::optional<viaduct::InputError> refusal_of(const nlohmann::json& root) {
  try {
    (void)viaduct::campaigns::parse_campaign(root);
  } catch (const viaduct::InputError& e) {
    return e;
  }
  return std::nullopt;
}
inline std::string pointer_of(const nlohmann::json& root) {
  const auto e = refusal_of(root);
  return e ? e->pointer() : "(accepted)";
}
inline std::string message_of(const nlohmann::json& root) {
  const auto e = refusal_of(root);
  return e ? std::string(e->what()) : "(accepted)";
}

// Runs a campaign in process into temp_dir(name)/out (quiet, two threads): its summary.json, or null
// if it wrote none; `status` receives the exit status.
inline nlohmann::json run(const nlohmann::json& campaign, const std::string& name, int* status = nullptr) {
  viaduct::campaigns::RunOptions o;
  o.output_dir = (temp_dir(name) / "out").string();
  o.quiet = true;
  o.threads = 2;
  const int st = viaduct::campaigns::run_campaign_cli(campaign, o);
  if (status) *status = st;
  const std::filesystem::path summary = std::filesystem::path(o.output_dir) / "summary.json";
  return std::filesystem::exists(summary) ? nlohmann::json::parse(read_file(summary)) : nlohmann::json();
}

// A deck acceleration that passes but for the campaign running only some of HSLM-A1 … A10 (incomplete with
// that note alone: EN 1991-2 Table 6.4), as the tests' one- or two-train HSLM campaigns do.
inline bool pass_but_for_hslm_set(const nlohmann::json& v) {
  return v.value("status", "") == "incomplete" && v.value("note", "").find("HSLM-A without") != std::string::npos;
}

// The verdict of summary.json with this id, null if none.
inline const nlohmann::json* verdict(const nlohmann::json& s, const std::string& id) {
  for (const auto& v : s["verdicts"])
    if (v["id"] == id) return &v;
  return nullptr;
}

}  // namespace campaign_test
