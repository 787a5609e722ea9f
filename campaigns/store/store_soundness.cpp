#include "campaigns/store/store.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <set>

#include "campaigns/store/store_rows.hpp"
#include "engine/build_info.hpp"
#include "input/output_safety.hpp"

// A store's soundness: every row against its checksum and the tidy tables against the records (damage),
// a file that is not this campaign's store or not a store at all (refused), and the repair that keeps
// the sound rows of a damaged store.
namespace viaduct::campaigns {

using namespace store_rows;

namespace store_rows {

// The metrics table read in case order beside the cases (damage_of): each case's tidy rows must be the
// ones its checksummed record gives (campaigns/cases/case_metrics.hpp names), value for value, and carry their
// own checksum where the store has the column (viaduct-results/3; a /2 store is checked against the
// records alone).
class TidyCursor {
 public:
  explicit TidyCursor(sqlite3* db)
      : with_sum_(has_checksum_column(db, "metrics")),
        q_(db, std::string("SELECT case_id, metric, location, value, unit") + (with_sum_ ? ", checksum" : "") +
                   " FROM metrics ORDER BY case_id, metric, location") {
    next();
  }
  // The rows of case `index` against its record (nullptr: the record is damaged, its rows are skipped);
  // rows of a case_id below `index` that no case had are damage too.
  template <class Note>
  void check_case(long long index, const std::string& key, const std::vector<std::pair<std::string, double>>* record,
                  Note&& note) {
    while (row_ && id() < index) {
      note("table metrics, row (case_id " + std::to_string(id()) + ", " + text(1) + ", " + text(2) + "): no such case");
      next();
    }
    if (!record) {
      while (row_ && id() == index) next();
      return;
    }
    struct Expected {
      std::string metric, location, unit;
      double value;
    };
    std::vector<Expected> want;
    for (const auto& [name, value] : *record) {
      const MetricName m = split_metric(name);
      want.push_back({m.metric, m.location, m.unit, value});
    }
    std::sort(want.begin(), want.end(), [](const Expected& a, const Expected& b) {
      return std::tie(a.metric, a.location) < std::tie(b.metric, b.location);
    });
    const std::string row_of_case = "table metrics, row (case " + key + ", ";
    std::size_t k = 0;
    while (k < want.size() || (row_ && id() == index)) {
      const bool have = row_ && id() == index;
      const int cmp = !have ? 1 : k == want.size() ? -1 : compare(want[k]);
      if (cmp < 0) {
        note(row_of_case + text(1) + ", " + text(2) + "): not in the case's record");
        next();
      } else if (cmp > 0) {
        note(row_of_case + want[k].metric + ", " + want[k].location + "): missing");
        ++k;
      } else {
        const Expected& e = want[k];
        const bool finite = std::isfinite(e.value);
        const bool null = sqlite3_column_type(q_.s, 3) == SQLITE_NULL;
        const bool same = (finite ? !null && sqlite3_column_double(q_.s, 3) == e.value : null) && text(4) == e.unit;
        if (with_sum_ && stored_row_checksum(q_, 5) != text(5))  // the row as stored against its own sum
          note(row_of_case + e.metric + ", " + e.location + "): wrong checksum");
        else if (!same) note(row_of_case + e.metric + ", " + e.location + "): value differs from the case's record");
        next();
        ++k;
      }
    }
  }

