#include "campaigns/run/line.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>

#include "campaigns/file/campaign.hpp"
#include "campaigns/file/expansion.hpp"
#include "campaigns/run/plan.hpp"
#include "campaigns/run/shard.hpp"
#include "campaigns/store/output_lock.hpp"
#include "engine/structure.hpp"
#include "eurocode/modal_solver.hpp"
#include "input/json_file.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"
#include "model_file/model_json.hpp"

namespace viaduct::campaigns {

namespace {

using json = nlohmann::json;

enum class Kind { text, number, spans, boolean, tracks };
struct Column {
  std::string name;
  Kind kind;
  bool required;
  std::string expected;  // what the message says is expected
};

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"name", Kind::text, true, "the bridge's name: 1 to 64 letters, digits, '_', '-' or '.', not starting with '.'"},
      {"chainage_km", Kind::number, true, "a number (km)"},
      {"spans_m", Kind::spans, true, "the span lengths in m, e.g. 25 or 25;25 (inline: a number or an array)"},
      {"continuity", Kind::text, false, "\"continuous\" with several spans (as bridge.continuity)"},
      {"EI_Nm2", Kind::number, false, "a number (N·m²), or n0_hz instead"},
      {"n0_hz", Kind::number, false, "a number (Hz), or EI_Nm2 instead"},
      {"mass_kg_per_m", Kind::number, true, "a number (kg/m, not t/m)"},
      {"mass_includes_track", Kind::boolean, false, "true or false (as bridge.mass_includes_track)"},
      {"bridge_type", Kind::text, false,
       "steel_or_composite, prestressed_concrete or filler_beam_or_reinforced_concrete (EN 1991-2 Table 6.6)"},
      {"damping_ratio", Kind::number, true, "a number (the damping ratio, e.g. 0.01 for 1 %)"},
      {"element_m", Kind::number, false, "a number (m, the bridge's element length)"},
      {"line_speed_kmh", Kind::number, false, "a number (km/h, this bridge's line speed)"},
      // A deck with torsion and several tracks (issue 40), as bridge.GJ_Nm2, … (docs/campaign.md).
      {"GJ_Nm2", Kind::number, false, "a number (N·m², the deck's torsional stiffness)"},
      {"torsional_inertia_kgm2_per_m", Kind::number, false, "a number (kg·m²/m, the deck's mass polar moment)"},
      {"deck_width_m", Kind::number, false, "a number (m)"},
      {"tracks", Kind::tracks, false, "the tracks' eccentricities in m, e.g. -2.35;2.35 (inline: a number or an array)"},
      // The deck's lateral bending stiffness (issue 40), as bridge.EI_lateral_Nm2: EN 1990 A2.4.4.2.4's checks.
      {"EI_lateral_Nm2", Kind::number, false, "a number (N·m², the deck's lateral bending stiffness)"},
  };
  return c;
}

std::string column_names() {
  std::string s;
  for (const Column& c : columns()) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

// Where a row and its columns are, for messages: a JSON pointer inline, the file, row and column for a CSV.
struct RowPlace {
  std::string csv;  // "" inline
  std::size_t index = 0;
  std::string row() const {
    return csv.empty() ? "/bridges/" + std::to_string(index) : csv + " row " + std::to_string(index + 1);
  }
  std::string at(const std::string& column) const { return csv.empty() ? row() + "/" + column : row() + ", column " + column; }
};

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// A CSV cell read as a number: the whole cell, finite (strtod alone took "25abc" as 25).
double csv_number(const std::string& cell, const std::string& where, const std::string& expected) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v) || std::isspace(static_cast<unsigned char>(cell[0])))
    throw InputError(where, "found " + quoted(cell) + ", expected " + expected);
  return v;
}

// One CSV line split into cells: commas separate, a cell in double quotes may hold commas ("" is a quote);
// spaces around a cell are dropped.
std::vector<std::string> csv_cells(const std::string& line, const std::string& where) {
  std::vector<std::string> cells;
  std::size_t i = 0;
  const auto trim = [](std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.pop_back();
    std::size_t k = 0;
    while (k < s.size() && (s[k] == ' ' || s[k] == '\t')) ++k;
    return s.substr(k);
  };
  for (;;) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string cell;
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) throw InputError(where, "found a quoted cell without its closing quote, expected \"…\"");
        if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          i += 2;
        } else if (line[i] == '"') {
          ++i;
          break;
        } else {
          cell += line[i++];
        }
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',')
        throw InputError(where, "found text after a quoted cell, expected a comma or the end of the line");
    } else {
      const std::size_t comma = line.find(',', i);
      cell = trim(line.substr(i, comma == std::string::npos ? std::string::npos : comma - i));
      i = comma == std::string::npos ? line.size() : comma;
    }
    cells.push_back(cell);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return cells;
}

