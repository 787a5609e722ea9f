#include "reports/run_folder.hpp"

#include "campaigns/store/store.hpp"

#include <sqlite3.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace viaduct::reports {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::optional<std::string> read_text(const fs::path& p) {
  // Regular files only: a FIFO named summary.json hung the report, /dev/zero behind a link would fill memory.
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// results.sqlite, read-only: meta, the number of cases, and the stored history of one case if any.
struct Sqlite {
  sqlite3* db = nullptr;
  explicit Sqlite(const fs::path& p) {
    if (sqlite3_open_v2(p.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      db = nullptr;
      throw std::runtime_error(msg);
    }
    sqlite3_busy_timeout(db, 5000);
  }
  ~Sqlite() { sqlite3_close(db); }
  Sqlite(const Sqlite&) = delete;
  Sqlite& operator=(const Sqlite&) = delete;
  // Rows of a query with up to two text columns; throws on an SQL error (a missing table, say).
  std::vector<std::pair<std::string, std::string>> query(const std::string& sql, const std::string& arg = "") const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) throw std::runtime_error(sqlite3_errmsg(db));
    if (!arg.empty()) sqlite3_bind_text(s, 1, arg.c_str(), static_cast<int>(arg.size()), SQLITE_TRANSIENT);
    std::vector<std::pair<std::string, std::string>> out;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      auto col = [&](int i) {
        const unsigned char* t = sqlite3_column_text(s, i);
        return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
      };
      out.emplace_back(col(0), sqlite3_column_count(s) > 1 ? col(1) : std::string());
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db));
    return out;
  }
};

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k);
  return -1;
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const int c = column(name);
  std::vector<double> v;
  if (c < 0) return v;
  for (const auto& r : rows) {
    double x = std::numeric_limits<double>::quiet_NaN();
    if (static_cast<std::size_t>(c) < r.size() && !r[c].empty()) {
      try {
        std::size_t used = 0;
        x = std::stod(r[c], &used);
        if (used != r[c].size()) x = std::numeric_limits<double>::quiet_NaN();
      } catch (const std::exception&) {
      }
    }
    v.push_back(x);
  }
  return v;
}

CsvTable parse_csv(const std::string& text) {
  CsvTable t;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (t.header.empty()) t.header = row;
    else t.rows.push_back(row);
    row.clear();
    any = false;
  };
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char ch = text[k];
    if (quoted) {
      if (ch == '"' && k + 1 < text.size() && text[k + 1] == '"') {
        cell += '"';
        ++k;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cell += ch;
      }
      continue;
    }
    if (ch == '"') {
      quoted = true;
      any = true;
    } else if (ch == ',') {
      row.push_back(cell);
      cell.clear();
      any = true;
    } else if (ch == '\n') {
      end_row();
    } else if (ch != '\r') {
      cell += ch;
      any = true;
    }
  }
  if (any || !cell.empty()) end_row();
  return t;
}