 private:
  bool with_sum_;
  Statement q_;
  bool row_ = false;
  void next() {
    const int rc = sqlite3_step(q_.s);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
      throw std::runtime_error(std::string("reading the metrics table: ") + sqlite3_errstr(rc));
    row_ = rc == SQLITE_ROW;
  }
  long long id() const { return sqlite3_column_int64(q_.s, 0); }
  std::string text(int i) const { return q_.column_text(i); }
  int compare(const auto& e) const {
    if (const int c = text(1).compare(e.metric); c != 0) return c < 0 ? -1 : 1;
    if (const int c = text(2).compare(e.location); c != 0) return c < 0 ? -1 : 1;
    return 0;
  }
};

// "" for a sound store, else what is wrong: SQLite's structure check, then every row's checksum. A file
// without the cases table holds no result (a run killed while it created the store, before its first
// commit): nothing in it to distrust, the schema is created in it as in a new one.
std::string damage_of(sqlite3* db) {
  std::string verdict;
  char* err = nullptr;
  const int rc = sqlite3_exec(
      db, "PRAGMA quick_check;",
      [](void* out, int n, char** values, char**) {
        if (n > 0 && values[0]) *static_cast<std::string*>(out) += std::string(values[0]) + " ";
        return 0;
      },
      &verdict, &err);
  const std::string msg = rc != SQLITE_OK ? (err ? err : "unknown error") : verdict;
  sqlite3_free(err);
  if (rc != SQLITE_OK || verdict != "ok ") return "SQLite quick_check: " + msg.substr(0, 200);
  try {
    if (!has_table(db, "cases")) return "";
    std::size_t bad = 0;
    std::string first;
    // The tidy rows (issue 38), named by table and row: each against its case's record, merged in case
    // order (a changed value, a removed or an added row), and against its own checksum in a /3 store.
    std::size_t tidy_bad = 0;
    std::string tidy_first;
    auto tidy_note = [&](const std::string& what) {
      if (tidy_bad++ == 0) tidy_first = what;
    };
    std::optional<TidyCursor> tidy;
    if (has_table(db, "metrics")) tidy.emplace(db);
    {
      Statement q(db, std::string("SELECT ") + row_columns + " FROM cases ORDER BY idx");
      int rc_step;
      while ((rc_step = sqlite3_step(q.s)) == SQLITE_ROW) {
        const StoredRow row = row_of(q);
        if (!row.checksum_ok && bad++ == 0) first = q.column_text(1);
        if (tidy) tidy->check_case(row.result.index, row.result.key, row.checksum_ok ? &row.result.metrics : nullptr, tidy_note);
      }
      if (rc_step != SQLITE_DONE) return std::string("reading the cases: ") + sqlite3_errmsg(db);
      if (tidy) tidy->check_case(std::numeric_limits<long long>::max(), "", nullptr, tidy_note);  // rows of no case
    }
    if (has_table(db, "histories")) {
      Statement q(db, "SELECT key, csv, checksum FROM histories");
      while (sqlite3_step(q.s) == SQLITE_ROW)
        if (history_checksum(q.column_text(0), q.column_text(1)) != q.column_text(2) && bad++ == 0)
          first = "history of " + q.column_text(0);
    }
    for (const TidyTable& t : sealed_tables) {
      if (!has_table(db, t.name) || !has_checksum_column(db, t.name)) continue;  // a /2 store's: no checksums
      Statement q(db, std::string("SELECT ") + t.columns + ", checksum FROM " + t.name + " ORDER BY rowid");
      const int n = column_count(t.columns);
      while (sqlite3_step(q.s) == SQLITE_ROW)
        if (stored_row_checksum(q, n) != q.column_text(n)) {
          std::string row = q.column_text(0);
          for (int k = 1; k < t.key_columns; ++k) row += ", " + q.column_text(k);
          tidy_note(std::string("table ") + t.name + ", row " + row + ": wrong checksum");
        }
    }
    std::string damage;
    if (bad > 0) damage = std::to_string(bad) + " row" + (bad == 1 ? "" : "s") + " with a wrong checksum, the first " + first;
    if (tidy_bad > 0)
      damage += (damage.empty() ? "" : "; ") + std::to_string(tidy_bad) + " tidy row" + (tidy_bad == 1 ? "" : "s") +
                " damaged, the first in " + tidy_first;
    if (!damage.empty()) return damage;
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A store of another campaign, or of another schema, is refused (StoreConflict); "" (unreadable) passes.
void refuse_foreign(const std::filesystem::path& file, const std::string& hash, const std::string& schema,
                    const Campaign& campaign) {
  if (!schema.empty() && schema != results_schema)
    throw StoreConflict(file.string() + " was written by another version of Viaduct (" + schema + ", this one writes " +
                        results_schema +
                        (schema == "viaduct-results/2" ? ", which also checksums the tidy tables; the old store stays readable "
                                                         "by `viaduct report` and viaduct.load()"
                                                       : "") +
                        "): use another output folder");
  if (!hash.empty() && hash != campaign.hash)
    throw StoreConflict(file.string() + " holds the results of another campaign (hash " + hash + ", this one " + campaign.hash +
                        "): use another output folder, results are never mixed");
}

// A store file opened read-only, closed on scope exit.
struct ReadOnlyStore {
  sqlite3* db = nullptr;
  explicit ReadOnlyStore(const std::filesystem::path& file) {
    if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      throw std::runtime_error("cannot read " + file.string() + ": " + msg);
    }
    sqlite3_busy_timeout(db, 10000);
  }
  ~ReadOnlyStore() { sqlite3_close(db); }
  ReadOnlyStore(const ReadOnlyStore&) = delete;
  ReadOnlyStore& operator=(const ReadOnlyStore&) = delete;
  std::string meta(const std::string& key) const {
    try {
      Statement q(db, "SELECT value FROM meta WHERE key = ?");
      q.text(1, key);
      return sqlite3_step(q.s) == SQLITE_ROW ? q.column_text(0) : "";
    } catch (const std::exception&) {
      return "";
    }
  }
};

// A new store in a folder whose summary.json is not a campaign's (a `viaduct simulate` passage, or not
// Viaduct's at all): the run would overwrite it at its export. StoreConflict.
void refuse_other_outputs(const std::filesystem::path& dir) {
  const std::filesystem::path summary = dir / "summary.json";
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(summary, ec))) return;
  bool campaign_like = false;
  try {
    if (!std::filesystem::is_regular_file(summary, ec)) throw std::runtime_error("not a regular file");  // a FIFO hangs
    std::ifstream in(summary, std::ios::binary);
    const nlohmann::json j = nlohmann::json::parse(in);
    campaign_like = j.is_object() && (j.contains("verdicts") || j.contains("cells")) && !j.contains("analysis");
  } catch (const std::exception&) {
  }
  if (!campaign_like)
    throw StoreConflict(summary.string() + " is not a campaign's summary (a `viaduct simulate` passage's, or another file): " +
                        "the run would overwrite it; use another output folder");
}

// The store and its journals must be absent or regular files (never a link that would redirect SQLite's
// writes to a file elsewhere): StoreConflict otherwise.
void refuse_unsafe_store_files(const std::filesystem::path& file) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    try {
      refuse_unsafe_output(file.string() + suffix, "the store");
    } catch (const std::runtime_error& e) {
      throw StoreConflict(e.what());
    }
  }
}