// A CSV cell converted to the JSON an inline row would hold; an empty cell is absent (null).
json cell_value(const Column& c, const std::string& cell, const std::string& where) {
  if (cell.empty()) return nullptr;
  switch (c.kind) {
    case Kind::text: return cell;
    case Kind::number: return csv_number(cell, where, c.expected);
    case Kind::boolean:
      if (cell == "true") return true;
      if (cell == "false") return false;
      throw InputError(where, "found " + quoted(cell) + ", expected " + c.expected);
    case Kind::spans:
    case Kind::tracks: {
      json spans = json::array();
      std::size_t from = 0;
      for (;;) {
        const std::size_t semi = cell.find(';', from);
        std::string s = cell.substr(from, semi == std::string::npos ? std::string::npos : semi - from);
        while (!s.empty() && s.back() == ' ') s.pop_back();
        while (!s.empty() && s.front() == ' ') s.erase(s.begin());
        if (s.empty()) throw InputError(where, "found " + quoted(cell) + ", expected " + c.expected);
        spans.push_back(csv_number(s, where, c.expected));
        if (semi == std::string::npos) break;
        from = semi + 1;
      }
      return spans;
    }
  }
  return nullptr;
}

// The rows as JSON objects of their given columns, with their places.
std::vector<std::pair<json, RowPlace>> csv_rows(const std::string& file, const std::string& shown) {
  std::string text = read_input_file(file, max_json_file_bytes, "a CSV file of bridges");
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a spreadsheet's UTF-8 byte-order mark
  std::vector<std::string> lines;
  for (std::size_t from = 0; from <= text.size();) {
    const std::size_t nl = text.find('\n', from);
    std::string l = text.substr(from, nl == std::string::npos ? std::string::npos : nl - from);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
    if (nl == std::string::npos) break;
    from = nl + 1;
  }
  while (!lines.empty() && lines.back().find_first_not_of(" \t") == std::string::npos) lines.pop_back();
  if (lines.empty()) throw InputError(shown, "found an empty file, expected a header line of columns (" + column_names() + ")");
  const std::vector<std::string> header = csv_cells(lines[0], shown + " header");
  std::vector<const Column*> cols;
  for (std::size_t k = 0; k < header.size(); ++k) {
    const auto it = std::find_if(columns().begin(), columns().end(), [&](const Column& c) { return c.name == header[k]; });
    if (it == columns().end())
      throw InputError(shown + " header, column " + std::to_string(k + 1),
                       "found an unknown column " + quoted(header[k]) + ", expected one of " + column_names());
    if (std::find(cols.begin(), cols.end(), &*it) != cols.end())
      throw InputError(shown + " header, column " + header[k], "found the column twice, expected each column once");
    cols.push_back(&*it);
  }
  for (const Column& c : columns())
    if (c.required && std::find(cols.begin(), cols.end(), &c) == cols.end())
      throw InputError(shown + " header", "found no column " + c.name + ", expected a column " + c.name + ": " + c.expected);
  std::vector<std::pair<json, RowPlace>> rows;
  for (std::size_t n = 1; n < lines.size(); ++n) {
    const RowPlace place{shown, rows.size()};
    if (lines[n].find_first_not_of(" \t") == std::string::npos)
      throw InputError(place.row(), "found an empty line, expected a bridge row (line " + std::to_string(n + 1) + ")");
    const std::vector<std::string> cells = csv_cells(lines[n], place.row());
    if (cells.size() != cols.size())
      throw InputError(place.row(), "found " + std::to_string(cells.size()) + " cells, expected " + std::to_string(cols.size()) +
                                        " (one per column of the header; line " + std::to_string(n + 1) + ")");
    json row = json::object();
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const json v = cell_value(*cols[k], cells[k], place.at(cols[k]->name));
      if (!v.is_null()) row[cols[k]->name] = v;
    }
    rows.emplace_back(row, place);
  }
  return rows;
}

// An inline row's columns checked for their kinds (a CSV's were converted by cell_value); null is absent.
json inline_row(const json& row, const RowPlace& place) {
  if (!row.is_object())
    throw InputError(place.row(), "found " + std::string(row.type_name()) + ", expected a bridge row (an object)");
  json out = json::object();
  for (const auto& item : row.items()) {
    // Not a structured binding: clang 14 (the sanitizer build) cannot capture one in the lambda.
    const std::string& key = item.key();
    const json& v = item.value();
    const auto it = std::find_if(columns().begin(), columns().end(), [&](const Column& c) { return c.name == key; });
    if (it == columns().end()) throw InputError(place.at(key), "found an unknown column, expected one of " + column_names());
    if (v.is_null()) continue;
    const bool ok = it->kind == Kind::text      ? v.is_string()
                    : it->kind == Kind::boolean ? v.is_boolean()
                    : it->kind == Kind::number
                        ? v.is_number()
                        : v.is_number() || (v.is_array() && !v.empty() &&
                                            std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); }));
    if (!ok)
      throw InputError(place.at(key),
                       "found " + (v.is_string() ? quoted(v.get<std::string>()) : v.dump()) + ", expected " + it->expected);
    out[key] = (it->kind == Kind::spans || it->kind == Kind::tracks) && v.is_number() ? json::array({v}) : v;
  }
  return out;
}

// A bridge's name is its folder's name: plain characters only, never a path.
void check_name(const std::string& name, const std::string& where) {
  const bool ok = !name.empty() && name.size() <= 64 && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
  });
  if (!ok) throw InputError(where, "found " + quoted(printable(name)) + ", expected " + columns()[0].expected);
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

