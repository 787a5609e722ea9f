#pragma once
// The store's rows in SQLite (internal to campaigns/store/): prepared statements, the schema, the row,
// history and tidy-table checksums, and reading a row back. Shared by store.cpp (writing, exports) and
// store_soundness.cpp (damage, foreign files, repair); not a public header.

#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "campaigns/cases/case_metrics.hpp"
#include "campaigns/cases/case_result.hpp"
#include "campaigns/file/campaign.hpp"

namespace viaduct::campaigns::store_rows {

constexpr const char* results_schema = "viaduct-results/3";  // /2: row checksums (issue 18); /3: the tidy tables' too (issue 38)

// A prepared statement, finalised on scope exit.
struct Statement {
  sqlite3_stmt* s = nullptr;
  Statement(sqlite3* db, const std::string& sql) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db) + " in " + sql);
  }
  ~Statement() { sqlite3_finalize(s); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  void text(int i, const std::string& v) { sqlite3_bind_text(s, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT); }
  std::string column_text(int i) const {
    const unsigned char* t = sqlite3_column_text(s, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
};

inline std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// 64-bit FNV-1a over a row's values, each field closed by a unit separator (0x1f): a changed byte in any
// field, or a byte moved from one field into the next, changes the sum. Not a defence against a forger,
// against random damage (the probe's 8 KB of noise; a flipped bit in a digit).
class Checksum {
 public:
  Checksum& add(const std::string& field) {
    for (unsigned char ch : field) mix(ch);
    mix(0x1f);
    return *this;
  }
  Checksum& add(double v) { return add(num(v)); }
  Checksum& add(long long v) { return add(std::to_string(v)); }
  std::string hex() const {
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  std::uint64_t h_ = 14695981039346656037ull;                        // FNV offset basis
  void mix(unsigned char ch) { h_ = (h_ ^ ch) * 1099511628211ull; }  // FNV prime
};

// A case row's checksum over its values in row_columns order (everything but the checksum itself).
inline std::string row_checksum(long long index, const std::string& key, const std::string& group, const std::string& train,
                                const std::string& band, double speed_kmh, long long realisation, long long seed,
                                const std::string& status, const std::string& message, const std::string& metrics,
                                double wall_time_s) {
  return Checksum()
      .add(index)
      .add(key)
      .add(group)
      .add(train)
      .add(band)
      .add(speed_kmh)
      .add(realisation)
      .add(seed)
      .add(status)
      .add(message)
      .add(metrics)
      .add(wall_time_s)
      .hex();
}
inline std::string history_checksum(const std::string& key, const std::string& csv) { return Checksum().add(key).add(csv).hex(); }

// A NULL in a row checksum: a field no text, number or empty string can be (0x1e, the record separator).
constexpr const char* null_field = "\x1e";

// A tidy metrics row's checksum (issue 38: a tampered value reached the views and viaduct.load()), over
// case_id, metric, location, value (NULL when not finite) and unit — the fields in the order
// stored_row_checksum reads them back.
inline std::string tidy_checksum(long long case_id, const std::string& metric, const std::string& location, double value,
                                 const std::string& unit) {
  Checksum c;
  c.add(case_id).add(metric).add(location);
  if (std::isfinite(value)) c.add(value);
  else c.add(null_field);
  return c.add(unit).hex();
}

// The checksum of columns 0 … n−1 of the current row as stored: integers, reals (%.17g), text, NULL —
// the same sum tidy_checksum computes from the values written.
inline std::string stored_row_checksum(const Statement& q, int n) {
  Checksum c;
  for (int i = 0; i < n; ++i) {
    switch (sqlite3_column_type(q.s, i)) {
      case SQLITE_INTEGER: c.add(static_cast<long long>(sqlite3_column_int64(q.s, i))); break;
      case SQLITE_FLOAT: c.add(sqlite3_column_double(q.s, i)); break;
      case SQLITE_NULL: c.add(null_field); break;
      default: c.add(q.column_text(i)); break;
    }
  }
  return c.hex();
}

// The tidy tables written at export (verdicts, the uncertainty tables, the design load effects) and the columns their checksum
// covers; each row is sealed when written (seal_last_row) and verified by damage_of.
struct TidyTable {
  const char* name;
  const char* columns;
  int key_columns;  // the leading columns that name a row in a message
};
constexpr TidyTable sealed_tables[] = {
    {"verdicts",
     "id, status, value, limit_value, unit, utilisation, clause, limit_source, governing_cell, governing_speed_kmh, "
     "governing_variant, governing_x_m, governing_vehicle, note",
     1},
    {"uncertain_runs", "run, parameter, pointer, value", 2},
    {"uncertain_responses", "check_id, run, value", 2},
    {"uncertainty", "check_id, estimate, value, lower, upper, n", 2},
    {"design_load_effects",
     "kind, deck, x_m, design_moment_Nm, moment_governed_by, design_shear_N, shear_governed_by, models_moment_Nm, "
     "models_shear_N, design_reaction_max_N, reaction_max_governed_by, design_reaction_min_N, reaction_min_governed_by, "
     "uplift, models_reaction_max_N, models_reaction_min_N, permanent_reaction_N, bearing_net_min_N, bearing_uplift, status, "
     "note",
     3},
};
inline int column_count(const char* columns) {
  int n = 1;
  for (const char* c = columns; *c; ++c) n += *c == ',';
  return n;
}

// The row just inserted into `table` gets the checksum of its columns as SQLite stored them.
inline void seal_last_row(sqlite3* db, const TidyTable& t) {
  const sqlite3_int64 rowid = sqlite3_last_insert_rowid(db);
  Statement q(db, std::string("SELECT ") + t.columns + " FROM " + t.name + " WHERE rowid = ?");
  sqlite3_bind_int64(q.s, 1, rowid);
  if (sqlite3_step(q.s) != SQLITE_ROW) throw std::runtime_error(std::string("sqlite: cannot read back a row of ") + t.name);
  Statement u(db, std::string("UPDATE ") + t.name + " SET checksum = ? WHERE rowid = ?");
  u.text(1, stored_row_checksum(q, column_count(t.columns)));
  sqlite3_bind_int64(u.s, 2, rowid);
  if (sqlite3_step(u.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db));
}
inline const TidyTable& sealed_table(const char* name) {
  for (const TidyTable& t : sealed_tables)
    if (std::string(t.name) == name) return t;
  throw std::logic_error(name);
}

// The columns of a case row in the order the checksum covers them.
constexpr const char* row_columns =
    "idx, key, \"group\", train, band, speed_kmh, realisation, seed, status, message, metrics, wall_time_s, checksum";

// The tables and views (issue 19: one name per concept — "group" as in cases.csv and summary.json).
// cases.metrics (JSON [[name, value], …]) is the checksummed record; metrics is the same numbers in tidy
// form (one row per case, metric and location, with its unit), written in the case's transaction.
// The metrics' index by name (metric, location, value) is built once the cases are in (metrics_index_sql,
// Store::index_metrics): kept up to date case by case, its pages were written again at every commit
// (issue 41: a third of a 70 000-case modal study; built after the loop, about a second).
constexpr const char* metrics_index_sql = "CREATE INDEX IF NOT EXISTS metrics_by_name ON metrics(metric, location, value)";
constexpr const char* schema_sql = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cases(idx INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, "group" TEXT NOT NULL,
  train TEXT NOT NULL, band TEXT NOT NULL, speed_kmh REAL NOT NULL, realisation INTEGER NOT NULL,
  seed INTEGER NOT NULL, status TEXT NOT NULL, message TEXT NOT NULL, metrics TEXT NOT NULL,
  wall_time_s REAL NOT NULL, checksum TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS histories(key TEXT PRIMARY KEY, csv TEXT NOT NULL, checksum TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS metrics(case_id INTEGER NOT NULL REFERENCES cases(idx), metric TEXT NOT NULL,
  location TEXT NOT NULL, value REAL, unit TEXT NOT NULL, checksum TEXT NOT NULL, PRIMARY KEY(case_id, metric, location))
  WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS verdicts(id TEXT PRIMARY KEY, status TEXT NOT NULL, value REAL, limit_value REAL,
  unit TEXT NOT NULL, utilisation REAL, clause TEXT NOT NULL, limit_source TEXT NOT NULL, governing_cell TEXT,
  governing_speed_kmh REAL, governing_variant TEXT, governing_x_m REAL, governing_vehicle INTEGER, note TEXT NOT NULL,
  checksum TEXT);
CREATE VIEW IF NOT EXISTS case_metrics AS
  SELECT c.idx AS case_id, c.key, c."group", c.train, c.band, c.speed_kmh, c.realisation, c.status,
         m.metric, m.location, m.value, m.unit
  FROM metrics m JOIN cases c ON c.idx = m.case_id;
CREATE VIEW IF NOT EXISTS envelope AS
  SELECT "group", train, band, metric, location, unit, MAX(value) AS max_value, key AS max_case,
         speed_kmh AS max_speed_kmh, COUNT(*) AS n_cases
  FROM case_metrics WHERE value IS NOT NULL GROUP BY "group", train, band, metric, location;
CREATE VIEW IF NOT EXISTS governing_cases AS
  SELECT v.id AS check_id, v.status, v.value, v.limit_value, v.unit, v.utilisation, c.key, c.realisation, c.seed
  FROM verdicts v JOIN cases c
    ON c."group" || '/' || c.train || '/' || c.band = v.governing_cell
   AND abs(c.speed_kmh - v.governing_speed_kmh) < 1e-9;
)sql";

// "a_filtered_ms2@x=18" → metric "a_filtered_ms2", location "x=18", unit "m/s2" (campaigns/cases/case_metrics.hpp).
struct MetricName {
  std::string metric, location, unit;
};
inline MetricName split_metric(const std::string& name) {
  const MetricLocation m = parse_metric_name(name);
  return {m.metric, m.location, metric_unit(m.metric)};
}

struct StoredRow {
  CaseResult result;
  bool checksum_ok = false;
};

inline StoredRow row_of(const Statement& q) {
  StoredRow row;
  CaseResult& r = row.result;
  sqlite3_stmt* s = q.s;
  r.index = sqlite3_column_int(s, 0);
  r.key = q.column_text(1);
  r.status = q.column_text(8);
  r.message = q.column_text(9);
  const std::string metrics = q.column_text(10);
  r.wall_time_s = sqlite3_column_double(s, 11);
  const std::string sum = row_checksum(sqlite3_column_int64(s, 0), r.key, q.column_text(2), q.column_text(3), q.column_text(4),
                                       sqlite3_column_double(s, 5), sqlite3_column_int64(s, 6), sqlite3_column_int64(s, 7),
                                       r.status, r.message, metrics, r.wall_time_s);
  row.checksum_ok = sum == q.column_text(12);
  if (!row.checksum_ok) return row;
  try {
    for (const auto& e : nlohmann::json::parse(metrics))
      r.metrics.emplace_back(e.at(0).get<std::string>(), e.at(1).get<double>());
  } catch (const nlohmann::json::exception&) {
    row.checksum_ok = false;  // cannot happen to a row this code wrote with a matching sum
  }
  return row;
}

inline bool has_table(sqlite3* db, const char* name) {
  Statement q(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  q.text(1, name);
  return sqlite3_step(q.s) == SQLITE_ROW;
}

inline bool has_checksum_column(sqlite3* db, const char* table) {
  sqlite3_stmt* st = nullptr;
  const bool ok =
      sqlite3_prepare_v2(db, (std::string("SELECT checksum FROM ") + table + " LIMIT 0").c_str(), -1, &st, nullptr) == SQLITE_OK;
  sqlite3_finalize(st);
  return ok;
}

// ---- store_soundness.cpp ----
// "" for a sound store, else what is wrong: SQLite's structure check, then every row's checksum. A file
// without the cases table holds no result (a run killed while it created the store, before its first
// commit): nothing in it to distrust, the schema is created in it as in a new one.
std::string damage_of(sqlite3* db);
// A store of another campaign, or of another schema, is refused (StoreConflict); "" (unreadable) passes.
void refuse_foreign(const std::filesystem::path& file, const std::string& hash, const std::string& schema,
                    const Campaign& campaign);
// A new store in a folder whose summary.json is not a campaign's (a `viaduct simulate` passage, or not
// Viaduct's at all): the run would overwrite it at its export. StoreConflict.
void refuse_other_outputs(const std::filesystem::path& dir);
// The store and its journals must be absent or regular files (never a link that would redirect SQLite's
// writes to a file elsewhere): StoreConflict otherwise.
void refuse_unsafe_store_files(const std::filesystem::path& file);
// An existing results.sqlite that is not a Viaduct store (issue 38: a foreign file was taken over, the
// schema written into it): not an SQLite database, or one whose tables are not ours, is refused with
// StoreConflict. An empty file, or a database without tables, is a run killed while it created its store:
// nothing to lose. A Viaduct store whose meta cannot be read is left to the damage check.
void refuse_not_a_store(const std::filesystem::path& file);
std::string damaged_message(const std::filesystem::path& file, const std::string& damage);
// Every case row of an open store with its history, in case order; a row with a wrong checksum, or a
// read SQLite cannot finish, is StoreDamaged naming the file.
std::vector<CaseResult> rows_of(sqlite3* db, const std::filesystem::path& file, bool with_histories);

}  // namespace viaduct::campaigns::store_rows