// An existing results.sqlite that is not a Viaduct store (issue 38: a foreign file was taken over, the
// schema written into it): not an SQLite database, or one whose tables are not ours, is refused with
// StoreConflict. An empty file, or a database without tables, is a run killed while it created its store:
// nothing to lose. A Viaduct store whose meta cannot be read is left to the damage check.
void refuse_not_a_store(const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || size == 0) return;
  const std::string never =
      ": viaduct never takes over or overwrites a file it did not write; move it away or use another "
      "output folder";
  {
    char head[16] = {0};
    std::ifstream in(file, std::ios::binary);
    in.read(head, sizeof head);
    if (in.gcount() < 16 || std::memcmp(head, "SQLite format 3", 16) != 0)
      throw StoreConflict(file.string() + " is not a Viaduct results store (not an SQLite database)" + never);
  }
  std::vector<std::string> tables;
  std::string schema;
  bool meta_rows = false;
  try {
    const ReadOnlyStore st(file);
    Statement q(st.db, "SELECT name FROM sqlite_master WHERE type IN ('table', 'view') ORDER BY name");
    while (sqlite3_step(q.s) == SQLITE_ROW) tables.push_back(q.column_text(0));
    schema = st.meta("schema");
    if (std::find(tables.begin(), tables.end(), "meta") != tables.end()) {
      Statement m(st.db, "SELECT 1 FROM meta LIMIT 1");
      meta_rows = sqlite3_step(m.s) == SQLITE_ROW;
    }
  } catch (const std::exception&) {
    return;  // unreadable: the damage check names it
  }
  if (schema.rfind("viaduct-results/", 0) == 0) return;
  // Only Viaduct's tables and nothing in meta: a run killed while it created its store (the later checks
  // refuse rows that say nothing of their campaign).
  static const std::set<std::string> ours = {"meta",
                                             "cases",
                                             "histories",
                                             "metrics",
                                             "verdicts",
                                             "uncertain_runs",
                                             "uncertain_responses",
                                             "uncertainty",
                                             "design_load_effects",
                                             "case_metrics",
                                             "envelope",
                                             "governing_cases"};
  const bool only_ours = std::all_of(tables.begin(), tables.end(), [](const std::string& t) { return ours.count(t) > 0; });
  if (only_ours && !meta_rows) return;
  std::string list;
  for (std::size_t k = 0; k < tables.size() && k < 5; ++k) list += (k ? ", " : "") + printable(tables[k]);
  if (tables.size() > 5) list += ", …";
  throw StoreConflict(
      file.string() + " is not a Viaduct results store (it holds " + list +
      (std::find(tables.begin(), tables.end(), "meta") != tables.end() ? ", without Viaduct's schema in meta" : "") + ")" +
      never);
}

std::string damaged_message(const std::filesystem::path& file, const std::string& damage) {
  return file.string() + " is damaged (" + damage +
         "): its results cannot be trusted; run `viaduct run CAMPAIGN.json -o DIR --resume --repair` to keep the "
         "sound cases and run the damaged ones again, or start afresh in another folder";
}