// EI from n0: a simple span's n0 = (π / 2L²) √(EI/m) solved for EI (as `viaduct init`); several spans scaled
// to the continuous deck's first FE mode, n0 ∝ √EI for a uniform EI and mass.
double ei_from_n0(json bridge, double n0) {
  const std::vector<double> spans = bridge["spans_m"].get<std::vector<double>>();
  const double longest = *std::max_element(spans.begin(), spans.end());
  const double m = bridge["mass_kg_per_m"].get<double>();
  double EI = m * std::pow(2.0 * n0 * longest * longest / M_PI, 2);
  if (spans.size() == 1) return EI;
  for (int k = 0; k < 2; ++k) {
    bridge["EI_Nm2"] = EI;
    bridge.erase("mass_includes_track");
    bridge.erase("bridge_type");
    bridge.erase("damping_ratio");
    for (const char* k : {"GJ_Nm2", "torsional_inertia_kgm2_per_m", "deck_width_m", "tracks", "EI_lateral_Nm2"})
      bridge.erase(k);  // bending only
    eurocode::ModalBasisOptions bo;
    bo.damping_ratio = 0.0;
    const eurocode::ModalBasis basis =
        eurocode::build_modal_basis(StructureModel::build(parse_bridge(bridge, "/bridge"), std::nullopt), bo);
    EI *= std::pow(n0 / basis.n0_hz, 2);
  }
  return EI;
}

// A fault found in a bridge's own campaign named at its row: "/bridge/<column>…" is the row's column (EI
// derived from n0_hz is n0_hz), the line speed the row's where it gave one, anything else at its pointer in the
// shared part with the bridge named.
[[noreturn]] void rethrow_at_row(const InputError& e, const RowPlace& place, const json& row, const std::string& name,
                                 const std::vector<int>& trains_index) {
  std::string p = e.pointer();
  if (p.rfind("/trains/", 0) == 0) {  // the bridge's group k is the line file's trains_index[k]
    const std::size_t end = p.find('/', 8);
    const std::string k = p.substr(8, end == std::string::npos ? std::string::npos : end - 8);
    if (!k.empty() && std::all_of(k.begin(), k.end(), [](char ch) { return ch >= '0' && ch <= '9'; }) &&
        std::stoul(k) < trains_index.size())
      p = "/trains/" + std::to_string(trains_index[std::stoul(k)]) + (end == std::string::npos ? "" : p.substr(end));
  }
  if (p == "/bridge" || p.rfind("/bridge/", 0) == 0) {
    const std::string tail = p.size() > 8 ? p.substr(8) : "";
    std::string column = tail.substr(0, tail.find('/'));
    if (column == "EI_Nm2" && row.contains("n0_hz")) column = "n0_hz";
    if (row.contains(column) ||
        std::any_of(columns().begin(), columns().end(), [&](const Column& c) { return c.name == column; })) {
      const std::string sub = place.csv.empty() && tail.size() > column.size() ? tail.substr(column.size()) : "";
      throw InputError(place.at(column) + sub, e.message());
    }
    throw InputError(place.row(), e.message());
  }
  if (row.contains("line_speed_kmh") && p.find("line_speed_kmh") != std::string::npos)
    throw InputError(place.at("line_speed_kmh"), e.message());
  throw InputError(p, "for bridge " + quoted(name) + " (" + place.row() + "): " + e.message());
}

// Replaces the line speed wherever the shared part states one: checks.line_speed_kmh and every Eurocode
// speed range's max_line_speed_kmh (the top level's and each group's). Explicit speeds are kept.
void set_line_speed(json& c, const json& kmh) {
  if (!c.contains("checks") || !c["checks"].is_object()) c["checks"] = json::object();
  c["checks"]["line_speed_kmh"] = kmh;
  const auto in_speeds = [&](json& s) {
    if (s.is_object() && s.contains("eurocode") && s["eurocode"].is_object() && s["eurocode"].contains("max_line_speed_kmh"))
      s["eurocode"]["max_line_speed_kmh"] = kmh;
  };
  if (c.contains("speeds")) in_speeds(c["speeds"]);
  if (c.contains("trains") && c["trains"].is_array())
    for (json& g : c["trains"])
      if (g.is_object() && g.contains("speeds")) in_speeds(g["speeds"]);
}

// A line's group for some bridges only (issue 40's torsion in a line): "for_bridges": "with_torsion" or
// "without_torsion" keeps the group in the campaigns of the bridges whose deck has (has not) torsion, and the
// key is taken off (a campaign alone does not know it). So a line can run HSLM as moving forces on its decks
// with torsion, whose dynamic twist needs FE cases, and modally on the others.
// Returns the line file's index of each group kept.
std::vector<int> keep_groups_for(json& c, bool torsion) {
  std::vector<int> index;
  if (!c.contains("trains") || !c["trains"].is_array()) return index;
  json kept = json::array();
  for (std::size_t i = 0; i < c["trains"].size(); ++i) {
    json g = c["trains"][i];
    if (g.is_object() && g.contains("for_bridges")) {
      const json& f = g["for_bridges"];
      if (f != "with_torsion" && f != "without_torsion")
        throw InputError(
            "/trains/" + std::to_string(i) + "/for_bridges",
            "found " + f.dump() + R"(, expected "with_torsion" or "without_torsion" (a line's group for some bridges))");
      const bool keep = (f == "with_torsion") == torsion;
      g.erase("for_bridges");
      if (!keep) continue;
    }
    kept.push_back(std::move(g));
    index.push_back(static_cast<int>(i));
  }
  c["trains"] = std::move(kept);
  return index;
}

