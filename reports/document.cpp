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
#include "reports/format.hpp"

namespace viaduct::reports {
namespace {

using json = nlohmann::json;

// ---- block builders ----
struct Builder {
  Document& d;
  void heading(const std::string& t, int level = 2, bool page_break = false, const std::string& id = "") {
    Block b;
    b.type = Block::Type::heading;
    b.text = t;
    b.id = id;
    b.level = level;
    b.page_break = page_break;
    d.blocks.push_back(std::move(b));
  }
  void para(const std::string& t) {
    Block b;
    b.type = Block::Type::paragraph;
    b.text = t;
    d.blocks.push_back(std::move(b));
  }
  // Something the reader would expect and the folder does not hold: said in place, and listed.
  void missing(const std::string& t) {
    Block b;
    b.type = Block::Type::note;
    b.text = "Not available: " + t;
    d.blocks.push_back(std::move(b));
    d.missing.push_back(t);
  }
  void note(const std::string& t) {
    Block b;
    b.type = Block::Type::note;
    b.text = t;
    d.blocks.push_back(std::move(b));
  }
  Block& table(const std::string& id, const std::string& caption, std::vector<std::string> header) {
    Block b;
    b.type = Block::Type::table;
    b.id = id;
    b.caption = caption;
    b.header = std::move(header);
    d.blocks.push_back(std::move(b));
    return d.blocks.back();
  }
  void figure(const std::string& id, const std::string& caption, json spec) {
    Block b;
    b.type = Block::Type::figure;
    b.id = id;
    b.caption = caption;
    b.spec = std::move(spec);
    d.blocks.push_back(std::move(b));
  }
  void pre(const std::string& t) {
    Block b;
    b.type = Block::Type::pre;
    b.text = t;
    d.blocks.push_back(std::move(b));
  }
};

std::string str(const json& j, const std::string& fallback = "—") {
  if (j.is_string()) return j.get<std::string>();
  if (j.is_null()) return fallback;
  return fmt(j);
}

// Shade k of n, light to dark blue: one curve per train without a legend entry per train.
std::string shade(std::size_t k, std::size_t n) {
  const double f = n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 1.0;
  auto mix = [&](int a, int b) { return static_cast<int>(std::lround(a + f * (b - a))); };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", mix(0x9e, 0x08), mix(0xca, 0x30), mix(0xe1, 0x6b));
  return buf;
}

// "x=18" → "x = 18 m" (a metric's location in a title).
std::string section_words(const std::string& location) {
  if (location.rfind("x=", 0) == 0) return "x = " + location.substr(2) + " m";
  return location;
}

// A vehicle role's colour, a shade per band set (passenger blues, power cars oranges, …).
std::string role_colour(const std::string& label, std::size_t band_index) {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> palette = {
      {"passenger", {"#1f4e99", "#4a90d9", "#9cc3eb"}},
      {"power_car", {"#c25b00", "#ff9632", "#ffc48a"}},
      {"locomotive", {"#1e7b1e", "#4fbf4f", "#a3dea3"}},
      {"freight", {"#555555", "#8c8c8c", "#c0c0c0"}}};
  for (const auto& [role, shades] : palette)
    if (label.rfind(role, 0) == 0) return shades[band_index % shades.size()];
  return std::vector<std::string>{"#7b3f9e", "#b07cd0", "#dcc3ea"}[band_index % 3];
}

// "0.1.0 (git 1a2b3c4d5e6f)" from summary.json's provenance (issue 19).
std::string run_identity(const json& summary) {
  const json& p = summary.is_object() && summary.contains("provenance") ? summary["provenance"] : json();
  if (!p.is_object() || !p.contains("version") || !p["version"].is_string())
    return "not recorded in summary.json (a run before provenance was recorded)";
  std::string id = p["version"].get<std::string>();
  if (p.contains("git_revision") && p["git_revision"].is_string()) {
    const std::string rev = p["git_revision"].get<std::string>();
    const bool dirty = rev.size() > 6 && rev.compare(rev.size() - 6, 6, "-dirty") == 0;
    id += " (git " + (rev.size() >= 40 ? rev.substr(0, 12) + (dirty ? "-dirty" : "") : rev) + ")";
  }
  return id;
}

// The run's identity on every page: version and revision, date, host, warnings and failed cases.
std::string run_footer(const json& summary) {
  const json& p = summary.is_object() && summary.contains("provenance") ? summary["provenance"] : json();
  if (!p.is_object()) return "provenance not recorded";
  auto count = [&](const char* k) {
    return p.contains(k) && p[k].is_number() ? std::to_string(p[k].get<long long>()) : std::string("?");
  };
  std::string f = "Viaduct " + run_identity(summary) + " · run " +
                  (p.contains("date_utc") && p["date_utc"].is_string() ? p["date_utc"].get<std::string>() : "?") + " on " +
                  (p.contains("host") && p["host"].is_string() ? p["host"].get<std::string>() : "?");
  if (p.contains("n_warnings"))
    f += " · " + count("n_warnings") + (count("n_warnings") == "1" ? " warning, " : " warnings, ") + count("n_failed") +
         " failed, " + count("n_diverged") + " diverged cases";
  return f;
}

// "a_filtered_ms2@x=18" -> ("a_filtered_ms2", "x=18")
std::pair<std::string, std::string> split_metric(const std::string& m) {
  const auto at = m.find('@');
  if (at == std::string::npos) return {m, ""};
  return {m.substr(0, at), m.substr(at + 1)};
}

std::string status_word(const std::string& s) {
  if (s == "pass") return "PASS";
  if (s == "fail") return "FAIL";
  if (s == "not_checkable_in_planar_model") return "not checkable (planar model)";
  if (s == "incomplete") return "INCOMPLETE (cases failed or diverged)";
  if (s == "info") return "INFO";
  if (s == "not_checked") return "NOT CHECKED";  // no pass/fail: the paragraph above the table says so
  return s.empty() ? "—" : s;
}
std::string status_class(const std::string& s) {
  if (s == "pass") return "pass";
  if (s == "fail" || s == "incomplete") return "fail";
  return "na";
}

std::string governing_text(const json& g) {
  if (!g.is_object()) return "—";
  std::string s = str(get(g, "train"), "?");
  // A static check (LM71) records speed 0: no speed then.
  if (get(g, "speed_kmh").is_number() && get(g, "speed_kmh").get<double>() > 0)
    s += " @ " + fmt_sig(get(g, "speed_kmh").get<double>(), 5) + " km/h";
  else if (get(g, "speed_kmh").is_number()) s += " (static)";
  if (get(g, "x_m").is_number()) s += ", x = " + fmt(get(g, "x_m")) + " m";
  if (get(g, "vehicle").is_number())
    s += ", vehicle " + fmt(get(g, "vehicle")) +
         (get(g, "vehicle_role").is_string() ? " (" + get(g, "vehicle_role").get<std::string>() + ")" : "");
  if (get(g, "variant").is_string()) s += ", variant " + get(g, "variant").get<std::string>();
  if (get(g, "contact_loss_cases").is_number() && get(g, "contact_loss_cases").get<double>() > 0)
    s += "; CONTACT LOSS in " + fmt(get(g, "contact_loss_cases")) + " realisation(s)";
  return s;
}

// A cell's value of a metric (the checked statistic, or mean / std …).
std::optional<double> cell_value(const json& cell, const std::string& metric, const std::string& field) {
  const json& v = get(get(get(cell, "metrics"), metric), field);
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

// Metric names (with their @ qualifier) of a prefix present in some cell of a group.
std::vector<std::string> metrics_with_prefix(const json& cells, const std::string& group, const std::string& prefix) {
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& c : cells) {
    if (str(get(c, "group")) != group) continue;
    const json& m = get(c, "metrics");
    if (!m.is_object()) continue;
    for (auto it = m.begin(); it != m.end(); ++it)
      if (split_metric(it.key()).first == prefix && seen.insert(it.key()).second) out.push_back(it.key());
  }
  return out;
}

// One series of a per-speed quantity: for each cell of (group, train, band), ordered by speed, the max
// over `metrics` of the field (max over deck sections is how the envelope is read; nothing is averaged).
struct SpeedSeries {
  std::vector<double> speed, value, mean, lo, hi;
};
SpeedSeries speed_series(const json& cells, const std::string& group, const std::string& train, const std::string& band,
                         const std::vector<std::string>& metrics, double scale) {
  std::vector<std::tuple<double, double, double, double>> rows;  // speed, statistic, mean, std (of the max metric)
  for (const auto& c : cells) {
    if (str(get(c, "group")) != group || str(get(c, "train")) != train || str(get(c, "band")) != band) continue;
    if (!get(c, "speed_kmh").is_number()) continue;
    double best = -std::numeric_limits<double>::infinity(), mean = 0, sd = 0;
    for (const auto& m : metrics) {
      const auto s = cell_value(c, m, "statistic");
      if (s && std::abs(*s) > best) {
        best = std::abs(*s);
        mean = std::abs(cell_value(c, m, "mean").value_or(*s));
        sd = cell_value(c, m, "std").value_or(0.0);
      }
    }
    if (std::isfinite(best)) rows.emplace_back(get(c, "speed_kmh").get<double>(), best, mean, sd);
  }
  std::sort(rows.begin(), rows.end());
  SpeedSeries s;
  for (const auto& [v, st, m, sd] : rows) {
    s.speed.push_back(v);
    s.value.push_back(st * scale);
    s.mean.push_back(m * scale);
    s.lo.push_back((m - sd) * scale);
    s.hi.push_back((m + sd) * scale);
  }
  return s;
}

std::vector<std::string> string_list(const json& a) {
  std::vector<std::string> v;
  if (a.is_array())
    for (const auto& e : a)
      if (e.is_string()) v.push_back(e.get<std::string>());
  return v;
}

const json* find_verdict(const json& verdicts, const std::string& id) {
  if (!verdicts.is_array()) return nullptr;
  for (const auto& v : verdicts)
    if (str(get(v, "id")) == id) return &v;
  return nullptr;
}

// Axles of a library train by name (EN 1991-2 HSLM-A table or the real-train library), or of an inline
// spec with "axles"; empty when unknown (a multibody train described inline, say).
std::vector<Axle> train_axles(const json& spec) {
  std::vector<Axle> axles;
  if (spec.is_string()) {
    const std::string name = spec.get<std::string>();
    if (auto t = eurocode::find_train(name)) return t->axles;
    if (name.rfind("HSLM-A", 0) == 0) {
      try {
        return eurocode::hslm_a_axles(std::stoi(name.substr(6)));
      } catch (const std::exception&) {
      }
    }
    return axles;
  }
  const json& a = get(spec, "axles");
  if (a.is_array())
    for (const auto& e : a)
      if (get(e, "offset_m").is_number() && get(e, "load_N").is_number())
        axles.push_back({get(e, "offset_m").get<double>(), get(e, "load_N").get<double>()});
  if (axles.empty() && get(spec, "train").is_string()) return train_axles(get(spec, "train"));
  return axles;
}
std::string train_label(const json& spec) {
  if (spec.is_string()) return spec.get<std::string>();
  if (get(spec, "name").is_string()) return get(spec, "name").get<std::string>();
  return "inline train";
}

json limit_line(double y, const std::string& label) { return {{"y", y}, {"label", label}}; }

std::string versions_line() {
  std::string s = "Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                  std::to_string(EIGEN_MINOR_VERSION);
  s += ", nlohmann_json " + std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
       "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  s += std::string(", SQLite ") + sqlite3_libversion();
#ifdef __VERSION__
  s += std::string(", compiler ") + __VERSION__;
#endif
  return s;
}

// ================================================================ campaign report
void campaign_title(Builder& b, const RunFolder& f, const DocumentOptions& o) {
  const json& s = f.summary;
  const json& c = f.campaign;
  b.heading("Eurocode dynamic compliance report", 1);
  const std::string name = str(get(s, "campaign"), str(get(c, "name"), f.dir.filename().string()));
  b.para(name);
  auto& t = b.table("title-block", "", {"item", "value"});
  t.rows.push_back({"campaign", name});
  if (get(c, "description").is_string()) t.rows.push_back({"description", get(c, "description").get<std::string>()});
  const json& br = get(c, "bridge");
  if (br.is_object()) {
    std::string spans = short_text(get(br, "spans_m"));
    t.rows.push_back({"bridge", "spans " + spans + " m, EI " + short_text(get(br, "EI_Nm2")) + " N·m², mass " +
                                    short_text(get(br, "mass_kg_per_m")) + " kg/m, ζ " + fmt(get(br, "damping_ratio"))});
  }
  const json& prov = get(s, "provenance");
  const std::string date = str(get(prov, "date_utc"), "");
  t.rows.push_back(
      {"date of the run", date.empty() ? "not recorded in summary.json (a run before provenance was recorded)" : date});
  t.rows.push_back({"report written", o.generated_utc});
  t.rows.push_back({"Viaduct version", "run: " + run_identity(s) + "; report: " + o.report_version});
  if (prov.is_object()) {
    t.rows.push_back({"build", str(get(prov, "build"))});
    const double threads = number_or(get(prov, "threads"), NAN), ranks = number_or(get(prov, "ranks"), NAN);
    std::string where = str(get(prov, "host")) + ", " + fmt_sig(threads, 6) + " thread" + (threads == 1 ? "" : "s");
    if (ranks > 1) where += " × " + fmt_sig(ranks, 6) + " MPI ranks";
    if (get(prov, "shards").is_number()) where += ", merged from " + fmt_sig(number_or(get(prov, "shards"), NAN), 6) + " shards";
    t.rows.push_back({"host", where});
  }
  std::string hash = str(get(s, "campaign_hash"), "not recorded in summary.json");
  if (f.store_meta.count("campaign_hash") && f.store_meta.at("campaign_hash") != hash)
    hash += " (results.sqlite says " + f.store_meta.at("campaign_hash") + ": the folder holds mixed outputs)";
  t.rows.push_back({"campaign hash", hash});
  std::string cmd = str(get(s, "command"), "");
  if (cmd.empty()) cmd = o.command;
  t.rows.push_back({"command", cmd.empty() ? "not recorded; equivalent: viaduct run " +
                                                 (f.campaign_source == "campaign.json" ? (f.dir / "campaign.json").string()
                                                                                       : std::string("CAMPAIGN.json")) +
                                                 " -o " + f.dir.string()
                                           : cmd});
  const bool complete = get(s, "complete").is_boolean() && get(s, "complete").get<bool>();
  std::string cases = fmt_sig(number_or(get(s, "n_finished"), NAN), 6) + " of " + fmt_sig(number_or(get(s, "n_cases"), NAN), 6) +
                      " finished, " + fmt_sig(number_or(get(s, "n_failed"), NAN), 6) + " failed";
  t.rows.push_back({"cases", cases});
  std::string overall;
  std::string st;
  if (!complete) {
    overall = "INCOMPLETE: not every case finished, no verdicts (continue with viaduct run --resume)";
    st = "warn";
  } else if (get(s, "passed").is_boolean()) {
    const bool passed = get(s, "passed").get<bool>();
    overall =
        passed ? "PASS: every check that a planar model can make passes" : "FAIL: at least one check fails or a case failed";
    st = passed ? "pass" : "fail";
    // A pass with warnings says so on the title page (issue 19); the list is in the numerical guards.
    const std::size_t n_warnings = get(s, "warnings").is_array() ? get(s, "warnings").size() : 0;
    if (n_warnings > 0)
      overall += " — with " + std::to_string(n_warnings) + " warning" + (n_warnings == 1 ? "" : "s") +
                 " (listed under numerical guards)";
  } else {
    overall = "not recorded in summary.json";
  }
  t.rows.push_back({"overall result", overall});
  t.status.assign(t.rows.size(), "");
  t.status.back() = st;
  // The verdicts at a glance (the full table, with limits, governing cases and clauses, is section 4).
  const json& verdicts = get(s, "verdicts");
  if (verdicts.is_array() && !verdicts.empty()) {
    auto& g = b.table("glance", "The checks at a glance (summary.json verdicts; details in section 4)",
                      {"check", "value", "limit", "utilisation", "result"});
    for (const auto& v : verdicts) {
      const std::string vs = str(get(v, "status"), "");
      g.rows.push_back(
          {str(get(v, "id")), fmt(get(v, "value")) + " " + pretty_unit(str(get(v, "unit"), "")), fmt(get(v, "limit")),
           get(v, "utilisation").is_number() ? fmt_percent(get(v, "utilisation").get<double>()) : "—", status_word(vs)});
      g.status.push_back(status_class(vs));
    }
    // The check column holds the longest id on one line ("hslm@upper_mass/dynamic_factor_eq_6_15_displacement").
    double longest = 30;
    for (const auto& row : g.rows) longest = std::max(longest, static_cast<double>(row[0].size()));
    g.widths = {longest, 16, 12, 12, 14};
  }
}

// The damping used and why (issue 19): the campaign's ζ is applied as given; beside it the lower bounds
// of EN 1991-2 Table 6.6 for each bridge type at the longest span, and Eq. (6.13)'s Δζ (moving forces,
// L < 30 m), so that a checker sees whether ζ is within the code's values.
std::string damping_text(const json& br) {
  std::string dz = "the campaign applies damping_ratio as given (" + fmt_percent(number_or(get(br, "damping_ratio"), NAN)) + ")";
  if (!br.is_object() || !get(br, "spans_m").is_array() || get(br, "spans_m").empty()) return dz;
  double longest = 0;
  for (const auto& x : get(br, "spans_m")) longest = std::max(longest, number_or(x, 0));
  if (!(longest > 0)) return dz;
  using eurocode::BridgeType;
  dz += "; EN 1991-2 Table 6.6 lower bounds at L = " + fmt(longest) + " m: steel or composite " +
        fmt_percent(eurocode::table_6_6_damping_ratio(BridgeType::steel_or_composite, longest)) + ", prestressed concrete " +
        fmt_percent(eurocode::table_6_6_damping_ratio(BridgeType::prestressed_concrete, longest)) +
        ", filler beam or reinforced concrete " +
        fmt_percent(eurocode::table_6_6_damping_ratio(BridgeType::filler_beam_or_reinforced_concrete, longest)) +
        "; Eq. (6.13) Δζ = " + fmt_percent(eurocode::additional_damping_ratio(longest)) +
        (longest >= 30 ? " (L ≥ 30 m)"
                       : " for moving-force groups (L < 30 m; not with interaction, where the vehicles' suspension "
                         "provides it) — add it to damping_ratio where it applies");
  return dz;
}

// 1.1: the normalised bridge, its frequencies and cut-off, the damping, the mass and stiffness bounds.
void bridge_inputs(Builder& b, const RunFolder& f) {
  b.heading("1.1 Bridge", 3);
  const json& br = get(f.campaign, "bridge");
  auto& bt = b.table("bridge", "", {"key", "value"});
  if (br.is_object())
    for (auto it = br.begin(); it != br.end(); ++it) bt.rows.push_back({it.key(), short_text(it.value())});
  const json& sb = get(f.summary, "bridge");
  if (sb.is_object()) {
    bt.rows.push_back({"n0 (first bending frequency, deck + track mass)", fmt(get(sb, "n0_hz")) + " Hz"});
    if (get(sb, "bare_deck_n0_hz").is_number())
      bt.rows.push_back({"n0 of the bare deck (for the record)", fmt(get(sb, "bare_deck_n0_hz")) + " Hz"});
    if (get(sb, "track_mass_on_deck_kg_per_m").is_number())
      bt.rows.push_back(
          {"track mass on the deck (rails, sleepers, ballast)", fmt(get(sb, "track_mass_on_deck_kg_per_m")) + " kg/m"});
    bt.rows.push_back({"n3", fmt(get(sb, "n3_hz")) + " Hz"});
    bt.rows.push_back({"deck-acceleration cut-off", fmt(get(sb, "acceleration_cutoff_hz")) + " Hz"});
  }
  bt.rows.push_back({"damping used (ζ, Table 6.6, Δζ)", damping_text(br)});
  // Mass and stiffness bounds (EN 1991-2 6.4.6.3): every group also ran on each variant.
  const json& bounds = get(f.summary, "bounds");
  if (bounds.is_array() && !bounds.empty()) {
    auto& vt = b.table("bounds", "Bridge variants (summary.json bounds): every train group ran on each, as <group>@<variant>",
                       {"variant", "deck mass ×", "ballast mass ×", "EI ×", "n0", "cut-off", "source"});
    vt.widths = {14, 9, 10, 7, 9, 9, 42};
    for (const auto& v : bounds)
      vt.rows.push_back({str(get(v, "name")), fmt(get(v, "mass_factor")), fmt(get(v, "ballast_mass_factor")),
                         fmt(get(v, "EI_factor")), fmt(get(v, "n0_hz")) + " Hz", fmt(get(v, "acceleration_cutoff_hz")) + " Hz",
                         str(get(v, "source"), "")});
  }
}

// 1.2: the normalised track, or the bare bridge.
void track_inputs(Builder& b, const json& c) {
  b.heading("1.2 Track", 3);
  const json& tr = get(c, "track");
  if (tr.is_object()) {
    auto& tt = b.table("track", "", {"key", "value"});
    for (auto it = tr.begin(); it != tr.end(); ++it) tt.rows.push_back({it.key(), short_text(it.value())});
  } else {
    b.para("No track: the loads act on the deck (bare bridge).");
  }
}

// The axle-load table of every group's trains, and the axle diagrams of the first and last train of
// each group (at most four).
void axle_loads(Builder& b, const json& groups) {
  auto& at = b.table("axles", "Axle loads of the trains (from the train library, eurocode/trains.hpp)",
                     {"train", "axles", "length (m)", "total load (kN)", "max axle load (kN)"});
  json axle_panels = json::array();
  std::set<std::string> drawn;
  if (groups.is_array()) {
    for (const auto& g : groups) {
      const json& ts = get(g, "trains");
      if (!ts.is_array()) continue;
      for (std::size_t k = 0; k < ts.size(); ++k) {
        const std::vector<Axle> ax = train_axles(ts[k]);
        const std::string label = train_label(ts[k]);
        if (ax.empty()) {
          at.rows.push_back({label, "multibody / not in the library", "—", "—", "—"});
          continue;
        }
        double total = 0, pmax = 0;
        for (const auto& a : ax) {
          total += a.load_N;
          pmax = std::max(pmax, a.load_N);
        }
        at.rows.push_back(
            {label, std::to_string(ax.size()), fmt(eurocode::train_length_m(ax)), fmt(total / 1e3), fmt(pmax / 1e3)});
        // Axle diagrams: the first and the last train of each group (HSLM-A1 and A10, say).
        if ((k == 0 || k + 1 == ts.size()) && drawn.insert(label).second && axle_panels.size() < 4) {
          json x = json::array(), y = json::array();
          for (const auto& a : ax) {
            x.push_back(a.offset_m);
            y.push_back(a.load_N / 1e3);
          }
          axle_panels.push_back({{"title", label},
                                 {"xlabel", "distance behind the leading axle (m)"},
                                 {"ylabel", "axle load (kN)"},
                                 {"legend", false},
                                 {"ymin_zero", true},
                                 {"series", json::array({{{"style", "stem"}, {"x", x}, {"y", y}}})}});
        }
      }
    }
  }
  if (!axle_panels.empty())
    b.figure("fig-axles", "Axle diagrams (first and last train of each group).",
             {{"panels", axle_panels}, {"columns", axle_panels.size() > 1 ? 2 : 1}});
}

// 1.3: the train groups with their resolved speeds, the axle loads.
void train_inputs(Builder& b, const RunFolder& f) {
  b.heading("1.3 Trains and speeds", 3);
  const json& sgroups = get(f.summary, "groups");
  auto& gt = b.table("groups", "Train groups (speeds as resolved in summary.json)",
                     {"group", "solver", "trains", "speeds", "irregularity sets"});
  gt.widths = {10, 12, 38, 22, 14};
  if (sgroups.is_array()) {
    for (const auto& g : sgroups) {
      const json& sp = get(g, "speeds_kmh");
      std::string speeds = "—";
      if (sp.is_array() && !sp.empty())
        speeds = std::to_string(sp.size()) + " speeds, " + fmt_sig(number_or(sp.front(), NAN), 5) + " … " +
                 fmt_sig(number_or(sp.back(), NAN), 5) + " km/h";
      gt.rows.push_back({str(get(g, "name")), str(get(g, "solver")), short_text(get(g, "trains"), 200), speeds,
                         short_text(get(g, "band_sets"))});
    }
  } else {
    b.missing("summary.json groups (resolved speeds)");
  }
  axle_loads(b, get(f.campaign, "trains"));
}

// 1.4 and 1.5: the irregularity section; the solvers, outputs, checks, modal bases and meshes.
void irregularity_and_solver_inputs(Builder& b, const RunFolder& f) {
  const json& c = f.campaign;
  const json& br = get(c, "bridge");
  const json& tr = get(c, "track");
  const json& sgroups = get(f.summary, "groups");
  b.heading("1.4 Track irregularities", 3);
  const json& irr = get(c, "irregularities");
  if (irr.is_object()) {
    auto& it =
        b.table("irregularities", "Random vertical rail profile (psd/, docs/psd.md); interaction groups only", {"key", "value"});
    for (auto e = irr.begin(); e != irr.end(); ++e)
      it.rows.push_back({e.key(), e.value().is_array() && e.value().empty() ? "none" : short_text(e.value())});
  } else {
    b.missing("the irregularity section of the campaign");
  }
  // Solver
  b.heading("1.5 Solver and outputs", 3);
  auto& st = b.table("solver", "", {"section", "value"});
  for (const char* k : {"solver", "interaction_solver", "outputs", "checks", "max_cases"}) {
    if (!c.contains(k)) continue;
    if (c[k].is_object())
      for (auto e = c[k].begin(); e != c[k].end(); ++e)
        st.rows.push_back({std::string(k) + "." + e.key(), short_text(e.value(), 400)});
    else st.rows.push_back({k, short_text(c[k], 400)});
  }
  if (sgroups.is_array())
    for (const auto& g : sgroups)
      if (get(g, "modal_frequencies_hz").is_array()) {
        std::string fs;
        for (const auto& x : get(g, "modal_frequencies_hz")) fs += (fs.empty() ? "" : ", ") + fmt(x);
        st.rows.push_back({"modal basis of " + str(get(g, "name")), fs + " Hz"});
      }
  if (br.is_object()) st.rows.push_back({"bridge mesh", "element_m " + fmt(get(br, "element_m"))});
  if (tr.is_object()) st.rows.push_back({"rail mesh", "rail_element_m " + fmt(get(tr, "rail_element_m"))});
}

void campaign_inputs(Builder& b, const RunFolder& f) {
  const json& c = f.campaign;
  b.heading("1 Inputs", 2, true);
  if (c.is_null()) {
    b.missing("the normalised campaign (campaign.json): the inputs cannot be listed");
    return;
  }
  b.para("As normalised by the campaign parser (every default filled in; source: " + f.campaign_source +
         "). Units are in the key names (docs/campaign.md).");
  bridge_inputs(b, f);
  track_inputs(b, c);
  train_inputs(b, f);
  irregularity_and_solver_inputs(b, f);
}

void campaign_screening(Builder& b, const RunFolder& f) {
  b.heading("2 Screening: is a dynamic analysis required?", 2, true);
  // summarise placed n0 on Figure 6.10 and answered Figure 6.9 (summary.json screening); the report reads it.
  const json& sc = get(f.summary, "screening");
  const json& fig = get(sc, "figure_6_10");
  const double n0 = number_or(get(fig, "n0_hz"), NAN), span = number_or(get(fig, "span_m"), NAN);
  if (!std::isfinite(n0) || !(span > 0)) {
    b.missing("summary.json screening.figure_6_10 (n0 and span; a summary of an older viaduct has none): no screening");
    return;
  }
  json lo_x = json::array(), lo_y = json::array(), up_y = json::array();
  for (double L = 4; L <= 100.0001; L *= 1.05) {
    const auto lim = eurocode::figure_6_10_limits(L);
    lo_x.push_back(L);
    lo_y.push_back(lim.lower_hz);
    up_y.push_back(lim.upper_hz);
  }
  json panel = {
      {"title", "EN 1991-2 Figure 6.10: limits of the first bending frequency"},
      {"xlabel", "span L (m)"},
      {"ylabel", "n0 (Hz)"},
      {"xscale", "log"},
      {"yscale", "log"},
      // Labelled ticks on the log axes (issue 19: only 10¹ and 10² were labelled).
      {"xticks", {4, 5, 7, 10, 15, 20, 30, 40, 60, 100}},
      {"yticks", {1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50, 100, 150}},
      {"series",
       json::array(
           {{{"style", "line"}, {"x", lo_x}, {"y", up_y}, {"label", "upper limit 94.76 L^-0.748"}, {"color", "#1f77b4"}},
            {{"style", "dashed"}, {"x", lo_x}, {"y", lo_y}, {"label", "lower limit 80/L, 23.58 L^-0.592"}, {"color", "#2ca02c"}},
            {{"style", "point"},
             {"x", {span}},
             {"y", {n0}},
             {"label", "this bridge"},
             {"texts", {"n0 = " + fmt(n0) + " Hz, L = " + fmt(span) + " m"}}}})}};
  b.figure("fig-screening",
           "The bridge's n0 (summary.json) on the frequency limits of EN 1991-2 Figure 6.10 (confirmed against published "
           "sources: fact sheet [Vs]).",
           {{"panels", json::array({panel})}, {"height_in", 3.6}});
  auto& t = b.table("screening", "", {"item", "value"});
  t.rows.push_back({"span L, n0", fmt(span) + " m, " + fmt(n0) + " Hz"});
  t.rows.push_back({"Figure 6.10 limits at L", fmt(get(fig, "lower_limit_hz")) + " … " + fmt(get(fig, "upper_limit_hz")) +
                                                   " Hz (" + str(get(fig, "position")) + ")"});
  if (const json& r = get(sc, "figure_6_9"); r.is_object()) {
    t.rows.push_back({"maximum line speed V", fmt(get(sc, "line_speed_kmh")) + " km/h"});
    if (r.contains("error")) {
      t.rows.push_back({"dynamic analysis", "screening failed: " + str(get(r, "error"))});
    } else {
      std::string path;
      for (const auto& p : get(r, "path")) path += (path.empty() ? "" : " → ") + str(p);
      t.rows.push_back({"dynamic analysis", str(get(r, "decision")) + ": " + str(get(r, "reason"))});
      t.rows.push_back({"Figure 6.9 path", path});
      t.rows.push_back({"clause", str(get(r, "clause"))});
    }
  } else {
    b.missing("checks.line_speed_kmh: the Figure 6.9 screening needs the maximum line speed");
  }
  // Resonant speeds v = n0·D/i for the HSLM-A coach lengths, up to the largest speed of the campaign.
  double vmax = 0, vmin = std::numeric_limits<double>::infinity();
  for (const auto& g : get(f.summary, "groups"))
    for (const auto& v : get(g, "speeds_kmh")) {
      vmax = std::max(vmax, number_or(v, 0));
      vmin = std::min(vmin, number_or(v, vmin));
    }
  if (!std::isfinite(vmin)) vmin = 0;
  auto& rt = b.table("resonances",
                     "Predicted resonant speeds v = n0·D/i (EN 1991-2 6.4.6.3 [M]) of the HSLM-A coach lengths D, up to the "
                     "campaign's speeds (" +
                         fmt(vmin) + " … " + fmt(vmax) + " km/h, from 90 % of the lowest)",
                     {"train", "D (m)", "i", "v (km/h)"});
  for (const auto& p : eurocode::hslm_a_table())
    for (int i = 1; i <= 4; ++i) {
      const double v = n0 * p.coach_length_m / i * 3.6;
      if (v <= vmax * 1.0001 && v >= vmin * 0.9) rt.rows.push_back({p.name, fmt(p.coach_length_m), std::to_string(i), fmt(v)});
    }
  if (rt.rows.empty()) rt.rows.push_back({"none in range", "", "", ""});
}

// One panel per deck section of group g for the metrics starting with `prefix` (issue 19: the plots took
// the maximum over sections). With many trains (the ten HSLM-A) each has its own curve in a shade from
// light to dark, labelled at both ends, so the legend stays short: first and last train, envelope,
// governing case, limit. `acceleration`: the governing case's point and the limit line (NaN: none).
json deck_panels(const json& s, const json& g, const std::string& prefix, double scale, const std::string& ylabel,
                 bool acceleration, double acc_limit) {
  const json& cells = get(s, "cells");
  const json& gov = get(get(s, "governing"), "overall");
  const std::string gname = str(get(g, "name"));
  const auto trains = string_list(get(g, "trains"));
  const auto bands = string_list(get(g, "band_sets"));
  const bool many = trains.size() > 2;
  json out = json::array();
  for (const std::string& metric : metrics_with_prefix(cells, gname, prefix)) {
    json series = json::array();
    std::map<double, double> envelope;
    std::size_t k = 0, n = trains.size() * bands.size();
    for (const auto& t : trains)
      for (const auto& band : bands) {
        const bool ends = k == 0 || k + 1 == n;
        const std::string label =
            t + (bands.size() > 1 ? " / " + band : "") + (many ? (k == 0 ? " (lightest)" : " (darkest)") : "");
        const SpeedSeries sr = speed_series(cells, gname, t, band, {metric}, scale);
        if (!sr.speed.empty()) {
          json e = {{"style", many ? "thin" : "marker"}, {"x", sr.speed}, {"y", sr.value}};
          if (!many || ends) e["label"] = label;
          if (many) e["color"] = shade(k, n);
          series.push_back(e);
        }
        for (std::size_t q = 0; q < sr.speed.size(); ++q) envelope[sr.speed[q]] = std::max(envelope[sr.speed[q]], sr.value[q]);
        ++k;
      }
    if (many && !envelope.empty()) {
      json x = json::array(), y = json::array();
      for (const auto& [v, a] : envelope) {
        x.push_back(v);
        y.push_back(a);
      }
      series.push_back({{"style", "thick"}, {"x", x}, {"y", y}, {"label", "envelope of " + gname}});
    }
    json hl = json::array();
    if (acceleration) {
      if (str(get(gov, "group")) == gname && str(get(gov, "metric")) == metric && get(gov, "speed_kmh").is_number())
        series.push_back(
            {{"style", "point"},
             {"x", {get(gov, "speed_kmh")}},
             {"y", {get(gov, "statistic")}},
             {"label", "governing case"},
             {"texts", {str(get(gov, "train")) + " @ " + fmt_sig(get(gov, "speed_kmh").get<double>(), 5) + " km/h"}}});
      if (std::isfinite(acc_limit)) hl.push_back(limit_line(acc_limit, "limit " + fmt(acc_limit) + " m/s² (EN 1990 A2.4.4.2.1)"));
    }
    if (series.empty()) continue;
    out.push_back({{"title", gname + " (" + str(get(g, "solver")) + "), " + section_words(split_metric(metric).second)},
                   {"xlabel", "speed (km/h)"},
                   {"ylabel", ylabel},
                   {"series", series},
                   {"hlines", hl},
                   {"ymin_zero", true},
                   {"legend_loc", "upper left"}});
  }
  return out;
}

// 3.1 and 3.2: peak deck acceleration and displacement against speed, per group and section.
void deck_figures(Builder& b, const json& s) {
  double acc_limit = NAN;
  if (const json* v = find_verdict(get(s, "verdicts"), "deck_acceleration")) acc_limit = number_or(get(*v, "limit"), NAN);
  json acc_panels = json::array(), disp_panels = json::array();
  for (const auto& g : get(s, "groups")) {
    for (auto& p : deck_panels(s, g, "a_filtered_ms2", 1.0, "peak deck acceleration (m/s²)", true, acc_limit))
      acc_panels.push_back(p);
    for (auto& p : deck_panels(s, g, "w_m", 1e3, "peak deck displacement (mm)", false, NAN)) disp_panels.push_back(p);
  }
  b.heading("3.1 Deck acceleration", 3);
  if (!acc_panels.empty())
    b.figure("fig-acceleration",
             "Peak vertical deck acceleration (filtered at the EN cut-off) against speed, per group and deck section: "
             "each train and the envelope, with the limit" +
                 std::string(std::isfinite(acc_limit) ? "" : " (no deck_acceleration verdict in summary.json: no limit line)") +
                 ".",
             {{"panels", acc_panels}, {"columns", acc_panels.size() > 2 ? 2 : 1}});
  else b.missing("deck accelerations (a_filtered_ms2) in summary.json cells");
  if (!std::isfinite(acc_limit)) b.missing("the deck-acceleration limit (verdict deck_acceleration in summary.json)");
  b.heading("3.2 Displacement and dynamic factor", 3);
  if (!disp_panels.empty())
    b.figure("fig-displacement", "Peak vertical deck displacement against speed, per group and deck section.",
             {{"panels", disp_panels}, {"columns", disp_panels.size() > 2 ? 2 : 1}});
  else b.missing("deck displacements (w_m) in summary.json cells");
}

// φ'dyn = max|w_dyn|/w_stat − 1 against speed (EN 1991-2 6.4.6.5(3)), per group and section, from
// summary.json dynamic_factors (modal: the envelope's peaks over the beam's static peak; FE groups: the
// cells' statistic over the train crept statically over the FE model).
void dynamic_factor_figure(Builder& b, const json& s) {
  json phi_panels = json::array();
  for (const auto& d : get(s, "dynamic_factors")) {
    const json& speeds = get(d, "speeds_kmh");
    const json& trains = get(d, "trains");
    if (!trains.is_array() || trains.empty()) continue;
    const std::size_t n_sections = get(trains[0], "sections").size();
    for (std::size_t k = 0; k < n_sections; ++k) {
      json series = json::array();
      const std::size_t n = trains.size();
      for (std::size_t t = 0; t < n; ++t) {
        const json& sec = get(trains[t], "sections")[k];
        json e = {{"style", n > 2 ? "thin" : "marker"}, {"x", speeds}, {"y", get(sec, "phi_dyn_w")}};
        if (n <= 2 || t == 0 || t + 1 == n)
          e["label"] = str(get(trains[t], "train")) + (n > 2 ? (t == 0 ? " (lightest)" : " (darkest)") : "");
        if (n > 2) e["color"] = shade(t, n);
        series.push_back(e);
      }
      const json& sec0 = get(trains[0], "sections")[k];
      phi_panels.push_back({{"title", str(get(d, "group")) + ", x = " + fmt(get(sec0, "x_m")) + " m (from displacement)"},
                            {"xlabel", "speed (km/h)"},
                            {"ylabel", "φ'dyn = w_dyn / w_stat − 1"},
                            {"series", series},
                            {"legend_loc", "upper left"}});
    }
  }
  if (!phi_panels.empty())
    b.figure("fig-dynamic-factor",
             "Dynamic factor φ'dyn against speed (EN 1991-2 6.4.6.5(3)): each train's peak dynamic displacement "
             "over its static peak (summary.json dynamic_factors: modal groups against the beam's static peak, FE "
             "groups against the train crept over the FE model, on the smooth rail where the group has it; the "
             "Eq. (6.15) verdicts in section 4 take the modal groups' largest).",
             {{"panels", phi_panels}, {"columns", phi_panels.size() > 2 ? 2 : 1}});
  else b.missing("the dynamic factor against speed (summary.json dynamic_factors): no group with deck sections");
}

// What one Monte Carlo panel of a group shows: the metrics starting with `prefix`, one curve per band
// set — over all of them (the largest at each speed), one per metric (one per wheel), or for the car
// bodies one per vehicle role, the largest over that role's vehicles (issue 19: a legend of 28 vehicles).
enum class BandCurves { max_over_metrics, per_metric, per_vehicle_role };

// The metric sets of one train's curves, each with its label.
std::vector<std::pair<std::string, std::vector<std::string>>> curve_sets(const std::vector<std::string>& ms, BandCurves how,
                                                                         const json& roles) {
  std::vector<std::pair<std::string, std::vector<std::string>>> sets;  // label, metrics
  if (how == BandCurves::per_vehicle_role) {
    std::map<std::string, std::vector<std::string>> by;
    for (const auto& m : ms) {
      const std::string loc = split_metric(m).second;  // "vehicle=3"
      const std::size_t eq = loc.find('=');
      const std::size_t k = eq == std::string::npos ? 0 : static_cast<std::size_t>(std::atoi(loc.c_str() + eq + 1));
      by[roles.is_array() && k < roles.size() && roles[k].is_string() ? roles[k].get<std::string>() : "vehicle"].push_back(m);
    }
    for (auto& [role, set] : by)
      sets.push_back(
          {role + (set.size() > 1 ? " (max of " + std::to_string(set.size()) + ")" : " (" + split_metric(set[0]).second + ")"),
           set});
  } else if (how == BandCurves::per_metric) {
    for (const auto& m : ms) sets.push_back({split_metric(m).second, {m}});
  } else {
    sets.push_back({"", ms});
  }
  return sets;
}

// Mean ± 1σ against speed per band set for one group and metric prefix; null if the group has none.
json band_panel(const json& cells, const json& g, const std::string& prefix, const std::string& ylabel, double scale, json hlines,
                BandCurves how) {
  const std::string gname = str(get(g, "name"));
  const auto bands = string_list(get(g, "band_sets"));
  const json& roles_of_trains = get(g, "vehicle_roles");
  json series = json::array();
  const auto trains = string_list(get(g, "trains"));
  for (std::size_t ti = 0; ti < trains.size(); ++ti) {
    const json& roles = roles_of_trains.is_array() && ti < roles_of_trains.size() ? roles_of_trains[ti] : json();
    for (const auto& [what, set] : curve_sets(metrics_with_prefix(cells, gname, prefix), how, roles))
      for (std::size_t bi = 0; bi < bands.size(); ++bi) {
        const std::string& band = bands[bi];
        const SpeedSeries sr = speed_series(cells, gname, trains[ti], band, set, scale);
        if (sr.speed.empty()) continue;
        // (appended, not "a" + b: GCC 12 warns -Wrestrict falsely on that, PR 105329)
        std::string label = band;
        if (!what.empty()) label.append(" ").append(what);
        json entry = band == "smooth" ? json{{"style", "dashed"}, {"x", sr.speed}, {"y", sr.mean}, {"label", label}}
                                      : json{{"style", "band"}, {"x", sr.speed}, {"y", sr.mean},
                                             {"lo", sr.lo},     {"hi", sr.hi},   {"label", label}};
        if (how == BandCurves::per_vehicle_role) entry["color"] = role_colour(what, bi);
        series.push_back(entry);
      }
  }
  if (series.empty()) return nullptr;
  return {{"title", gname + ": " + ylabel},
          {"xlabel", "speed (km/h)"},
          {"ylabel", ylabel},
          {"series", series},
          {"hlines", hlines},
          {"legend_loc", "best"}};
}

// The EN 1990 Table A2.9 comfort levels as limit lines: the campaign's limits (summary.json limits: a
// National Annex may change them), else EN's; the checked level (comfort_limit) in red.
json comfort_lines(const json& summary, double comfort_limit) {
  json comfort = json::array();
  const json& lims = get(summary, "limits");
  for (auto [lvl, name, key] : {std::tuple{eurocode::ComfortLevel::very_good, "very good", "comfort_very_good_ms2"},
                                {eurocode::ComfortLevel::good, "good", "comfort_good_ms2"},
                                {eurocode::ComfortLevel::acceptable, "acceptable", "comfort_acceptable_ms2"}}) {
    const double lim = number_or(get(get(lims, key), "value"), eurocode::comfort_limit_ms2(lvl));
    json h = limit_line(lim, std::string("comfort ") + name + " " + fmt(lim) + " m/s²");
    h["color"] = std::isfinite(comfort_limit) && std::abs(lim - comfort_limit) < 1e-12 ? "#d62728" : "#999999";
    comfort.push_back(h);
  }
  return comfort;
}

// 3.3: mean ± 1σ against speed per band (the seed's Figures 13 and 14), one figure per group with
// random irregularities.
void monte_carlo_section(Builder& b, const RunFolder& f) {
  const json& s = f.summary;
  const json& cells = get(s, "cells");
  const json& verdicts = get(s, "verdicts");
  b.heading("3.3 Track irregularities: mean ± one standard deviation per band", 3);
  bool any_mc = false;
  double comfort_limit = NAN;
  if (const json* v = find_verdict(verdicts, "passenger_comfort")) comfort_limit = number_or(get(*v, "limit"), NAN);
  for (const auto& g : get(s, "groups")) {
    const std::string gname = str(get(g, "name"));
    const auto bands = string_list(get(g, "band_sets"));
    if (bands.size() < 2 && !(bands.size() == 1 && bands[0] != "smooth")) continue;
    any_mc = true;
    json panels = json::array();
    for (json p :
         {band_panel(cells, g, "a_filtered_ms2", "deck acceleration (m/s²)", 1.0, json::array(), BandCurves::max_over_metrics),
          band_panel(cells, g, "w_m", "deck displacement (mm)", 1e3, json::array(), BandCurves::max_over_metrics),
          band_panel(cells, g, "body_a_ms2", "car-body acceleration (m/s²)", 1.0, comfort_lines(s, comfort_limit),
                     BandCurves::per_vehicle_role),
          band_panel(cells, g, "contact_min_N", "minimum wheel–rail contact force (kN)", 1e-3, json::array(),
                     BandCurves::per_metric),
          band_panel(cells, g, "contact_max_N", "maximum wheel–rail contact force (kN)", 1e-3, json::array(),
                     BandCurves::per_metric)})
      if (!p.is_null()) panels.push_back(std::move(p));
    if (!panels.empty())
      b.figure("fig-mc-" + gname,
               "Group " + gname +
                   ": mean ± 1σ over the realisations of each band against speed "
                   "(shaded; the smooth rail dashed). Car-body accelerations against the EN 1990 Table A2.9 comfort "
                   "levels (the campaign's level in red). From summary.json cells (mean, std).",
               {{"panels", panels}, {"columns", 2}});
  }
  if (!any_mc) b.para("No group of this campaign runs random irregularities: no Monte Carlo bands.");
  if (find_verdict(verdicts, "passenger_comfort"))
    // EN 1990 A2.4.4.3.2 allows Fig. A2.3's L/δ limits as a simplified route; A2.4.4.3.3's interaction
    // analysis is the route this program takes. The figure's curves are known here only at a few
    // digitised points (fact sheet, S1), too few to draw or check a curve.
    b.para(
        "Passenger comfort is checked on the car-body acceleration b_v computed by the vehicle–bridge interaction "
        "analysis (EN 1990 A2.4.4.3.3), not through the deflection limits of Fig. A2.3 (A2.4.4.3.2), which the "
        "interaction analysis replaces; Fig. A2.3 is not drawn.");
}

// The convergence check (summary.json convergence): one row per verdict taken from a case (issue 19:
// on by default), or the older single-check form, or the campaign's opt-out.
void convergence_check(Builder& b, const RunFolder& f) {
  const json& conv = get(f.summary, "convergence");
  if (conv.is_object() && get(conv, "checks").is_array()) {
    auto& ct =
        b.table("convergence",
                "Convergence: each verdict's governing case rerun with every time step halved (dt " + fmt(get(conv, "dt_s")) +
                    " → " + fmt(get(conv, "refined_dt_s")) + " s" +
                    (get(conv, "interaction_dt_s").is_number() ? ", interaction " + fmt(get(conv, "interaction_dt_s")) + " → " +
                                                                     fmt(get(conv, "refined_interaction_dt_s")) + " s"
                                                               : std::string()) +
                    ") and bridge and rail elements halved (bridge " + fmt(get(conv, "element_m")) + " → " +
                    fmt(get(conv, "refined_element_m")) + " m); tolerance " +
                    fmt_sig(100.0 * number_or(get(conv, "tolerance"), NAN), 3) + " %",
                {"check", "case", "metric", "value", "refined", "change", "result"});
    for (const auto& c : get(conv, "checks")) {
      const bool ok = str(get(c, "status")) == "ok";
      const bool converged = get(c, "converged").is_boolean() && get(c, "converged").get<bool>();
      ct.rows.push_back({str(get(c, "check")), str(get(c, "case")), str(get(c, "metric")),
                         ok ? fmt_sig(number_or(get(c, "value"), NAN), 6) : "—",
                         ok ? fmt_sig(number_or(get(c, "refined_value"), NAN), 6) : "—",
                         ok ? fmt_sig(100.0 * number_or(get(c, "relative_change"), NAN), 3) + " %"
                            : str(get(c, "status")) + ": " + str(get(c, "message")),
                         converged ? "converged" : "NOT converged"});
      ct.status.push_back(converged ? "pass" : "warn");
    }
  } else if (conv.is_object()) {
    if (get(conv, "status").is_string() && str(get(conv, "status")) == "ok")
      b.para("Convergence check: the governing case " + str(get(conv, "case")) +
             " rerun with dt/2 and "
             "elements halved changes " +
             str(get(conv, "metric")) + " from " + fmt_sig(number_or(get(conv, "value"), NAN), 6) + " to " +
             fmt_sig(number_or(get(conv, "refined_value"), NAN), 6) + " (" +
             fmt_sig(100.0 * number_or(get(conv, "relative_change"), NAN), 3) + " %; " +
             (get(conv, "converged").is_boolean() && get(conv, "converged").get<bool>() ? "within" : "NOT within") + " " +
             fmt_sig(100.0 * number_or(get(conv, "tolerance"), NAN), 3) + " %).");
    else
      b.para("Convergence check: the refined rerun of " + str(get(conv, "case")) + " gave no result (" +
             str(get(conv, "status")) + ": " + str(get(conv, "message")) + ").");
  } else if (get(f.campaign, "convergence").is_boolean() && !get(f.campaign, "convergence").get<bool>()) {
    b.note("No convergence check: the campaign turns it off (\"convergence\": false).");
  }
}

// 3.4: warnings, failed or diverged cases, the convergence check (summary.json).
void numerical_guards(Builder& b, const RunFolder& f) {
  const json& s = f.summary;
  b.heading("3.4 Numerical guards", 3, false, "numerical-guards");
  const json& warns = get(s, "warnings");
  if (warns.is_array() && !warns.empty()) {
    auto& wt = b.table("numerical-warnings",
                       "Numerical warnings (summary.json warnings): the results may not mean what the "
                       "checks assume until these are addressed",
                       {"scope", "warning"});
    for (const auto& w : warns) wt.rows.push_back({str(get(w, "scope")), str(get(w, "message"))});
  } else if (warns.is_array()) {
    b.para(
        "No numerical warning: the time step and the bridge mesh resolve the frequencies the checks need, the approach "
        "lets the vehicles' entry transient decay, and no contact force went tensile.");
  }
  const json& failed = get(s, "failed_cases");
  if (failed.is_array() && !failed.empty()) {
    auto& ft = b.table("failed-cases",
                       "Cases without a result (summary.json failed_cases): a diverged solve gives a status, "
                       "never a number; the statistics and verdicts above leave these cases out",
                       {"case", "status", "message"});
    for (const auto& c : failed) ft.rows.push_back({str(get(c, "key")), str(get(c, "status")), str(get(c, "message"))});
  }
  convergence_check(b, f);
}

// Time-history panels of a history table (history.csv or a stored case's): deck displacement,
// acceleration and moment, car-body acceleration and contact force, at most four curves each.
json history_panels(const CsvTable& h) {
  json panels = json::array();
  const std::vector<double> t = h.numbers("t_s");
  for (const auto& [prefix, ylabel, scale] : {std::tuple{std::string("w_m@"), std::string("deck displacement (mm)"), 1e3},
                                              {std::string("a_ms2@"), std::string("deck acceleration (m/s²)"), 1.0},
                                              {std::string("M_Nm@"), std::string("bending moment (kN·m)"), 1e-3},
                                              {std::string("body_a_ms2@"), std::string("car-body acceleration (m/s²)"), 1.0},
                                              {std::string("contact_N@"), std::string("contact force (kN)"), 1e-3}}) {
    json series = json::array();
    for (const auto& col : h.header) {
      if (col.rfind(prefix, 0) != 0) continue;
      json ys = json::array();
      for (double v : h.numbers(col)) ys.push_back(std::isfinite(v * scale) ? json(v * scale) : json(nullptr));
      series.push_back({{"style", "line"}, {"x", t}, {"y", ys}, {"label", split_metric(col).second}});
      if (series.size() >= 4) break;
    }
    if (!series.empty()) panels.push_back({{"xlabel", "time (s)"}, {"ylabel", ylabel}, {"series", series}});
  }
  return panels;
}

// 3.5: the largest deck acceleration per train, contact loss, the governing case's histories.
void governing_cases(Builder& b, const RunFolder& f) {
  const json& s = f.summary;
  b.heading("3.5 Governing cases", 3);
  auto& gt = b.table("governing", "Largest checked deck acceleration per train (summary.json governing)",
                     {"group", "train", "band", "speed (km/h)", "metric", "value (m/s²)", "case"});
  for (const auto& g : get(get(s, "governing"), "per_train"))
    gt.rows.push_back({str(get(g, "group")), str(get(g, "train")), str(get(g, "band")),
                       fmt_sig(number_or(get(g, "speed_kmh"), NAN), 5), str(get(g, "metric")), fmt(get(g, "statistic")),
                       str(get(g, "case"))});
  const json& cl = get(s, "contact_loss_cases");
  if (cl.is_array())
    b.para(cl.empty() ? "No case lost wheel–rail contact."
                      : "Cases with a loss of wheel–rail contact: " + short_text(cl, 2000) + ".");
  if (f.history && !f.history->header.empty()) {
    const json panels = history_panels(*f.history);
    if (!panels.empty())
      b.figure("fig-governing-history",
               "Time histories of the governing case " + f.history_case +
                   " (results.sqlite histories; raw FE accelerations, the check holds the band-limited peak).",
               {{"panels", panels}, {"columns", 2}});
  } else {
    b.missing(
        "the governing case's time histories: the run did not keep histories (set outputs.keep_histories, or replay "
        "the case with viaduct simulate)");
  }
}

void campaign_results(Builder& b, const RunFolder& f) {
  b.heading("3 Results", 2, true);
  const json& s = f.summary;
  if (!get(s, "cells").is_array() || !get(s, "groups").is_array()) {
    b.missing("summary.json cells/groups: no result plots");
    return;
  }
  const std::string stat = str(get(s, "statistic"), "statistic");
  b.para("Every curve is a value of summary.json: per (train, band, speed) the checked statistic (" + stat +
         ") over the realisations, the largest over the deck sections. " + str(get(s, "statistic_note"), ""));
  deck_figures(b, s);
  dynamic_factor_figure(b, s);
  monte_carlo_section(b, f);
  numerical_guards(b, f);
  governing_cases(b, f);
}

void verdict_table(Builder& b, const RunFolder& f) {
  b.heading("4 Verdicts", 2, true);
  const json& verdicts = get(f.summary, "verdicts");
  if (!verdicts.is_array() || verdicts.empty()) {
    b.missing(get(f.summary, "complete").is_boolean() && !get(f.summary, "complete").get<bool>()
                  ? "verdicts: the campaign is incomplete (summary.json complete = false); continue it with viaduct run --resume"
                  : "verdicts in summary.json");
    return;
  }
  b.para(
      "The values, limits and utilisations of summary.json verdicts, printed to 4 significant digits, never recomputed. "
      "* marks a limit that is unverified (from memory in the fact sheet); † a limit replaced by the campaign's \"limits\" "
      "(National Annex or project value). Rows marked info (EN 1991-2 Eq. 6.15) name the governing design effect and "
      "are no pass/fail check.");
  auto& t = b.table("verdicts", "",
                    {"check", "value", "limit", "unit", "utilisation", "governing train and speed", "clause", "result"});
  t.widths = {16, 10, 10, 6, 12, 17, 19, 10};
  for (const auto& v : verdicts) {
    const std::string st = str(get(v, "status"), "");
    const bool unverified = get(v, "limit_unverified").is_boolean() && get(v, "limit_unverified").get<bool>();
    const bool overridden = get(v, "limit_overridden").is_boolean() && get(v, "limit_overridden").get<bool>();
    t.rows.push_back({str(get(v, "id")), fmt(get(v, "value")),
                      fmt(get(v, "limit")) + (unverified && get(v, "limit").is_number() ? " *" : "") + (overridden ? " †" : ""),
                      pretty_unit(str(get(v, "unit"), "")),
                      get(v, "utilisation").is_number() ? fmt_percent(get(v, "utilisation").get<double>()) : "—",
                      governing_text(get(v, "governing")), str(get(v, "clause")), status_word(st)});
    t.status.push_back(status_class(st));
  }
  auto& n = b.table("verdict-notes", "What each check compares (summary.json quantity and note)", {"check", "quantity", "note"});
  for (const auto& v : verdicts) n.rows.push_back({str(get(v, "id")), str(get(v, "quantity")), str(get(v, "note"), "")});
  // Every limit the run used, with its source (summary.json limits): EN recommended values unless the
  // campaign's "limits" replaced them.
  const json& lim = get(f.summary, "limits");
  if (lim.is_object() && !lim.empty()) {
    auto& l = b.table("limits", "Limits used and their sources (summary.json limits)", {"limit", "value", "source", "status"});
    l.widths = {26, 10, 50, 14};
    for (auto it = lim.begin(); it != lim.end(); ++it) {
      const json& e = it.value();
      const bool ov = get(e, "overridden").is_boolean() && get(e, "overridden").get<bool>();
      const bool un = get(e, "unverified").is_boolean() && get(e, "unverified").get<bool>();
      l.rows.push_back({it.key(), fmt(get(e, "value")), str(get(e, "source")),
                        ov   ? "project / annex"
                        : un ? "unverified"
                             : "EN recommended"});
    }
  }
}

// Issue 23: the uncertain parameters' chapter, from summary.json uncertainty (never recomputed): the
// laws, per check the probability of exceedance with its intervals and the characteristic value with its
// bootstrap interval, the histogram and empirical CDF of the runs' responses with the limit, the
// convergence of both estimates with the sample count and, with the sensitivity design, Sobol' indices.
// "[lo, hi]" of a two-number interval, "—" otherwise.
std::string interval_text(const json& i) {
  return i.is_array() && i.size() == 2 ? "[" + fmt(i[0]) + ", " + fmt(i[1]) + "]" : std::string("—");
}

// The uncertain parameters with their laws (summary.json uncertainty.parameters).
void uncertain_parameters_table(Builder& b, const json& u) {
  auto& pt = b.table("uncertain-parameters", "Uncertain parameters (summary.json uncertainty.parameters)",
                     {"parameter", "JSON pointer", "law", "parameters", "source"});
  pt.widths = {12, 30, 10, 28, 20};
  for (const auto& p : get(u, "parameters")) {
    std::string law_params;
    for (const char* k : {"mean", "std", "mu_ln", "sigma_ln", "min", "max", "lower", "upper"})
      if (get(p, k).is_number()) law_params += (law_params.empty() ? "" : ", ") + std::string(k) + " " + fmt(get(p, k));
    pt.rows.push_back(
        {str(get(p, "name")), str(get(p, "pointer")), str(get(p, "distribution")), law_params, str(get(p, "source"), "—")});
  }
}

// Each check's probability of exceedance and characteristic response, its notes, and the adaptive
// sampling's stages.
void uncertainty_estimates(Builder& b, const json& u, const std::string& level) {
  auto& et = b.table("uncertainty-estimates",
                     "Probability of exceeding each limit and the characteristic response (" + level + " intervals)",
                     {"check", "limit", "runs", "exceeding", "P(exceed)", "Wilson", "Clopper-Pearson",
                      str(get(u, "statistic"), "statistic") + " (bootstrap)", "status"});
  et.widths = {14, 8, 6, 8, 9, 14, 14, 17, 10};
  for (const auto& c : get(u, "checks")) {
    const std::string st = str(get(c, "status"), "");
    et.rows.push_back({str(get(c, "id")), fmt(get(c, "limit")) + " " + pretty_unit(str(get(c, "unit"), "")), fmt(get(c, "n")),
                       fmt(get(c, "n_exceeding")), fmt(get(c, "probability_of_exceedance")), interval_text(get(c, "wilson")),
                       interval_text(get(c, "clopper_pearson")),
                       fmt(get(c, "characteristic")) + " " + interval_text(get(c, "characteristic_bootstrap")),
                       st == "ok"            ? "complete"
                       : st == "not_checked" ? "not checked"
                                             : "INCOMPLETE"});
    et.status.push_back(st == "ok" ? "" : "warn");
  }
  for (const auto& c : get(u, "checks"))
    for (const char* k : {"note", "variation_note", "contact_loss_note"})
      if (get(c, k).is_string()) b.note(str(get(c, "id")) + ": " + str(get(c, k)));
  for (const auto& n : get(u, "notes")) b.note(str(n));
  if (const json& a = get(u, "adaptive"); a.is_object()) {
    std::string stages;
    for (const auto& st : get(a, "stages"))
      stages += (stages.empty() ? "" : ", ") + fmt(get(st, "samples")) + " runs: ±" + fmt(get(st, "half_width"));
    b.para("Adaptive sampling: the sample count was doubled from " + fmt(get(a, "initial_samples")) + " until the " +
           str(get(a, "estimate")) + " of " + str(get(a, "check")) + " had a half width of at most " + fmt(get(a, "half_width")) +
           " (at most " + fmt(get(a, "max_samples")) + " samples): " + stages + " — " +
           (get(a, "reached") == true ? "reached." : "NOT reached: the estimate holds with its wider interval."));
  }
}

// Histogram and empirical CDF of one check's base-sample responses (A, and B with sensitivity: the
// pick-freeze runs, named with an 'x', left out), with the limit; false if there is no response.
bool response_distribution(Builder& b, const json& u, const json& c) {
  const std::string id = str(get(c, "id"));
  std::vector<double> y;
  const json& resp = get(c, "responses");
  const json& runs = get(u, "run_values");
  for (std::size_t k = 0; k < resp.size(); ++k) {
    const std::string name = k < runs.size() ? str(get(runs[k], "name"), "") : "";
    if (resp[k].is_number() && name.find('x') == std::string::npos) y.push_back(resp[k].get<double>());
  }
  std::sort(y.begin(), y.end());
  if (y.empty()) return false;
  const double limit = number_or(get(c, "limit"), NAN);
  const double lo = std::min(y.front(), limit), hi = std::max(y.back(), limit);
  const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(y.size()))), 5, 30);
  const double w = (hi - lo) / bins > 0 ? (hi - lo) / bins : 1.0;
  std::vector<double> centres, counts(static_cast<std::size_t>(bins), 0.0);
  for (int k = 0; k < bins; ++k) centres.push_back(lo + (k + 0.5) * w);
  for (double v : y) counts[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((v - lo) / w)))] += 1.0;
  std::vector<double> cdf_x, cdf_y;
  for (std::size_t k = 0; k < y.size(); ++k) {
    cdf_x.push_back(y[k]);
    cdf_y.push_back(static_cast<double>(k + 1) / static_cast<double>(y.size()));
  }
  const std::string unit = pretty_unit(str(get(c, "unit"), ""));
  json lim = json::array({{{"x", limit}, {"label", "limit " + fmt(limit) + " " + unit}, {"color", "#d62728"}, {"ls", "--"}}});
  json panels = json::array();
  panels.push_back({{"xlabel", id + " response (" + unit + ")"},
                    {"ylabel", "runs"},
                    {"series", json::array({{{"x", centres}, {"y", counts}, {"style", "bars"}, {"width", 0.9 * w}}})},
                    {"vlines", lim},
                    {"legend", true}});
  panels.push_back({{"xlabel", id + " response (" + unit + ")"},
                    {"ylabel", "empirical CDF"},
                    {"series", json::array({{{"x", cdf_x}, {"y", cdf_y}, {"style", "step"}, {"label", "runs"}}})},
                    {"vlines", lim},
                    {"ylim", {0.0, 1.0}}});
  b.figure("fig-uncertainty-" + id, "Distribution of the runs' " + id + " response with the limit (summary.json uncertainty).",
           {{"panels", panels}, {"columns", 2}});
  return true;
}

