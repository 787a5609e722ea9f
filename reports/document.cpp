#include "reports/document.hpp"

#include <Eigen/Core>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "eurocode/checks.hpp"
#include "eurocode/damping.hpp"
#include "eurocode/frequency_limits.hpp"
#include "eurocode/screening.hpp"
#include "eurocode/trains.hpp"
#include "campaigns/cases/case_metrics.hpp"
#include "reports/document_parts.hpp"
#include "reports/format.hpp"

namespace viaduct::reports {
namespace {

using json = nlohmann::json;

using namespace detail;

void appendix(Builder& b, const RunFolder& f, const DocumentOptions& o) {
  b.heading("Appendix: reproducibility", 2, true);
  auto& t = b.table("versions", "Versions", {"item", "value"});
  t.rows.push_back({"Viaduct (report)", o.report_version});
  t.rows.push_back({"Viaduct (run)", run_identity(f.summary)});
  if (const json& prov = get(f.summary, "provenance"); prov.is_object())
    for (const auto& [k, v] : prov.items())
      t.rows.push_back({"summary.json provenance " + k, v.is_string() ? v.get<std::string>() : v.dump()});
  t.rows.push_back({"libraries (report build)", versions_line()});
  t.rows.push_back({"plotting", o.matplotlib.empty() ? "matplotlib not available: no figures, no PDF" : o.matplotlib});
  for (const auto& [k, v] : f.store_meta) t.rows.push_back({"results.sqlite meta " + k, v});
  std::string files;
  for (const auto& [name, size] : f.files) files += (files.empty() ? "" : ", ") + name + " (" + std::to_string(size) + " B)";
  t.rows.push_back({"files in " + f.dir.string(), files});
  // Seeds
  const json& irr = get(f.campaign, "irregularities");
  b.heading("Seeds", 3);
  b.para("Each realisation's random stream is a pure function of (campaign seed, case key); campaign seed: " +
         str(get(irr, "seed"), "not recorded") + ". The seed of every case is in cases.csv.");
  if (f.cases) {
    const int kb = f.cases->column("band"), kr = f.cases->column("realisation"), ks = f.cases->column("seed"),
              kg = f.cases->column("group");
    if (kb >= 0 && kr >= 0 && ks >= 0) {
      std::set<std::tuple<std::string, std::string, std::string, std::string>> seen;
      for (const auto& r : f.cases->rows) {
        auto cell = [&](int k) { return static_cast<std::size_t>(k) < r.size() ? r[k] : std::string(); };
        if (cell(kb) == "smooth") continue;
        seen.insert({kg >= 0 ? cell(kg) : "", cell(kb), cell(kr), cell(ks)});
      }
      auto& st = b.table("seeds", "Realisations of the random band sets", {"group", "band", "realisation", "seed"});
      for (const auto& [g, band, r, s] : seen)
        if (st.rows.size() < 60) st.rows.push_back({g, band, r, s});
      if (seen.empty()) st.rows.push_back({"—", "no random band set", "", ""});
    } else {
      b.missing("band/realisation/seed columns in cases.csv");
    }
  }
  b.heading("The normalised campaign", 3);
  if (!f.campaign.is_null()) {
    b.para("Numbers to 12 significant digits; campaign.json holds them exactly.");
    b.pre(rounded_numbers(f.campaign).dump(1));
  } else b.missing("the normalised campaign");
}

// ================================================================ passage report
void passage_report(Builder& b, const RunFolder& f, const DocumentOptions& o) {
  const json& s = f.summary;
  b.heading("Passage report", 1);
  b.para(str(get(f.model, "name"), f.dir.filename().string()));
  auto& t = b.table("title-block", "", {"item", "value"});
  for (const char* k : {"analysis", "speed_kmh", "bridge_length_m", "dofs", "steps", "dt_s", "duration_s", "wall_time_s"})
    if (s.contains(k)) t.rows.push_back({k, short_text(s[k])});
  t.rows.push_back({"report written", o.generated_utc + " by Viaduct " + o.report_version});
  if (s.contains("rayleigh")) t.rows.push_back({"Rayleigh damping", short_text(s["rayleigh"], 300)});
  if (s.contains("track")) t.rows.push_back({"track", short_text(s["track"], 300)});
  b.note("A single passage carries no Eurocode verdicts: run a campaign (viaduct run) for the checks.");
  for (const auto& m : f.missing) b.missing(m);
  if (!f.model.is_null()) {
    b.heading("Inputs (model.json)", 2);
    b.pre(rounded_numbers(f.model).dump(1));
  }
  b.heading("Results", 2);
  const json& sec = get(s, "sections");
  if (sec.is_array() && !sec.empty()) {
    auto& st = b.table("sections", "Deck sections (summary.json)", {"x (m)", "max |w| (mm)", "max |a| (m/s²)", "max |M| (kN·m)"});
    for (const auto& e : sec)
      st.rows.push_back({fmt(get(e, "x_m")), fmt(number_or(get(e, "max_abs_displacement_m"), NAN) * 1e3),
                         fmt(get(e, "max_abs_acceleration_ms2")),
                         fmt(number_or(get(e, "max_abs_bending_moment_Nm"), NAN) / 1e3)});
  } else {
    b.missing("sections in summary.json");
  }
  const json& veh = get(s, "vehicles");
  if (veh.is_array() && !veh.empty()) {
    auto& vt = b.table("vehicles", "Vehicles (summary.json)",
                       {"vehicle", "max |body a| (m/s²)", "max |bogie a| (m/s²)", "min contact (kN)", "max contact (kN)"});
    for (const auto& e : veh)
      vt.rows.push_back({str(get(e, "name")), fmt(get(e, "max_abs_body_acceleration_ms2")),
                         fmt(get(e, "max_abs_bogie_acceleration_ms2")), fmt(number_or(get(e, "min_contact_force_N"), NAN) / 1e3),
                         fmt(number_or(get(e, "max_contact_force_N"), NAN) / 1e3)});
  }
  if (f.history) {
    const json panels = history_panels(*f.history);
    if (!panels.empty()) b.figure("fig-history", "Time histories (history.csv).", {{"panels", panels}, {"columns", 2}});
  }
  b.heading("Appendix: reproducibility", 2);
  auto& vt = b.table("versions", "Versions", {"item", "value"});
  vt.rows.push_back({"Viaduct (report)", o.report_version});
  vt.rows.push_back({"libraries (report build)", versions_line()});
  vt.rows.push_back({"plotting", o.matplotlib.empty() ? "matplotlib not available: no figures, no PDF" : o.matplotlib});
}

std::string block_type(Block::Type t) {
  switch (t) {
    case Block::Type::heading: return "heading";
    case Block::Type::paragraph: return "paragraph";
    case Block::Type::note: return "note";
    case Block::Type::table: return "table";
    case Block::Type::figure: return "figure";
    case Block::Type::pre: return "pre";
  }
  return "paragraph";
}

}  // namespace

std::vector<std::string> Document::figure_ids() const {
  std::vector<std::string> ids;
  for (const auto& b : blocks)
    if (b.type == Block::Type::figure) ids.push_back(b.id);
  return ids;
}

Document build_document(const RunFolder& f, const DocumentOptions& o) {
  Document d;
  Builder b{d};
  if (f.kind == FolderKind::passage) {
    d.title = "Viaduct passage report: " + str(get(f.model, "name"), f.dir.filename().string());
    d.footer = d.title + " · " + run_footer(f.summary);
    passage_report(b, f, o);
  } else {
    const std::string name = str(get(f.summary, "campaign"), str(get(f.campaign, "name"), f.dir.filename().string()));
    d.title = "Viaduct Eurocode report: " + name;
    d.footer =
        "Viaduct report · " + name + " · hash " + str(get(f.summary, "campaign_hash"), "?") + " · " + run_footer(f.summary);
    // Issue 19: the counts link to their list (a page reference in the PDF, an anchor in the HTML).
    const json& p = get(f.summary, "provenance");
    const double listed =
        number_or(get(p, "n_warnings"), 0) + number_or(get(p, "n_failed"), 0) + number_or(get(p, "n_diverged"), 0);
    if (listed > 0) {
      d.footer += " (listed in §3.4 Numerical guards)";
      d.footer_anchor = "numerical-guards";
    }
    campaign_title(b, f, o);
    for (const auto& m : f.missing) b.missing(m);
    campaign_inputs(b, f);
    campaign_screening(b, f);
    campaign_results(b, f);
    verdict_table(b, f);
    uncertainty_chapter(b, f);
    appendix(b, f, o);
  }
  return d;
}

json to_json(const Document& d) {
  json j = {{"title", d.title}, {"footer", d.footer}, {"blocks", json::array()}};
  for (const auto& b : d.blocks) {
    json e = {{"type", block_type(b.type)}};
    switch (b.type) {
      case Block::Type::heading:
        e["text"] = b.text;
        e["level"] = b.level;
        e["page_break"] = b.page_break;
        break;
      case Block::Type::paragraph:
      case Block::Type::note:
      case Block::Type::pre: e["text"] = b.text; break;
      case Block::Type::table:
        e["id"] = b.id;
        e["caption"] = b.caption;
        e["header"] = b.header;
        e["rows"] = b.rows;
        e["status"] = b.status;
        if (!b.widths.empty()) e["widths"] = b.widths;
        break;
      case Block::Type::figure:
        e["id"] = b.id;
        e["caption"] = b.caption;
        e["spec"] = b.spec;
        break;
    }
    j["blocks"].push_back(e);
  }
  return j;
}

}  // namespace viaduct::reports