struct BridgeOutcome {
  std::string outcome = "not_run";
  json governing;  // the verdict with the largest utilisation
  std::string hash;
};

BridgeOutcome outcome_of(const std::filesystem::path& dir, int status) {
  BridgeOutcome out;
  if (status < 0) return out;
  if (status != 0 && status != 1) {
    out.outcome = "incomplete";  // the run failed or was stopped: no verdict is a pass
    return out;
  }
  json s;
  try {
    s = read_json_file((dir / "summary.json").string());
  } catch (const std::exception&) {
    out.outcome = "incomplete";
    return out;
  }
  out.outcome = s.value("outcome", std::string("incomplete"));
  if (status != 0 && out.outcome == "pass") out.outcome = "incomplete";  // never a pass the exit status denies
  if (s.contains("provenance") && s["provenance"].is_object()) out.hash = s["provenance"].value("input_hash", std::string());
  double best = -1;
  if (s.contains("verdicts") && s["verdicts"].is_array())
    for (const json& v : s["verdicts"]) {
      // The speed range's "utilisation" is its coverage of the speeds (1 when exactly covered), no load effect.
      if (!v.is_object() || v.value("status", std::string()) == "info" || v.value("id", std::string()) == "speed_range" ||
          !v.contains("utilisation") || !v["utilisation"].is_number())
        continue;
      const double u = v["utilisation"].get<double>();
      if (u > best) {
        best = u;
        json g = {{"check", v.value("id", std::string())},
                  {"status", v.value("status", std::string())},
                  {"utilisation", u},
                  {"value", v.value("value", json())},
                  {"limit", v.value("limit", json())},
                  {"unit", v.value("unit", std::string())},
                  {"train", nullptr},
                  {"speed_kmh", nullptr}};
        if (v.contains("governing") && v["governing"].is_object()) {
          g["train"] = v["governing"].value("train", json());
          g["speed_kmh"] = v["governing"].value("speed_kmh", json());
        }
        out.governing = g;
      }
    }
  return out;
}

std::string csv_cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number()) return format_number(v.get<double>(), 10);
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace

const std::vector<std::string>& line_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Column& c : columns()) n.push_back(c.name);
    return n;
  }();
  return names;
}

bool is_line_campaign(const json& root) { return root.is_object() && root.contains("bridges"); }

std::vector<LineBridge> line_bridges(const json& root, const std::string& base_dir) {
  if (root.contains("bridge"))
    throw InputError("/bridge", "found a bridge beside \"bridges\", expected one of them: a line's bridges are its rows");
  const json& table = root["bridges"];
  std::vector<std::pair<json, RowPlace>> rows;
  if (table.is_array()) {
    for (std::size_t i = 0; i < table.size(); ++i) {
      const RowPlace place{"", i};
      rows.emplace_back(inline_row(table[i], place), place);
    }
    if (rows.empty()) throw InputError("/bridges", "found no bridge, expected at least one bridge row");
  } else if (table.is_object() && table.size() == 1 && table.contains("csv") && table["csv"].is_string()) {
    const std::string name = table["csv"].get<std::string>();
    const std::filesystem::path file = std::filesystem::path(name).is_absolute() || base_dir.empty()
                                           ? std::filesystem::path(name)
                                           : std::filesystem::path(base_dir) / name;
    try {
      rows = csv_rows(file.string(), name);
    } catch (const InputError& e) {
      if (!e.pointer().empty()) throw;
      throw InputError("/bridges/csv", e.message());  // the file itself: missing, not regular, too large
    }
    if (rows.empty()) throw InputError(name, "found a header and no bridge row, expected at least one bridge row");
  } else {
    throw InputError("/bridges", "found " + table.dump().substr(0, 80) +
                                     ", expected an array of bridge rows or {\"csv\": \"FILE.csv\"} (columns " + column_names() +
                                     ")");
  }
  json shared = root;
  shared.erase("bridges");
  const std::string line_name = shared.value("name", std::string());
  std::vector<LineBridge> out;
  std::map<std::string, std::string> names;  // lower-case name → its row: one folder per bridge on any file system
  for (const auto& [row, place] : rows) {
    for (const Column& c : columns())
      if (c.required && !row.contains(c.name)) throw InputError(place.at(c.name), "found no value, expected " + c.expected);
    if (row.contains("EI_Nm2") == row.contains("n0_hz"))
      throw InputError(place.at(row.contains("EI_Nm2") ? "n0_hz" : "EI_Nm2"),
                       std::string(row.contains("EI_Nm2") ? "found both EI_Nm2 and n0_hz" : "found neither EI_Nm2 nor n0_hz") +
                           ", expected exactly one of them");
    const std::string name = row["name"].get<std::string>();
    check_name(name, place.at("name"));
    const auto [it, fresh] = names.emplace(lower(name), place.row());
    if (!fresh)
      throw InputError(place.at("name"), "found " + quoted(name) + " again (also at " + it->second +
                                             "), expected a name of its own for every bridge (its folder bridges/<name>)");
    const double chainage = row["chainage_km"].get<double>();
    json bridge = json::object();
    for (const char* k :
         {"spans_m", "continuity", "EI_Nm2", "mass_kg_per_m", "mass_includes_track", "bridge_type", "damping_ratio", "element_m",
          "GJ_Nm2", "torsional_inertia_kgm2_per_m", "deck_width_m", "EI_lateral_Nm2"})
      if (row.contains(k)) bridge[k] = row[k];
    if (row.contains("tracks")) {  // issue 40: the eccentricities, as bridge.tracks
      bridge["tracks"] = json::array();
      for (const json& e : row["tracks"]) bridge["tracks"].push_back({{"eccentricity_m", e}});
    }
    json c = shared;
    c["name"] = line_name.empty() ? name : line_name + ": " + name;
    std::vector<int> trains_index;
    try {
      if (row.contains("n0_hz")) {
        const double n0 = row["n0_hz"].get<double>();
        if (!(n0 > 0 && n0 <= 200))
          throw InputError(place.at("n0_hz"),
                           "found " + format_number(n0) + ", expected the first bending frequency, 0 to 200 Hz");
        bridge["EI_Nm2"] = ei_from_n0(bridge, n0);
      }
      c["bridge"] = bridge;
      trains_index = keep_groups_for(c, bridge.contains("GJ_Nm2"));
      if (row.contains("line_speed_kmh")) set_line_speed(c, row["line_speed_kmh"]);
    } catch (const InputError& e) {
      if (e.pointer().rfind("/bridge", 0) != 0) throw;
      rethrow_at_row(e, place, row, name, trains_index);
    } catch (const FieldError& e) {
      rethrow_at_row(e.input_error(""), place, row, name, trains_index);
    }
    out.push_back({name, chainage, place.row(), c, row, place.csv, place.index, trains_index});
  }
  return out;
}