// Convergence of one check's two estimates with the sample count, with their intervals.
void estimate_convergence(Builder& b, const json& u, const json& c, const std::string& level) {
  const std::string id = str(get(c, "id"));
  const double limit = number_or(get(c, "limit"), NAN);
  const std::string unit = pretty_unit(str(get(c, "unit"), ""));
  std::vector<double> n, p, plo, phi, ch, clo, chi;
  for (const auto& e : get(c, "convergence")) {
    n.push_back(number_or(get(e, "n"), NAN));
    p.push_back(number_or(get(e, "probability_of_exceedance"), NAN));
    plo.push_back(number_or(get(get(e, "wilson"), 0), NAN));
    phi.push_back(number_or(get(get(e, "wilson"), 1), NAN));
    ch.push_back(number_or(get(e, "characteristic"), NAN));
    clo.push_back(number_or(get(get(e, "characteristic_bootstrap"), 0), NAN));
    chi.push_back(number_or(get(get(e, "characteristic_bootstrap"), 1), NAN));
  }
  json conv = json::array();
  conv.push_back(
      {{"xlabel", "runs"},
       {"ylabel", "P(exceed)"},
       {"xscale", "log"},
       {"xticks", n},
       {"series",
        json::array({{{"x", n}, {"y", p}, {"lo", plo}, {"hi", phi}, {"style", "interval"}, {"label", "Wilson " + level}}})}});
  conv.push_back(
      {{"xlabel", "runs"},
       {"ylabel", str(get(u, "statistic"), "statistic") + " (" + unit + ")"},
       {"xscale", "log"},
       {"xticks", n},
       {"series",
        json::array({{{"x", n}, {"y", ch}, {"lo", clo}, {"hi", chi}, {"style", "interval"}, {"label", "bootstrap " + level}}})},
       {"hlines", json::array({limit_line(limit, "limit")})}});
  b.figure("fig-uncertainty-convergence-" + id,
           "Convergence of the probability of exceedance and of the characteristic value of " + id +
               " with the number of runs (the first n runs of the design).",
           {{"panels", conv}, {"columns", 2}});
}

