// Unit tests of the report's parts: encoding, CSV reading, number formatting, the document of a folder
// with missing fields, the HTML's self-containment.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "input/units.hpp"
#include "reports/document.hpp"
#include "reports/document_parts.hpp"
#include "reports/format.hpp"
#include "reports/html.hpp"
#include "reports/plotting.hpp"
#include "reports/run_folder.hpp"

namespace fs = std::filesystem;
using namespace viaduct::reports;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("viaduct-report-unit-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
}  // namespace

TEST_CASE("base64 encodes the RFC 4648 test vectors", "[reports][html]") {
  CHECK(base64_encode("") == "");
  CHECK(base64_encode("f") == "Zg==");
  CHECK(base64_encode("fo") == "Zm8=");
  CHECK(base64_encode("foo") == "Zm9v");
  CHECK(base64_encode("foob") == "Zm9vYg==");
  CHECK(base64_encode("fooba") == "Zm9vYmE=");
  CHECK(base64_encode("foobar") == "Zm9vYmFy");
  CHECK(base64_encode(std::string("\xff\x00\x80", 3)) == "/wCA");
}

TEST_CASE("CSV cells keep quoted commas, quotes and blank cells", "[reports][csv]") {
  const CsvTable t = parse_csv("a,b,c\n1,\"x,y\",\n\"say \"\"hi\"\"\",2.5,3\n");
  REQUIRE(t.header == std::vector<std::string>{"a", "b", "c"});
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0] == std::vector<std::string>{"1", "x,y", ""});
  CHECK(t.rows[1][0] == "say \"hi\"");
  const auto b = t.numbers("b");
  CHECK(std::isnan(b[0]));
  CHECK(b[1] == 2.5);
  CHECK(t.numbers("missing").empty());
}

TEST_CASE("Numbers print to four significant digits, counts whole, units as written", "[reports][format]") {
  CHECK(fmt(2.91316554804199) == "2.913");
  CHECK(fmt(nlohmann::json(11277)) == "11277");
  CHECK(fmt(nlohmann::json(nullptr)) == "—");
  CHECK(fmt_percent(0.8323330137262828) == "83.2 %");
  CHECK(pretty_unit("m/s^2") == "m/s²");
  CHECK(pretty_unit("N*m") == "N·m");
  CHECK(get(nlohmann::json::array(), "x").is_null());
  // Issue 38: one spelling for every human-facing unit, the store's "m/s2" too; prose as well.
  CHECK(pretty_unit("m/s2") == "m/s²");
  CHECK(viaduct::unit_text("m/s^2") == "m/s²");
  CHECK(viaduct::units_in_text("reads 3.1 m/s^2 against 3.5 m/s2; 2 m/s2x stays") ==
        "reads 3.1 m/s² against 3.5 m/s²; 2 m/s2x stays");
}

TEST_CASE("A check not made prints no limit 0 and no zero utilisation", "[reports][format]") {
  // Issue 38: speed_range not_checked (no line speed) printed "limit 0, 0.0 %".
  using viaduct::reports::detail::limit_cell;
  using viaduct::reports::detail::utilisation_cell;
  const nlohmann::json not_checked = {
      {"id", "speed_range"}, {"status", "not_checked"}, {"value", 300.0}, {"limit", 0.0}, {"utilisation", 0.0}};
  CHECK(limit_cell(not_checked) == "—");
  CHECK(utilisation_cell(not_checked) == "—");
  const nlohmann::json comfort = {{"status", "not_checked"}, {"value", nullptr}, {"limit", 1.0}, {"utilisation", nullptr}};
  CHECK(limit_cell(comfort, " *") == "1 *");  // a limit that applies is printed
  CHECK(utilisation_cell(comfort) == "—");
  const nlohmann::json pass = {{"status", "pass"}, {"value", 2.1}, {"limit", 3.5}, {"utilisation", 0.6}};
  CHECK(limit_cell(pass) == "3.5");
  CHECK(utilisation_cell(pass) == "60.0 %");
}