void validate_line(const std::vector<LineBridge>& bridges, const RunOptions& opt) {
  for (const LineBridge& b : bridges) {
    const RowPlace place{b.csv, b.index};
    const json& row = b.columns;
    try {
      const Campaign c = parse_campaign(b.campaign, opt.base_dir);
      const std::size_t n = count_cases(c);
      if (n > static_cast<std::size_t>(c.max_cases) && !opt.force)
        throw InputError("/max_cases", "found " + std::to_string(c.max_cases) + " while the campaign expands to " +
                                           std::to_string(n) +
                                           " cases, expected at least that many (raise max_cases or pass --force)");
      refuse_absurd_plan(plan_campaign(c, opt.threads, "", opt.block), opt.force);
      (void)prepare(c);  // what only the built models can tell (vehicle and wheel indices, the irregularity grid)
    } catch (const InputError& e) {
      rethrow_at_row(e, place, row, b.name, b.trains_index);
    } catch (const FieldError& e) {
      rethrow_at_row(e.input_error(""), place, row, b.name, b.trains_index);
    } catch (const std::invalid_argument& e) {
      throw InputError(place.row(), "for bridge " + quoted(b.name) + ": " + e.what());
    }
  }
}

LinePlan plan_line(const json& root, const std::vector<LineBridge>& bridges, const RunOptions& opt) {
  LinePlan plan;
  plan.name = root.value("name", std::string());
  for (const LineBridge& b : bridges) {
    const RowPlace place{b.csv, b.index};
    try {
      plan.add(b.name, plan_campaign(parse_campaign(b.campaign, opt.base_dir), opt.threads, opt.output_dir, opt.block));
    } catch (const InputError& e) {
      rethrow_at_row(e, place, b.columns, b.name, b.trains_index);
    } catch (const FieldError& e) {
      rethrow_at_row(e.input_error(""), place, b.columns, b.name, b.trains_index);
    }
  }
  return plan;
}