// One check's Sobol' indices, table and figure, or why there are none.
void sobol_indices(Builder& b, const json& u, const json& c, const std::string& level) {
  const std::string id = str(get(c, "id"));
  const json& sens = get(c, "sensitivity");
  if (sens.is_object() && !get(sens, "first_order").is_array())
    b.note(id + ": Sobol' indices " + str(get(sens, "status"), "not available"));
  if (!sens.is_object() || !get(sens, "first_order").is_array()) return;
  std::vector<std::string> labels;
  for (const auto& pn : get(u, "parameters")) labels.push_back(str(get(pn, "name")));
  auto& st = b.table(
      "sobol-" + id,
      "Sobol' indices of the " + id + " response (" + level + " bootstrap intervals; " + str(get(sens, "estimators"), "") + ")",
      {"parameter", "first order", "interval", "total", "interval"});
  json first = json::array(), total = json::array(), flo = json::array(), fhi = json::array(), tlo = json::array(),
       thi = json::array();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    st.rows.push_back({labels[i], fmt(get(get(sens, "first_order"), i)), interval_text(get(get(sens, "first_order_ci"), i)),
                       fmt(get(get(sens, "total"), i)), interval_text(get(get(sens, "total_ci"), i))});
    first.push_back(get(get(sens, "first_order"), i));
    total.push_back(get(get(sens, "total"), i));
    flo.push_back(get(get(get(sens, "first_order_ci"), i), 0));
    fhi.push_back(get(get(get(sens, "first_order_ci"), i), 1));
    tlo.push_back(get(get(get(sens, "total_ci"), i), 0));
    thi.push_back(get(get(get(sens, "total_ci"), i), 1));
  }
  b.figure("fig-sobol-" + id, "Sensitivity of the " + id + " response: first-order and total Sobol' indices.",
           {{"panels",
             json::array(
                 {{{"ylabel", "Sobol' index"},
                   {"xticklabels", labels},
                   {"series",
                    json::array(
                        {{{"y", first}, {"lo", flo}, {"hi", fhi}, {"style", "grouped"}, {"slot", 0}, {"label", "first order"}},
                         {{"y", total}, {"lo", tlo}, {"hi", thi}, {"style", "grouped"}, {"slot", 1}, {"label", "total"}}})}}})},
            {"columns", 1}});
}