namespace {

// summary.json, strictly: present, JSON, an object.
json read_summary(const fs::path& dir) {
  const auto summary_text = read_text(dir / "summary.json");
  std::error_code ec;
  if (!summary_text && fs::exists(dir / "summary.json", ec))
    throw ReportInputError((dir / "summary.json").string() + ": not a regular file (expected the summary a run writes)");
  if (!summary_text)
    throw ReportInputError((dir / "summary.json").string() + ": not found (run `viaduct run CAMPAIGN.json -o " + dir.string() +
                           "` or `viaduct simulate` first)");
  json summary;
  try {
    summary = json::parse(*summary_text);
  } catch (const json::exception& e) {
    throw ReportInputError((dir / "summary.json").string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!summary.is_object()) throw ReportInputError((dir / "summary.json").string() + ": expected a JSON object");
  return summary;
}

// A passage's folder (viaduct simulate): its histories and, if there, its model.
void read_passage_files(const fs::path& dir, RunFolder& f) {
  if (const auto h = read_text(dir / "history.csv")) f.history = parse_csv(*h);
  else f.missing.push_back("history.csv (the passage's time histories): not found, no time-history plots");
  if (const auto m = read_text(dir / "model.json")) {
    try {
      f.model = json::parse(*m);
    } catch (const json::exception&) {
      f.missing.push_back("model.json: not valid JSON");
    }
  } else {
    f.missing.push_back(
        "model.json (the passage's input): not in the folder (`viaduct simulate` does not copy it), "
        "so the inputs section shows only what summary.json records");
  }
}

// The store of a campaign's folder: its meta (and the campaign, if campaign.json gave none), the number
// of stored cases and the governing case's history. A damaged or unreadable store is named, not read.
void read_store(const fs::path& dir, RunFolder& f) {
  try {
    Sqlite db(dir / "results.sqlite");
    // A damaged store (structure or a row's checksum) is named in the report, not read (issue 18).
    // Refused, as `viaduct run --resume` refuses it (issue 38: tampered tidy rows reached the report's
    // reader through the store): the damage names the table and the row.
    if (const std::string damage = campaigns::store_damage(dir / "results.sqlite"); !damage.empty())
      throw ReportInputError((dir / "results.sqlite").string() + " is damaged (" + damage.substr(0, 300) +
                             "): its results cannot be trusted and no report is written; repair it with `viaduct run "
                             "CAMPAIGN.json -o DIR --resume --repair`, or start the campaign afresh in another folder");
    for (const auto& [k, v] : db.query("SELECT key, value FROM meta")) {
      if (k != "campaign") {
        f.store_meta[k] = v;
      } else if (f.campaign.is_null()) {
        try {
          f.campaign = json::parse(v);
          f.campaign_source = "results.sqlite";
        } catch (const json::exception&) {
        }
      }
    }
    const auto n = db.query("SELECT COUNT(*) FROM cases");
    if (!n.empty()) f.n_stored_cases = static_cast<std::size_t>(std::stoull(n[0].first));
    // The governing case's history, if the run kept histories (outputs.keep_histories).
    const json& gov = summary_governing_case(f.summary);
    if (gov.is_string()) {
      const auto h = db.query("SELECT key, csv FROM histories WHERE key = ?", gov.get<std::string>());
      if (!h.empty()) {
        f.history = parse_csv(h[0].second);
        f.history_case = h[0].first;
      }
    }
  } catch (const ReportInputError&) {
    throw;
  } catch (const std::exception& e) {
    f.missing.push_back(std::string("results.sqlite: could not be read (") + e.what() + ")");
  }
}

// A campaign's folder: the normalised campaign, cases.csv and the store.
void read_campaign_files(const fs::path& dir, RunFolder& f) {
  if (const auto c = read_text(dir / "campaign.json")) {
    try {
      f.campaign = json::parse(*c);
      f.campaign_source = "campaign.json";
    } catch (const json::exception&) {
      f.missing.push_back("campaign.json: not valid JSON");
    }
  }
  if (const auto c = read_text(dir / "cases.csv")) f.cases = parse_csv(*c);
  else f.missing.push_back("cases.csv (per-case rows and seeds): not found");
  if (f.files.count("results.sqlite")) read_store(dir, f);
  else f.missing.push_back("results.sqlite (the store): not found");
  if (f.campaign.is_null())
    f.missing.push_back(
        "the normalised campaign (campaign.json or results.sqlite meta): not found, so the inputs "
        "section is empty");
}

}  // namespace

RunFolder read_run_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw ReportInputError(dir.string() + ": not a folder (expected the -o DIR of viaduct run or simulate)");
  RunFolder f;
  f.dir = dir;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec)) f.files[e.path().filename().string()] = e.file_size(ec);
  f.summary = read_summary(dir);
  // A campaign's summary has a schema "viaduct-summary/…" or cells/verdicts; a passage's has "analysis"/"sections".
  const bool campaign_like = (f.summary.contains("schema") && f.summary["schema"].is_string() &&
                              f.summary["schema"].get<std::string>().rfind("viaduct-summary", 0) == 0) ||
                             f.summary.contains("cells") || f.summary.contains("verdicts") || f.files.count("results.sqlite");
  f.kind = campaign_like ? FolderKind::campaign : FolderKind::passage;
  if (f.kind == FolderKind::passage) read_passage_files(dir, f);
  else read_campaign_files(dir, f);
  return f;
}

const json& summary_governing_case(const json& summary) {
  static const json null_value;
  if (!summary.is_object()) return null_value;
  const auto g = summary.find("governing");
  if (g == summary.end() || !g->is_object()) return null_value;
  const auto o = g->find("overall");
  if (o == g->end() || !o->is_object()) return null_value;
  const auto c = o->find("case");
  return c == o->end() ? null_value : *c;
}

}  // namespace viaduct::reports