json line_summary(const json& root, const std::vector<LineBridge>& bridges, const std::vector<int>& statuses,
                  const std::string& output_dir) {
  json rows = json::array();
  int n_pass = 0, n_fail = 0, n_other = 0;
  json governing = nullptr;
  for (std::size_t i = 0; i < bridges.size(); ++i) {
    const LineBridge& b = bridges[i];
    const int status = i < statuses.size() ? statuses[i] : -1;
    const BridgeOutcome o = outcome_of(std::filesystem::path(output_dir) / "bridges" / b.name, status);
    json r = {{"name", b.name},
              {"chainage_km", b.chainage_km},
              {"row", b.row},
              {"folder", "bridges/" + b.name},
              {"exit_status", status < 0 ? json(nullptr) : json(status)},
              {"outcome", o.outcome},
              {"governing_check", nullptr},
              {"utilisation", nullptr},
              {"value", nullptr},
              {"limit", nullptr},
              {"unit", nullptr},
              {"train", nullptr},
              {"speed_kmh", nullptr},
              {"input_hash", o.hash.empty() ? json(nullptr) : json(o.hash)}};
    if (o.governing.is_object()) {
      r["governing_check"] = o.governing["check"];
      for (const char* k : {"utilisation", "value", "limit", "unit", "train", "speed_kmh"}) r[k] = o.governing[k];
      if (governing.is_null() || o.governing["utilisation"].get<double>() > governing["utilisation"].get<double>())
        governing = {{"name", b.name}, {"check", o.governing["check"]}, {"utilisation", o.governing["utilisation"]}};
    }
    (o.outcome == "pass" && status == 0 ? n_pass : o.outcome == "fail" ? n_fail : n_other)++;
    rows.push_back(r);
  }
  // PASS of the line: every bridge passed (each by its own rule, docs/campaign.md "summary.json"); a failing
  // check anywhere fails it; any bridge not passed otherwise (incomplete, unresolved, failed, not run) leaves it
  // incomplete.
  const std::string outcome = n_fail > 0 ? "fail" : n_other > 0 ? "incomplete" : "pass";
  return {{"schema", line_summary_schema},
          {"name", root.value("name", std::string())},
          {"outcome", outcome},
          {"passed", outcome == "pass"},
          {"n_bridges", bridges.size()},
          {"n_pass", n_pass},
          {"n_fail", n_fail},
          {"n_not_passed_otherwise", n_other},
          {"governing", governing},
          {"rule",
           "pass only if every bridge passes; fail if a check of any bridge fails; otherwise incomplete (a bridge "
           "incomplete, unresolved, whose run failed or that did not run)"},
          {"bridges", rows}};
}

std::string line_csv(const json& summary) {
  static const char* cols[] = {"name",  "chainage_km", "outcome", "exit_status", "governing_check", "utilisation",
                               "value", "limit",       "unit",    "train",       "speed_kmh",       "folder"};
  std::string out;
  for (const char* c : cols) out += std::string(out.empty() ? "" : ",") + c;
  out += "\n";
  for (const json& r : summary["bridges"]) {
    std::string line;
    for (const char* c : cols) line += std::string(line.empty() ? "" : ",") + csv_cell(r[c]);
    out += line + "\n";
  }
  return out;
}

namespace {

// Before any bridge of a line runs (a whole run or a shard): the options, every bridge validated, and DIR
// neither holding another line's bridges nor a campaign's store. Throws.
std::vector<LineBridge> prepare_line_run(const json& root, const RunOptions& opt, const ShardSpec* shard) {
  const std::filesystem::path dir(opt.output_dir);
  if (opt.output_dir.empty()) throw InputError("", "no output folder given, expected -o DIR");
  refuse_repair_without_resume(opt);
  if (!opt.junit_path.empty())
    throw InputError("--junit",
                     "found --junit with a line, expected none: each bridge's checks are in "
                     "DIR/bridges/<name>/summary.json, the line's in DIR/line_summary.json");
  std::vector<LineBridge> bridges = line_bridges(root, opt.base_dir);
  validate_line(bridges, opt);  // every bridge before any runs
  // A bridge's folder holding another campaign's results (the line changed since it ran) is refused before
  // any bridge runs, not found at that bridge with the line half run again.
  for (const LineBridge& b : bridges) {
    const std::filesystem::path held = dir / "bridges" / b.name / "campaign.json";
    if (!std::filesystem::exists(held.parent_path() / "results.sqlite") || !std::filesystem::exists(held)) continue;
    std::string old_hash;
    try {
      old_hash = parse_campaign(read_json_file(held.string()), opt.base_dir).hash;
    } catch (const std::exception&) {
      continue;  // the store itself decides (a damaged or foreign folder is refused there)
    }
    const std::string hash = parse_campaign(b.campaign, opt.base_dir).hash;
    if (old_hash != hash)
      throw InputError("-o", "found " + held.parent_path().string() + " holding another campaign (hash " + old_hash +
                                 ", bridge " + b.name + "'s is " + hash +
                                 "), expected this line's results or none: use another folder for a changed line");
  }
  if (std::filesystem::exists(dir / "results.sqlite"))
    throw InputError("-o", "found " + opt.output_dir + "/results.sqlite, a campaign's folder, expected a new folder or a line's");
  // A line's shard and its whole run never share a folder (each bridge's store would refuse it, bridge by bridge).
  if (shard && std::filesystem::exists(dir / "line_summary.json"))
    throw InputError("-o", "found " + opt.output_dir +
                               "/line_summary.json, a whole line's folder, expected a new folder or "
                               "this shard's (--shard " +
                               shard->label() + ")");
  if (!shard && is_line_shard(dir))
    throw InputError("-o", "found " + opt.output_dir +
                               "/line_shard.json, a line's shard folder, expected a new folder or a whole line's: merge "
                               "the shards with `viaduct merge`");
  return bridges;
}

// After the bridges ran (or were merged): DIR/line_summary.json and line.csv, the line printed; the exit status.
int finish_line(const json& root, const std::vector<LineBridge>& bridges, const std::vector<int>& statuses,
                const std::string& output_dir, bool quiet) {
  const std::filesystem::path dir(output_dir);
  const json summary = line_summary(root, bridges, statuses, output_dir);
  write_file_atomically(dir / "line_summary.json", summary.dump(1) + "\n");
  write_file_atomically(dir / "line.csv", line_csv(summary));
  if (!quiet) {
    std::printf("line %s: %s — %d of %zu bridges pass\n", printable(summary["name"].get<std::string>()).c_str(),
                summary["outcome"].get<std::string>().c_str(), summary["n_pass"].get<int>(), bridges.size());
    for (const json& r : summary["bridges"])
      std::printf("  %-20s km %-9s %-11s %s %s\n", r["name"].get<std::string>().c_str(),
                  format_number(r["chainage_km"].get<double>()).c_str(), r["outcome"].get<std::string>().c_str(),
                  r["governing_check"].is_string() ? printable(r["governing_check"].get<std::string>()).c_str() : "",
                  r["utilisation"].is_number() ? format_number(r["utilisation"].get<double>(), 3).c_str() : "");
    std::printf("  outputs in %s/ (line_summary.json, line.csv, bridges/<name>/)\n", output_dir.c_str());
  }
  for (int st : statuses)
    if (st == 3 || st < 0) return 3;
  return summary["passed"].get<bool>() ? 0 : 1;
}

}  // namespace