// Every case row of an open store with its history, in case order; a row with a wrong checksum, or a
// read SQLite cannot finish, is StoreDamaged naming the file.
std::vector<CaseResult> rows_of(sqlite3* db, const std::filesystem::path& file, bool with_histories) {
  std::vector<CaseResult> out;
  std::map<std::string, std::size_t> by_key;
  {
    Statement q(db, std::string("SELECT ") + row_columns + " FROM cases ORDER BY idx");
    int rc;
    while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
      StoredRow row = row_of(q);
      if (!row.checksum_ok) throw StoreDamaged(damaged_message(file, "case " + row.result.key + ": wrong checksum"));
      by_key[row.result.key] = out.size();
      out.push_back(std::move(row.result));
    }
    if (rc != SQLITE_DONE) throw StoreDamaged(damaged_message(file, std::string("reading the cases: ") + sqlite3_errmsg(db)));
  }
  if (!with_histories) return out;
  Statement q(db, "SELECT key, csv, checksum FROM histories");
  while (sqlite3_step(q.s) == SQLITE_ROW) {
    const std::string key = q.column_text(0), csv = q.column_text(1);
    if (history_checksum(key, csv) != q.column_text(2))
      throw StoreDamaged(damaged_message(file, "history of " + key + ": wrong checksum"));
    if (const auto it = by_key.find(key); it != by_key.end()) out[it->second].history_csv = csv;
  }
  return out;
}

// The rows of a damaged store that still read, carry a valid checksum (their histories too) and belong
// to one of `expected` (same index and key); n_rows counts the rows found. One lookup per expected case:
// a broken page loses the rows on it, not the rows after it.
std::vector<std::pair<const Case*, CaseResult>> sound_rows(sqlite3* db, const std::vector<const Case*>& expected,
                                                           std::size_t& n_rows) {
  std::vector<std::pair<const Case*, CaseResult>> kept;
  try {
    Statement q(db, std::string("SELECT ") + row_columns + " FROM cases WHERE idx = ?");
    Statement h(db, "SELECT csv, checksum FROM histories WHERE key = ?");
    for (const Case* c : expected) {
      sqlite3_reset(q.s);
      sqlite3_reset(h.s);
      sqlite3_bind_int(q.s, 1, c->index);
      if (sqlite3_step(q.s) != SQLITE_ROW) continue;  // not stored, or unreadable: the case runs again
      ++n_rows;
      StoredRow row = row_of(q);
      if (!row.checksum_ok || row.result.key != c->key) continue;
      h.text(1, c->key);
      const int hrc = sqlite3_step(h.s);
      if (hrc == SQLITE_ROW) {
        const std::string csv = h.column_text(0);
        if (history_checksum(c->key, csv) != h.column_text(1)) continue;  // its history is damaged: rerun
        row.result.history_csv = csv;
      } else if (hrc != SQLITE_DONE) {
        continue;  // its history is unreadable: rerun
      }
      kept.emplace_back(c, std::move(row.result));
    }
  } catch (const std::exception&) {
    // the tables cannot be read at all: the cases not kept so far run again
  }
  return kept;
}

}  // namespace store_rows

std::string store_damage(const std::filesystem::path& file) {
  try {
    const ReadOnlyStore st(file);
    return damage_of(st.db);
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::vector<CaseResult> read_store_rows(const std::filesystem::path& file) {
  const ReadOnlyStore st(file);
  return rows_of(st.db, file, true);
}

std::string repair_store(const std::filesystem::path& dir, const Campaign& campaign, const std::vector<const Case*>& expected,
                         std::size_t n_cases) {
  const std::filesystem::path file = dir / "results.sqlite";
  refuse_unsafe_store_files(file);
  if (!std::filesystem::exists(file)) return "";
  refuse_not_a_store(file);
  std::vector<std::pair<const Case*, CaseResult>> kept;
  std::size_t n_rows = 0;
  std::string damage;
  {
    const ReadOnlyStore st(file);
    damage = damage_of(st.db);
    if (damage.empty()) return "";
    const std::string hash = st.meta("campaign_hash"), schema = st.meta("schema");
    refuse_foreign(file, hash, schema, campaign);
    // Without a readable hash the rows cannot be shown to be this campaign's: every case runs again.
    if (!hash.empty()) kept = sound_rows(st.db, expected, n_rows);
  }
  // Set the damaged file aside (with its journal), then build the new store from the kept rows.
  const std::string aside = "results.damaged-" + utc_now("%Y%m%dT%H%M%SZ") + ".sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) {
    const std::filesystem::path from = file.string() + suffix;
    if (std::filesystem::exists(from)) std::filesystem::rename(from, dir / (aside + suffix));
  }
  Store fresh(dir, campaign, n_cases, true);
  for (const auto& [c, r] : kept) fresh.insert(*c, campaign, r);
  fresh.flush();  // committed before the run's own Store opens the file
  return "repaired " + file.string() + " (" + damage + "): kept " + std::to_string(kept.size()) + " of " +
         std::to_string(expected.size()) + " cases" +
         (n_rows > kept.size()
              ? " (" + std::to_string(n_rows - kept.size()) + " stored row" + (n_rows - kept.size() == 1 ? "" : "s") + " damaged)"
              : "") +
         ", the others run again; the damaged file is kept as " + (dir / aside).string();
}

}  // namespace viaduct::campaigns