TEST_CASE("A folder without summary.json is refused, one with a bare summary is reported with notes", "[reports][folder]") {
  const fs::path d = fresh_dir("bare");
  CHECK_THROWS_AS(read_run_folder(d), ReportInputError);
  CHECK_THROWS_AS(read_run_folder(d / "nope"), ReportInputError);
  write(d / "summary.json", R"({"schema": "viaduct-summary/1", "verdicts": [{"id": "deck_acceleration", "value": "oops"}]})");
  const RunFolder f = read_run_folder(d);
  CHECK(f.kind == FolderKind::campaign);
  CHECK_FALSE(f.missing.empty());
  const Document doc = build_document(f, {});
  CHECK_FALSE(doc.missing.empty());
  const std::string html = render_html(doc, {}, "no plots");
  CHECK(html.find("Not available") != std::string::npos);
  CHECK(html.find("deck_acceleration") != std::string::npos);  // the malformed verdict is still listed
}

TEST_CASE("The HTML holds its figures as data URIs and escapes text", "[reports][html]") {
  // Aggregates, not `s = "literal"`: GCC 12 warns -Wrestrict falsely on that assignment (PR 105329).
  Document doc{"a <b> & c", "footer", {}, {}, {}};
  Block fig{Block::Type::figure, 2, false, "", "fig-x", "x", {}, {}, {}, {}, nullptr, {}};
  doc.blocks.push_back(fig);
  const std::string html = render_html(doc, {{"fig-x", std::string("\x89PNG", 4)}});
  CHECK(html.find("<title>a &lt;b&gt; &amp; c</title>") != std::string::npos);
  CHECK(html.find("src=\"data:image/png;base64,iVBORw==\"") != std::string::npos);
  CHECK(html.find("http") == std::string::npos);
}

TEST_CASE("A table cell's long word may break anywhere, its short words and the result column wrap as text", "[reports][html]") {
  // Issue 41: a 1 000-character JSON value in the appendix's meta table, and a nowrap result column holding
  // a sentence, made the tables 1 950 px wide at A4's 717; the printed page was cut at its margin.
  Document doc{"t", "footer", {}, {}, {}};
  const std::string json_value = "{\"build\":\"Release\",\"date_utc\":\"2026-12-24T15:44:49Z\",\"host\":\"vm\"}";
  Block table{Block::Type::table, 2,  false,   "", "tab-x", "", {"item", "value"}, {{"last_run", json_value + " & more"}},
              {"pass"},           {}, nullptr, {}};
  doc.blocks.push_back(table);
  const std::string html = render_html(doc, {});
  CHECK(html.find("<td>last_run</td><td class=\"result\"><span class=\"long\">{&quot;build&quot;:&quot;Release&quot;,") !=
        std::string::npos);
  CHECK(html.find("host&quot;:&quot;vm&quot;}</span> &amp; more</td>") != std::string::npos);
  CHECK(html.find(".long{overflow-wrap:anywhere}") != std::string::npos);
  CHECK(html.find("nowrap") == std::string::npos);
}

TEST_CASE("Every figure legend sits outside the axes, never over the data (plots.py)", "[reports][plots]") {
  // Issue 38: "upper left" legends covered the failing peaks. The script draws one- and two-column figures
  // with a peak in the top left corner and asserts no legend overlaps any axes nor leaves the figure.
  const std::string src = VIADUCT_SOURCE_DIR;
  const std::string cmd = "/usr/bin/python3 " + src + "/tests/reports/legends_outside_axes.py " + src + "/reports/plots.py";
  CHECK(std::system(cmd.c_str()) == 0);
}