int run_line_bridge(const std::vector<LineBridge>& bridges, std::size_t i, const RunOptions& opt,
                    const std::function<int(const std::string&, int)>& after_bridge) {
  const LineBridge& b = bridges.at(i);
  RunOptions o = opt;
  o.output_dir = (std::filesystem::path(opt.output_dir) / "bridges" / b.name).string();
  if (!opt.quiet)
    std::fprintf(stderr, "viaduct run: line: bridge %zu of %zu, %s at km %s\n", i + 1, bridges.size(), b.name.c_str(),
                 format_number(b.chainage_km).c_str());
  const int status = run_whole_campaign_cli(b.campaign, o);
  return after_bridge ? after_bridge(o.output_dir, status) : status;
}

std::vector<std::size_t> longest_first(const std::vector<LineBridge>& bridges, const RunOptions& opt) {
  std::vector<double> cpu_s(bridges.size(), 0.0);
  for (std::size_t i = 0; i < bridges.size(); ++i)
    cpu_s[i] = plan_campaign(parse_campaign(bridges[i].campaign, opt.base_dir), 1, "", opt.block).cpu_s;
  std::vector<std::size_t> order(bridges.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cpu_s[a] > cpu_s[b]; });
  return order;
}

int run_line_cli(const json& root, const RunOptions& opt, const std::function<int(const std::string&, int)>& after_bridge,
                 const LineSchedule& schedule) {
  std::vector<LineBridge> bridges;
  const std::filesystem::path dir(opt.output_dir);
  try {
    bridges = prepare_line_run(root, opt, nullptr);
  } catch (...) {
    return exit_status_of_current_error("run");
  }
  std::vector<int> statuses(bridges.size(), -1);
  try {
    std::filesystem::create_directories(dir / "bridges");
    const OutputLock lock(dir);  // a second line run on this folder is refused; each bridge locks its own
    const auto run_one = [&](std::size_t i) { return run_line_bridge(bridges, i, opt, after_bridge); };
    if (schedule) {
      schedule(bridges, statuses, run_one);
    } else {
      for (std::size_t i = 0; i < bridges.size(); ++i) {
        statuses[i] = run_one(i);
        if (statuses[i] == 2) break;                             // a bridge's folder refused
        if (statuses[i] == 3 && stop_requested().load()) break;  // stopped: no further bridge starts
      }
    }
    for (const int status : statuses)
      if (status == 2) return 2;  // a bridge's folder refused: the line's files are left as they were
    return finish_line(root, bridges, statuses, opt.output_dir, opt.quiet);
  } catch (...) {
    return exit_status_of_current_error("run");
  }
}

bool is_line_shard(const std::filesystem::path& dir) { return std::filesystem::is_regular_file(dir / "line_shard.json"); }

int run_line_shard_cli(const json& root, const RunOptions& opt, const ShardSpec& shard) {
  std::vector<LineBridge> bridges;
  const std::filesystem::path dir(opt.output_dir);
  try {
    bridges = prepare_line_run(root, opt, &shard);
  } catch (...) {
    return exit_status_of_current_error("run");
  }
  try {
    std::filesystem::create_directories(dir / "bridges");
    const OutputLock lock(dir);
    // Written first: the folder is a line's shard from its first bridge on (a whole line's run refuses it).
    json rows = json::array();
    for (const LineBridge& b : bridges)
      rows.push_back({{"name", b.name},
                      {"chainage_km", b.chainage_km},
                      {"row", b.row},
                      {"campaign_hash", parse_campaign(b.campaign, opt.base_dir).hash}});
    const json held = {
        {"schema", line_shard_schema}, {"shard", shard.label()}, {"name", root.value("name", std::string())}, {"bridges", rows}};
    write_file_atomically(dir / "line_shard.json", held.dump(1) + "\n");
    int worst = 0;
    for (std::size_t i = 0; i < bridges.size(); ++i) {
      RunOptions o = opt;
      o.output_dir = (dir / "bridges" / bridges[i].name).string();
      if (!opt.quiet)
        std::fprintf(stderr, "viaduct run: line shard %s: bridge %zu of %zu, %s\n", shard.label().c_str(), i + 1, bridges.size(),
                     bridges[i].name.c_str());
      const int status = run_shard_cli(bridges[i].campaign, o, shard);
      if (status == 2) return 2;
      worst = std::max(worst, status);
      if (status == 3 && stop_requested().load()) break;
    }
    return worst;
  } catch (...) {
    return exit_status_of_current_error("run");
  }
}