void uncertainty_chapter(Builder& b, const RunFolder& f) {
  const json& u = get(f.summary, "uncertainty");
  if (!u.is_object()) return;
  b.heading("5 Uncertain parameters", 2, true, "uncertainty");
  b.para("Each run is the campaign with the parameters below set to one draw of a " + str(get(u, "design")) + " design of " +
         fmt(get(u, "samples")) + " samples (seed " + fmt(get(u, "seed")) + ", " + fmt(get(u, "runs")) + " runs" +
         (get(u, "sensitivity") == true ? ", pick-freeze design for Sobol' indices" : "") + "); the rail irregularities are " +
         (str(get(u, "irregularities")) == "join"
              ? "joined (run n sees realisation n only)"
              : "crossed (each run's response is the checked statistic over its realisations)") +
         ". A run's response is what the verdict takes over the nominal groups, taken over the run's own cases. The verdicts of "
         "§4 remain those of the nominal campaign; these results say how likely the limits are exceeded when the "
         "parameters vary as stated, and which parameter drives the response.");
  uncertain_parameters_table(b, u);
  const std::string level = fmt_percent(number_or(get(u, "confidence"), 0.95));
  uncertainty_estimates(b, u, level);
  for (const auto& c : get(u, "checks")) {
    const std::string id = str(get(c, "id"));
    if (str(get(c, "status")) == "not_checked") continue;  // said in the notes above
    if (str(get(c, "status")) != "ok") {
      b.missing(id + ": the runs' estimates (a run has a failed or unfinished case; see §3.4)");
      continue;
    }
    if (!response_distribution(b, u, c)) continue;  // no response: no figures
    estimate_convergence(b, u, c, level);
    sobol_indices(b, u, c, level);
  }
}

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