TEST_CASE("A figure's file name is one file in its folder whatever names its id holds", "[reports][hostile]") {
  using viaduct::reports::figure_file_name;
  CHECK(figure_file_name("fig-mc-ice2") == "fig-mc-ice2.png");  // the ids of plain names are unchanged
  CHECK(figure_file_name("fig-mc-../../etc/x") == "fig-mc-%2E%2E%2F%2E%2E%2Fetc%2Fx.png");
  CHECK(figure_file_name("fig-mc-Skidträsk $x$") == "fig-mc-Skidtr%C3%A4sk%20%24x%24.png");
}

TEST_CASE("A table row's link is its last cell's, escaped, and only where given", "[reports][html]") {
  // The line report's bridges link their own reports (reports/line_report.hpp); other tables link nothing.
  Document doc{"t", "footer", {}, {}, {}};
  Block table{Block::Type::table,
              2,
              false,
              "",
              "tab-l",
              "",
              {"bridge", "report"},
              {{"A", "a"}, {"B", "b"}},
              {},
              {},
              nullptr,
              {"bridges/A&B/report.html", ""}};
  doc.blocks.push_back(table);
  const std::string html = render_html(doc, {});
  CHECK(html.find("<tr><td>A</td><td><a href=\"bridges/A&amp;B/report.html\">a</a></td></tr>") != std::string::npos);
  CHECK(html.find("<tr><td>B</td><td>b</td></tr>") != std::string::npos);
}

TEST_CASE("A viaduct's screening is drawn per deck from summary.json screening.decks", "[reports][viaduct]") {
  // Issue 39: the report read only the top-level screening and said "no screening" for a viaduct.
  const fs::path d = fresh_dir("viaduct-screening");
  const nlohmann::json deck1 = {
      {"deck", 1},
      {"continuous", false},
      {"figure_6_10",
       {{"n0_hz", 4.104}, {"span_m", 25.0}, {"lower_limit_hz", 3.2}, {"upper_limit_hz", 8.95}, {"position", "within"}}},
      {"line_speed_kmh", 200.0},
      {"figure_6_9", {{"decision", "required"}, {"reason", "MARKER-DECK-1"}, {"path", {"V > 200"}}, {"clause", "6.4.4"}}}};
  nlohmann::json deck2 = deck1;
  deck2["deck"] = 2;
  deck2["figure_6_10"]["n0_hz"] = 6.41;
  deck2["figure_6_10"]["span_m"] = 20.0;
  deck2["figure_6_9"]["reason"] = "MARKER-DECK-2";
  const nlohmann::json summary = {
      {"schema", "viaduct-summary/1"}, {"screening", {{"decks", {deck1, deck2}}}}, {"groups", {{{"speeds_kmh", {200, 266}}}}}};
  write(d / "summary.json", summary.dump());
  const Document doc = build_document(read_run_folder(d), {});
  for (const std::string& m : doc.missing) CHECK(m.find("no screening") == std::string::npos);
  const Block* fig = nullptr;
  const Block* table = nullptr;
  const Block* resonances = nullptr;
  for (const Block& b : doc.blocks) {
    if (b.id == "fig-screening") fig = &b;
    if (b.id == "screening") table = &b;
    if (b.id == "resonances") resonances = &b;
  }
  REQUIRE(fig);
  const nlohmann::json& points = fig->spec["panels"][0]["series"][2];
  CHECK(points["x"] == nlohmann::json({25.0, 20.0}));  // each deck's own span and n0
  CHECK(points["y"] == nlohmann::json({4.104, 6.41}));
  REQUIRE(table);
  int rows = 0;
  for (const auto& r : table->rows) {
    rows += r[0] == "deck 1: span L, n0" && r[1] == "25 m, 4.104 Hz";
    rows += r[0] == "deck 2: span L, n0" && r[1] == "20 m, 6.41 Hz";
    rows += r[0] == "deck 2: dynamic analysis" && r[1].find("MARKER-DECK-2") != std::string::npos;
  }
  CHECK(rows == 3);
  // Each deck's resonances from its own n0 (HSLM-A1, D = 18 m): deck 1 at 4.104 × 18 × 3.6 = 265.9 km/h
  // (i = 1), deck 2 at 6.41 × 18/2 × 3.6 = 207.7 km/h (i = 2).
  REQUIRE(resonances);
  bool deck1_a1 = false, deck2_a1 = false;
  for (const auto& r : resonances->rows) {
    deck1_a1 = deck1_a1 || (r[0] == "deck 1: HSLM-A1" && r[2] == "1" && r[3] == "265.9");
    deck2_a1 = deck2_a1 || (r[0] == "deck 2: HSLM-A1" && r[2] == "2" && r[3] == "207.7");
  }
  CHECK(deck1_a1);
  CHECK(deck2_a1);
}