int merge_line_cli(const std::vector<std::string>& dirs, const MergeOptions& opt,
                   const std::function<int(const std::string&, int)>& after_bridge) {
  std::vector<LineBridge> bridges;
  json line_root;
  try {
    if (opt.output_dir.empty()) throw InputError("-o", "no output folder given, expected -o OUT");
    if (!opt.junit_path.empty())
      throw InputError("--junit",
                       "found --junit with a line's shards, expected none (each bridge's checks are in its summary.json)");
    // Every shard's line_shard.json alike but for its shard, each i of one N once: checked before anything is written.
    std::vector<json> held;
    std::map<int, std::string> seen;
    int n = 0;
    for (const std::string& d : dirs) {
      const std::filesystem::path file = std::filesystem::path(d) / "line_shard.json";
      if (!std::filesystem::is_regular_file(file))
        throw InputError(d, "found no line_shard.json, expected the folder of `viaduct run LINE.json --shard i/N`");
      json h = read_json_file(file.string());
      if (!h.is_object() || h.value("schema", "") != line_shard_schema || !h["bridges"].is_array() || !h["shard"].is_string())
        throw InputError(file.string(), std::string("found no ") + line_shard_schema + " object, expected one");
      const ShardSpec spec = parse_shard(h["shard"].get<std::string>(), file.string() + " shard");
      if (n == 0) n = spec.count;
      if (spec.count != n)
        throw InputError(d, "found shard " + spec.label() + ", expected one of " + std::to_string(n) + " (as " + dirs[0] + ")");
      if (!seen.emplace(spec.index, d).second)
        throw InputError(d, "found shard " + spec.label() + " again (also " + seen[spec.index] + "), expected each once");
      if (!held.empty() && (h["bridges"] != held[0]["bridges"] || h["name"] != held[0]["name"]))
        throw InputError(d, "found the shard of another line (its bridges or their campaigns differ from " + dirs[0] +
                                "'s), expected shards of one line");
      held.push_back(std::move(h));
    }
    if (static_cast<int>(seen.size()) != n)
      throw InputError("DIR...", "found " + std::to_string(seen.size()) + " of the " + std::to_string(n) +
                                     " shards, expected every one (--shard 1/" + std::to_string(n) + " … " + std::to_string(n) +
                                     "/" + std::to_string(n) + ")");
    if (std::filesystem::exists(std::filesystem::path(opt.output_dir) / "line_summary.json"))
      throw StoreConflict(opt.output_dir + "/line_summary.json exists: merge into a new folder");
    // Every bridge's shards checked (whole, finished, of its campaign) and no bridge's OUT folder taken, before
    // the first bridge is merged: a refused merge leaves OUT as it was.
    for (const json& r : held[0]["bridges"]) {
      const std::string name = r["name"].get<std::string>();
      std::vector<std::string> parts;
      for (const std::string& d : dirs) parts.push_back((std::filesystem::path(d) / "bridges" / name).string());
      check_merge(parts);
      const std::filesystem::path into = std::filesystem::path(opt.output_dir) / "bridges" / name / "results.sqlite";
      if (std::filesystem::exists(into)) throw StoreConflict(into.string() + " exists: merge into a new folder");
    }
    line_root = {{"name", held[0]["name"]}};
    for (const json& r : held[0]["bridges"]) {
      LineBridge b;
      b.name = r["name"].get<std::string>();
      b.chainage_km = r["chainage_km"].get<double>();
      b.row = r["row"].get<std::string>();
      bridges.push_back(std::move(b));
    }
  } catch (...) {
    return exit_status_of_current_error("merge");
  }
  std::vector<int> statuses(bridges.size(), -1);
  try {
    const std::filesystem::path out(opt.output_dir);
    std::filesystem::create_directories(out / "bridges");
    const OutputLock lock(out);
    for (std::size_t i = 0; i < bridges.size(); ++i) {
      std::vector<std::string> parts;
      for (const std::string& d : dirs) parts.push_back((std::filesystem::path(d) / "bridges" / bridges[i].name).string());
      MergeOptions o = opt;
      o.output_dir = (out / "bridges" / bridges[i].name).string();
      int status = merge_cli(parts, o);
      if (after_bridge) status = after_bridge(o.output_dir, status);
      statuses[i] = status;
      if (status == 2) return 2;
      if (status == 3 && stop_requested().load()) break;
    }
    return finish_line(line_root, bridges, statuses, opt.output_dir, opt.quiet);
  } catch (...) {
    return exit_status_of_current_error("merge");
  }
}

}  // namespace viaduct::campaigns
