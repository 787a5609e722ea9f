#include "campaigns/procedure/summarise.hpp"

#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/procedure/guards.hpp"
#include "campaigns/procedure/verdicts.hpp"
#include "input/output_safety.hpp"

#include <string>

namespace viaduct::campaigns {

using json = nlohmann::json;

bool Summary::passed() const { return outcome() == "pass"; }

std::string Summary::outcome() const {
  using eurocode::CheckStatus;
  auto any = [&](CheckStatus st) {
    return std::any_of(verdicts.begin(), verdicts.end(), [st](const eurocode::Verdict& v) { return v.status == st; });
  };
  if (any(CheckStatus::fail)) return "fail";
  if (!complete || n_failed > 0 || verdicts.empty() || any(CheckStatus::incomplete) || any(CheckStatus::not_checked))
    return "incomplete";
  if (any(CheckStatus::unresolved)) return "unresolved";
  return "pass";
}

namespace {
// How a required check that was not made (or not resolved) can be made: the title page and the terminal
// list it beside the verdict's own reason (its note).
std::string how_to_supply(const eurocode::Verdict& v) {
  using eurocode::CheckStatus;
  const std::string& id = v.id;
  if (v.status == CheckStatus::unresolved)
    return "refine what the note names (solver.dt_s, bridge.element_m, the speed step near the resonance, "
           "outputs.sections_m or bridge.rayleigh_modes) and run again";
  // What the note names, first match (the notes of this file, verdicts.cpp, post_run.cpp and guards.cpp) ...
  const auto says = [&](const char* what) { return v.note.find(what) != std::string::npos; };
  if (says("cases failed or diverged")) return "fix the cause named in summary.json failed_cases and run again";
  if (says("damping above EN 1991-2 Table 6.6"))
    return "give bridge.damping_source (a measurement, the authority's value) or use at most the Table 6.6 value";
  if (says("HSLM-A without")) return "run all ten HSLM-A trains (\"HSLM-A\") in a modal or moving-force group";
  if (says("HSLM-B")) return "give HSLM-B (EN 1991-2 Fig. 6.13) as a custom train with its source";
  if (says("middle half")) return "add outputs.sections_m in the middle half of every span";
  if (says("passenger vehicles not recorded") || says("outputs.vehicles"))
    return "record every passenger vehicle in outputs.vehicles";
  // ... else what the check itself needs.
  if (id == "speed_range")
    return v.status == CheckStatus::not_checked
               ? "give checks.line_speed_kmh (the line's maximum speed) and analyse every group up to 1.2 x it"
               : "extend each group's speeds to 1.2 x the line speed (EN 1991-2 6.4.6.2(1))";
  if (id == "passenger_comfort")
    return "add a train group of a real passenger train with \"interaction\": true on a track model, its passenger "
           "coaches recorded in outputs.vehicles (EN 1990 A2.4.4.3)";
  if (id.find("end_rotation") != std::string::npos)
    return "give limits.end_rotation_abutment_rad (and _between_decks_rad) with the railway authority's value and its "
           "source";
  if (says("cut-off") || says("n_modes")) return "keep every mode up to the EN 1990 A2.4.4.2.1(4)P cut-off";
  if (says("no bridge.EI_lateral_Nm2"))  // issue 40: a deck with torsion, no lateral stiffness (lateral_verdicts.cpp)
    return "give bridge.EI_lateral_Nm2 (the deck's lateral bending stiffness), and the limits and lateral actions the note "
           "names, each with its source";
  if (says("checks.lateral_actions"))  // issue 40: the lateral checks (campaigns/procedure/lateral_verdicts.hpp)
    return "give checks.lateral_actions (nosing EN 1991-2 6.5.2, wind, centrifugal), each with its value and source";
  if (id.find("lateral_frequency") != std::string::npos || id.find("transverse_") != std::string::npos)
    return "give the limit the note names (limits.<key>) with its source: EN 1990 A2.4.4.2.4 / Table A2.8 as read, a "
           "National Annex or the railway's rule";
  return "see the note: it names what was not made";
}
}  // namespace

void Summary::record_outcome() {
  json["verdicts"] = eurocode::to_json(verdicts);
  json["passed"] = passed();
  json["outcome"] = outcome();
  nlohmann::json missing = nlohmann::json::array();
  if (!complete)
    missing.push_back(
        {{"check", "cases"}, {"status", "incomplete"}, {"reason", "not every case finished"}, {"how", "viaduct run --resume"}});
  else if (n_failed > 0)
    missing.push_back({{"check", "cases"},
                       {"status", "incomplete"},
                       {"reason", std::to_string(n_failed) + " case(s) failed or diverged (summary.json failed_cases)"},
                       {"how", "fix the cause named in failed_cases and run again"}});
  for (const auto& v : verdicts)
    if (v.status == eurocode::CheckStatus::not_checked || v.status == eurocode::CheckStatus::incomplete ||
        v.status == eurocode::CheckStatus::unresolved)
      missing.push_back(
          {{"check", v.id}, {"status", eurocode::to_string(v.status)}, {"reason", v.note}, {"how", how_to_supply(v)}});
  json["missing_checks"] = missing;
  nlohmann::json planar = nlohmann::json::array();
  for (const auto& v : verdicts)
    if (v.status == eurocode::CheckStatus::not_checkable_in_planar_model) planar.push_back(v.id);
  json["not_checkable_in_planar_model"] = planar;
}

Summary summarise(const Prepared& p, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  const Campaign& c = *p.campaign;
  Summary out;
  std::vector<const CaseResult*> by_index(cases.size(), nullptr);
  for (const auto& r : results) {
    by_index.at(static_cast<std::size_t>(r.index)) = &r;
    if (r.status != "ok") ++out.n_failed;
  }
  out.complete = results.size() == cases.size();
  json& j = out.json;
  const CellReduction r = aggregate_cells(p, cases, results, by_index, out.complete, out.n_failed, j);
  j["failed_cases"] = failed_cases(results);  // "failed" or "diverged", with the message (and time)
  j["warnings"] = campaign_warnings(p, cases, results);
  for (const std::string& n : c.uncertain.notes) j["warnings"].push_back({{"scope", "uncertain"}, {"message", n}});
  if (const std::string rn = realisations_note(c); !rn.empty())
    j["warnings"].push_back({{"scope", "irregularities"}, {"message", "/irregularities/realisations: " + rn}});
  // One deck between two abutments: no joint between decks is checked (a viaduct checks each joint).
  if (c.checks.limits.end_rotation_between_decks_rad.overridden && c.bridge.n_decks() < 2)
    j["warnings"].push_back({{"scope", "limits"},
                             {"message",
                              "limits.end_rotation_between_decks_rad is given but no check uses it: the campaign "
                              "models one deck between abutments (no deck-to-deck joint)"}});

  if (out.complete) out.verdicts = campaign_verdicts(p, cases, by_index, r, j);
  // A verdict over a case set with holes is no verdict: with any failed or diverged case each check that
  // would pass or fail is "incomplete" (its value over the finished cases kept for information).
  // The same for the Eq. 6.15 comparisons (status info): their governing effect may be among the holes.
  if (out.n_failed > 0)
    for (auto& v : out.verdicts)
      if (v.status == eurocode::CheckStatus::pass || v.status == eurocode::CheckStatus::fail ||
          v.status == eurocode::CheckStatus::info) {
        v.status = eurocode::CheckStatus::incomplete;
        v.note += (v.note.empty() ? "" : "; ") + std::string("cases failed or diverged: the value is over the finished cases");
      }
  out.record_outcome();
  return out;
}

namespace {
std::string xml_escape(const std::string& text) {
  // XML 1.0 has no control characters but tab and newline, not even escaped: a name's ESC made the JUnit
  // file unreadable to CI (issue 38); they go as printable() writes them.
  const std::string s = printable(text, true);
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}
}  // namespace

std::string junit_xml(const Campaign& campaign, const std::vector<eurocode::Verdict>& verdicts) {
  // A required check not made (not_checked, incomplete) is an error, not a skip: the run is no pass.
  int failures = 0, skipped = 0, errors = 0;
  for (const auto& v : verdicts) {
    failures += v.status == eurocode::CheckStatus::fail || v.status == eurocode::CheckStatus::unresolved;
    skipped += v.status == eurocode::CheckStatus::not_checkable_in_planar_model;
    errors += v.status == eurocode::CheckStatus::not_checked || v.status == eurocode::CheckStatus::incomplete;
  }
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"viaduct checks: "
    << xml_escape(campaign.name) << "\" tests=\"" << verdicts.size() << "\" failures=\"" << failures << "\" errors=\"" << errors
    << "\" skipped=\"" << skipped << "\">\n";
  for (const auto& v : verdicts) {
    s << "    <testcase classname=\"viaduct.checks\" name=\"" << xml_escape(v.id) << "\">";
    const std::string what =
        v.quantity + " = " + label(v.value) + " " + v.unit + ", limit " + label(v.limit) + " (" + v.clause + ")";
    if (v.status == eurocode::CheckStatus::fail) s << "<failure message=\"" << xml_escape(what) << "\"/>";
    else if (v.status == eurocode::CheckStatus::incomplete)
      s << "<error message=\"" << xml_escape("incomplete: " + v.note + "; " + what) << "\"/>";
    else if (v.status == eurocode::CheckStatus::unresolved)
      s << "<failure message=\"" << xml_escape("unresolved: " + what + "; " + v.note) << "\"/>";
    else if (v.status == eurocode::CheckStatus::not_checkable_in_planar_model)
      s << "<skipped message=\"" << xml_escape("not checkable in a planar model: " + v.clause) << "\"/>";
    else if (v.status == eurocode::CheckStatus::not_checked)
      s << "<error message=\"" << xml_escape("not checked (a required check not made): " + v.note) << "\"/>";
    else if (v.status == eurocode::CheckStatus::info)  // no limit: what governs, for the record
      s << "<system-out>" << xml_escape("info (no pass/fail): " + (v.has_value ? what + "; " : std::string()) + v.note)
        << "</system-out>";
    s << "</testcase>\n";
  }
  s << "  </testsuite>\n</testsuites>\n";
  return s.str();
}

}  // namespace viaduct::campaigns