TEST_CASE("A viaduct's track continuity: each deck's peak in the chain and alone, as stored", "[reports][viaduct]") {
  const fs::path d = fresh_dir("viaduct-continuity");
  const nlohmann::json deck = {{"deck", 1},
                               {"case", "hslm/bogies/smooth/250kmh/r0"},
                               {"in_chain", {{"deck_acceleration_ms2", 1.97002}, {"x_m", 12.5}}},
                               {"alone", {{"deck_acceleration_ms2", 1.9615}, {"x_m", 12.5}}},
                               {"ratio_in_chain_to_alone", 1.00434},
                               {"status", "info"}};
  const nlohmann::json summary = {{"schema", "viaduct-summary/1"},
                                  {"screening", {{"decks", nlohmann::json::array()}}},
                                  {"cells", nlohmann::json::array()},
                                  {"groups", nlohmann::json::array()},
                                  {"track_continuity", {{"status", "info"}, {"note", "MARKER-NOTE"}, {"decks", {deck}}}}};
  write(d / "summary.json", summary.dump());
  const Document doc = build_document(read_run_folder(d), {});
  const Block* table = nullptr;
  for (const Block& b : doc.blocks)
    if (b.id == "track-continuity") table = &b;
  REQUIRE(table);
  REQUIRE(table->rows.size() == 1);
  CHECK(table->rows[0] ==
        std::vector<std::string>{"1", "hslm/bogies/smooth/250kmh/r0", "1.97", "12.5", "1.962", "12.5", "1.004", "info"});
  // A summary of an older viaduct without it: said, not made up.
  nlohmann::json older = summary;
  older.erase("track_continuity");
  write(d / "summary.json", older.dump());
  const Document od = build_document(read_run_folder(d), {});
  bool said = false;
  for (const std::string& m : od.missing) said = said || m.find("summary.json track_continuity") != std::string::npos;
  CHECK(said);
}

TEST_CASE("A deck's bearing uplift: the permanent reaction against the traffic's smallest, as stored", "[reports][viaduct]") {
  const fs::path d = fresh_dir("bearing-uplift");
  const nlohmann::json up = {{"permanent_reaction_N", 3001909.4},
                             {"traffic_min_N", -79397.4},
                             {"traffic_min_from", "moving_forces/ICE2 (design minimum)"},
                             {"net_min_N", 2922512.0},
                             {"uplift", false}};
  const nlohmann::json deck = {{"deck", 1},
                               {"Phi", 1.1},
                               {"determinant_length_m", 36.0},
                               {"alpha", 1.0},
                               {"load_models", {"LM71"}},
                               {"sections", nlohmann::json::array()},
                               {"supports", {{{"x_m", 0.0}, {"bearing_uplift", up}, {"design", nullptr}}}}};
  const nlohmann::json summary = {{"schema", "viaduct-summary/1"},
                                  {"cells", nlohmann::json::array()},
                                  {"groups", nlohmann::json::array()},
                                  {"design_load_effects", {{"note", "n"}, {"decks", {deck}}}}};
  write(d / "summary.json", summary.dump());
  const Document doc = build_document(read_run_folder(d), {});
  const Block* table = nullptr;
  for (const Block& b : doc.blocks)
    if (b.id == "bearing-uplift-1") table = &b;
  REQUIRE(table);
  REQUIRE(table->rows.size() == 1);
  CHECK(table->rows[0] == std::vector<std::string>{"0", "3002", "-79.4", "moving_forces/ICE2 (design minimum)", "2923", "no"});
}

