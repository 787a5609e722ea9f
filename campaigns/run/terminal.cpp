#include "campaigns/run/terminal.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "campaigns/cases/case_metrics.hpp"
#include "eurocode/speed_range.hpp"
#include "input/output_safety.hpp"
#include "input/units.hpp"

namespace viaduct::campaigns {

// The uncertain runs' estimates under the verdicts (summary.json uncertainty, docs/uncertainty.md).
static std::string join_strings(const nlohmann::json& a) {
  std::string out;
  for (const auto& x : a) out += (out.empty() ? "" : ", ") + x.get<std::string>();
  return out;
}

// The run's outcome in one line, then each required check not made or not resolved, with how to make it
// (summary.json "missing_checks"): PASS only when every required check was made and passed.
static void print_outcome(const nlohmann::json& s) {
  const std::string outcome = s.value("outcome", "");
  const std::string planar = s.contains("not_checkable_in_planar_model") && !s["not_checkable_in_planar_model"].empty()
                                 ? " (not checkable in a planar model: " + join_strings(s["not_checkable_in_planar_model"]) + ")"
                                 : "";
  if (outcome == "pass")
    std::printf("  PASS of the checks made: every required check was made and passes%s\n", printable(planar).c_str());
  else if (outcome == "fail") std::printf("  FAIL: at least one check fails\n");
  else if (outcome == "incomplete") std::printf("  INCOMPLETE: required checks were not made — no pass (exit 1)\n");
  else if (outcome == "unresolved") std::printf("  NOT PASSED: a check is unresolved\n");
  if (!s.contains("missing_checks")) return;
  for (const auto& m : s["missing_checks"])
    std::printf("    %s (%s): %s\n      to make it: %s\n", printable(m.value("check", "")).c_str(), m.value("status", "").c_str(),
                printable(units_in_text(m.value("reason", ""))).c_str(), m.value("how", "").c_str());
}

static void print_uncertainty(const nlohmann::json& s) {
  if (!s.contains("uncertainty")) return;
  const nlohmann::json& u = s["uncertainty"];
  const int level = static_cast<int>(std::lround(u.value("confidence", 0.95) * 100));
  std::printf("  uncertain parameters: %zu runs (%s design, %d samples)\n", u.value("runs", std::size_t{0}),
              u.value("design", "").c_str(), u.value("samples", 0));
  for (const auto& c : u["checks"]) {
    const std::string id = printable(c.value("id", ""));
    if (c.value("status", "") != "ok") {
      std::printf("    %-42s %s\n", id.c_str(),
                  c.value("status", "") == "not_checked" ? "not checked (no run has a value for it)"
                                                         : "incomplete (a run has a failed or unfinished case)");
      continue;
    }
    std::printf("    %-42s P(exceed %.4g) = %.4g [%.4g, %.4g] (Wilson %d %%, %d of %d runs); %s %.4g [%.4g, %.4g]\n", id.c_str(),
                c["limit"].get<double>(), c["probability_of_exceedance"].get<double>(), c["wilson"][0].get<double>(),
                c["wilson"][1].get<double>(), level, c["n_exceeding"].get<int>(), c["n"].get<int>(),
                u.value("statistic", "").c_str(), c["characteristic"].get<double>(),
                c["characteristic_bootstrap"][0].get<double>(), c["characteristic_bootstrap"][1].get<double>());
  }
}

void print_run_result(const Campaign& campaign, const std::vector<Case>& cases, const Summary& summary, double wall,
                      int n_threads, std::size_t n_run) {
  std::printf("viaduct run: %s: %zu cases, %.1f s on %d thread%s (%.1f cases/min this run), hash %s\n",
              printable(campaign.name).c_str(), cases.size(), wall, n_threads, n_threads == 1 ? "" : "s",
              wall > 0 ? n_run / wall * 60.0 : 0.0, campaign.hash.c_str());
  for (const auto& v : summary.verdicts) {
    const std::string status = eurocode::to_string(v.status);
    // Ids, trains, variants and notes carry the campaign's names: printable (issue 38).
    const std::string id = printable(v.id);
    // One spelling for the reader (input/units.hpp), padded to 6 columns (not bytes: "²" is two).
    std::string unit = unit_text(v.unit);
    std::size_t cols = 0;
    for (const char ch : unit) cols += (static_cast<unsigned char>(ch) & 0xC0) != 0x80;
    unit.append(cols < 6 ? 6 - cols : 0, ' ');
    if (status == "not_checkable_in_planar_model") {  // no value and no limit to show
      std::printf("  %-44s %-30s %s\n", id.c_str(), status.c_str(), unit.c_str());
      continue;
    }
    // Static load models (LM71) have no speed.
    std::string governing;
    if (v.governing)
      governing = v.governing->speed_m_per_s > 0
                      ? v.governing->train + " @ " + label(eurocode::speed_kmh(v.governing->speed_m_per_s)) + " km/h"
                      : v.governing->train + " (static)";
    if (v.governing && !v.governing->variant.empty()) governing += " [" + v.governing->variant + "]";
    if (v.governing && v.governing->contact_loss_cases > 0)
      governing += " CONTACT LOSS in " + std::to_string(v.governing->contact_loss_cases);
    // The limit only where one applies (never "limit 0"); a check not made prints its reason (the note).
    char lim[32] = "-", value[32] = "-";
    if (v.limit > 0) std::snprintf(lim, sizeof lim, "%.4g", v.limit);
    if (v.has_value) std::snprintf(value, sizeof value, "%.4g", v.value);
    const bool made = v.has_value && v.status != eurocode::CheckStatus::not_checked;
    std::printf("  %-44s %-30s %10s %s limit %8s  %s\n", id.c_str(), status.c_str(), value, unit.c_str(), lim,
                printable(made ? governing : units_in_text(v.note)).c_str());
  }
  print_uncertainty(summary.json);
  print_outcome(summary.json);
}

}  // namespace viaduct::campaigns