namespace {
// The bridge table's rows whose key holds `word`, as "key = value".
std::vector<std::string> bridge_rows_with(const Document& doc, const std::string& word) {
  std::vector<std::string> out;
  for (const Block& b : doc.blocks)
    if (b.id == "bridge")
      for (const auto& r : b.rows)
        if (r[0].find(word) != std::string::npos) out.push_back(r[0] + " = " + r[1]);
  return out;
}
}  // namespace

TEST_CASE("The bridge table shows n_T and the first lateral frequency where the deck has them", "[reports][torsion]") {
  // Issue 40: the table showed n0 and n3 only; the torsional and lateral frequencies are summary.json's.
  const fs::path d = fresh_dir("torsion-bridge-table");
  nlohmann::json summary = {{"schema", "viaduct-summary/1"},
                            {"cells", nlohmann::json::array()},
                            {"groups", nlohmann::json::array()},
                            {"bridge", {{"n0_hz", 4.5}, {"n3_hz", 40.5}, {"acceleration_cutoff_hz", 40.5}}}};
  write(d / "campaign.json", R"({"bridge": {"spans_m": [25.0]}})");  // the inputs chapter needs the campaign
  // A planar deck: no row beyond bending.
  write(d / "summary.json", summary.dump());
  const Document planar = build_document(read_run_folder(d), {});
  CHECK(bridge_rows_with(planar, "n0 (first").size() == 1);  // the table is there
  CHECK(bridge_rows_with(planar, "torsion").empty());
  CHECK(bridge_rows_with(planar, "lateral").empty());
  // One deck with torsion and EI_lateral_Nm2.
  summary["bridge"]["n3_torsion_hz"] = 51.25;
  summary["screening"] = {{"torsional_frequency_hz", 7.125}};
  summary["lateral"] = {{"decks", {{{"deck", 1}, {"first_lateral_frequency_hz", 3.375}}}}};
  write(d / "summary.json", summary.dump());
  const Document one = build_document(read_run_folder(d), {});
  CHECK(bridge_rows_with(one, "torsional") ==
        std::vector<std::string>{"n3 of torsion (third torsional frequency, in the cut-off) = 51.25 Hz",
                                 "n_T (first torsional frequency) = 7.125 Hz"});
  CHECK(bridge_rows_with(one, "lateral") == std::vector<std::string>{"first lateral frequency = 3.375 Hz"});
  // A viaduct: each deck's own, from screening.decks and lateral.decks.
  summary["screening"] = {
      {"decks", {{{"deck", 1}, {"torsional_frequency_hz", 7.125}}, {{"deck", 2}, {"torsional_frequency_hz", 9.5}}}}};
  summary["lateral"] = {
      {"decks", {{{"deck", 1}, {"first_lateral_frequency_hz", 3.375}}, {{"deck", 2}, {"first_lateral_frequency_hz", 4.25}}}}};
  summary["bridge"].erase("n3_torsion_hz");
  write(d / "summary.json", summary.dump());
  const Document via = build_document(read_run_folder(d), {});
  CHECK(bridge_rows_with(via, "n_T") == std::vector<std::string>{"deck 1: n_T (first torsional frequency, deck alone) = 7.125 Hz",
                                                                 "deck 2: n_T (first torsional frequency, deck alone) = 9.5 Hz"});
  CHECK(bridge_rows_with(via, "lateral") == std::vector<std::string>{"deck 1: first lateral frequency (deck alone) = 3.375 Hz",
                                                                     "deck 2: first lateral frequency (deck alone) = 4.25 Hz"});
}
