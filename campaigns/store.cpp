#include "campaigns/store.hpp"

#include "eurocode/speed_range.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <sstream>

namespace viaduct::campaigns {
namespace {

constexpr const char* results_schema = "viaduct-results/1";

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

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace

void Store::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("sqlite: " + msg);
  }
}

Store::Store(const std::filesystem::path& dir, const Campaign& campaign, std::size_t n_cases, bool resume) {
  const std::filesystem::path file = dir / "results.sqlite";
  const bool existed = std::filesystem::exists(file);
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open " + file.string() + ": " + msg);
  }
  // A constructor that throws runs no destructor: close the connection here (LeakSanitizer found it
  // open after "holds the results of another campaign" in the in-process tests).
  struct CloseOnThrow {
    sqlite3*& db;
    int pending = std::uncaught_exceptions();
    ~CloseOnThrow() {
      if (std::uncaught_exceptions() > pending) {
        sqlite3_close(db);
        db = nullptr;
      }
    }
  } close_on_throw{db_};
  sqlite3_busy_timeout(db_, 10000);
  // An existing store is checked before anything reads or writes it (8 KB of random bytes in a finished
  // store used to end in "UNIQUE constraint failed" on every --resume, issue 18).
  if (existed) {
    std::string verdict;
    char* err = nullptr;
    const int rc = sqlite3_exec(
        db_, "PRAGMA quick_check;",
        [](void* out, int n, char** values, char**) {
          if (n > 0 && values[0]) *static_cast<std::string*>(out) += std::string(values[0]) + " ";
          return 0;
        },
        &verdict, &err);
    const std::string msg = rc != SQLITE_OK ? (err ? err : "unknown error") : verdict;
    sqlite3_free(err);
    if (rc != SQLITE_OK || verdict != "ok ")
      throw StoreConflict(file.string() + " is damaged (SQLite quick_check: " + msg.substr(0, 200) +
                          "): its results cannot be trusted; start afresh in another folder (or move this one away) and rerun");
  }
  // WAL with synchronous=NORMAL: a committed case survives the process being killed (only an OS crash
  // can lose the last commits); one fsync per checkpoint instead of one per case.
  exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  exec("CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
       "CREATE TABLE IF NOT EXISTS cases(idx INTEGER PRIMARY KEY, key TEXT UNIQUE NOT NULL, grp TEXT NOT NULL,"
       " train TEXT NOT NULL, band TEXT NOT NULL, speed_kmh REAL NOT NULL, realisation INTEGER NOT NULL,"
       " seed INTEGER NOT NULL, status TEXT NOT NULL, message TEXT NOT NULL, metrics TEXT NOT NULL,"
       " wall_time_s REAL NOT NULL);"
       "CREATE TABLE IF NOT EXISTS histories(key TEXT PRIMARY KEY, csv TEXT NOT NULL);");
  std::string hash;
  {
    Statement q(db_, "SELECT value FROM meta WHERE key = 'campaign_hash'");
    if (sqlite3_step(q.s) == SQLITE_ROW) hash = q.column_text(0);
  }
  if (hash.empty()) {
    exec("BEGIN");
    Statement ins(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
    for (const auto& [k, v] : std::map<std::string, std::string>{{"schema", results_schema},
                                                                  {"campaign_hash", campaign.hash},
                                                                  {"campaign", campaign.normalised.dump()},
                                                                  {"n_cases", std::to_string(n_cases)}}) {
      sqlite3_reset(ins.s);
      ins.text(1, k);
      ins.text(2, v);
      if (sqlite3_step(ins.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    }
    exec("COMMIT");
    return;
  }
  if (hash != campaign.hash)
    throw StoreConflict(file.string() + " holds the results of another campaign (hash " + hash + ", this one " +
                        campaign.hash + "): use another output folder, results are never mixed");
  const std::size_t n_done = finished_keys().size();
  if (existed && n_done < n_cases && n_done > 0 && !resume)
    throw StoreConflict(file.string() + " holds a stopped run of this campaign (" + std::to_string(n_done) + " of " +
                        std::to_string(n_cases) + " cases): pass --resume to continue it, or use another folder");
}

Store::~Store() { sqlite3_close(db_); }

std::set<std::string> Store::finished_keys() const {
  std::set<std::string> keys;
  Statement q(db_, "SELECT key FROM cases");
  while (sqlite3_step(q.s) == SQLITE_ROW) keys.insert(q.column_text(0));
  return keys;
}

void Store::insert(const Case& c, const Campaign& campaign, const CaseResult& r) {
  const TrainGroup& g = campaign.groups[c.group];
  nlohmann::json m = nlohmann::json::array();
  for (const auto& [name, value] : r.metrics) m.push_back({name, value});  // ordered; doubles round-trip exactly
  exec("BEGIN IMMEDIATE");
  try {
    Statement ins(db_,
                  "INSERT INTO cases(idx, key, grp, train, band, speed_kmh, realisation, seed, status, message, metrics,"
                  " wall_time_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    sqlite3_bind_int(ins.s, 1, c.index);
    ins.text(2, c.key);
    ins.text(3, g.name);
    ins.text(4, g.trains[c.train].name);
    ins.text(5, c.band < 0 ? "smooth" : campaign.irregularities.band_sets[c.band].name);
    sqlite3_bind_double(ins.s, 6, eurocode::speed_kmh(c.speed_m_per_s));
    sqlite3_bind_int(ins.s, 7, c.realisation);
    sqlite3_bind_int64(ins.s, 8, static_cast<sqlite3_int64>(c.seed));
    ins.text(9, r.status);
    ins.text(10, r.message);
    ins.text(11, m.dump());
    sqlite3_bind_double(ins.s, 12, r.wall_time_s);
    if (sqlite3_step(ins.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    if (!r.history_csv.empty()) {
      Statement h(db_, "INSERT OR REPLACE INTO histories(key, csv) VALUES (?, ?)");
      h.text(1, c.key);
      h.text(2, r.history_csv);
      if (sqlite3_step(h.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    }
    exec("COMMIT");
  } catch (...) {
    // Not exec(): after SQLITE_FULL SQLite may have rolled back already, and the error of a second
    // ROLLBACK would replace the one that tells the user the disk is full.
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<CaseResult> Store::load() const {
  std::vector<CaseResult> out;
  Statement q(db_, "SELECT idx, key, status, message, metrics, wall_time_s FROM cases ORDER BY idx");
  while (sqlite3_step(q.s) == SQLITE_ROW) {
    CaseResult r;
    r.index = sqlite3_column_int(q.s, 0);
    r.key = q.column_text(1);
    r.status = q.column_text(2);
    r.message = q.column_text(3);
    for (const auto& e : nlohmann::json::parse(q.column_text(4))) r.metrics.emplace_back(e[0].get<std::string>(), e[1].get<double>());
    r.wall_time_s = sqlite3_column_double(q.s, 5);
    out.push_back(std::move(r));
  }
  return out;
}

std::string Store::stored_campaign() const {
  Statement q(db_, "SELECT value FROM meta WHERE key = 'campaign'");
  return sqlite3_step(q.s) == SQLITE_ROW ? q.column_text(0) : "";
}

std::string cases_csv(const Campaign& campaign, const std::vector<Case>& cases, const std::vector<std::string>& columns,
                      const std::vector<CaseResult>& results) {
  std::ostringstream s;
  s << "index,key,group,train,band,speed_kmh,realisation,seed,status";
  for (const auto& c : columns) s << "," << csv_field(c);
  s << "\n";
  for (const auto& r : results) {
    const Case& c = cases.at(static_cast<std::size_t>(r.index));
    const TrainGroup& g = campaign.groups[c.group];
    s << c.index << "," << csv_field(c.key) << "," << csv_field(g.name) << "," << csv_field(g.trains[c.train].name) << ","
      << csv_field(c.band < 0 ? "smooth" : campaign.irregularities.band_sets[c.band].name) << "," << num(eurocode::speed_kmh(c.speed_m_per_s))
      << "," << c.realisation << "," << c.seed << "," << r.status;
    std::map<std::string, double> m(r.metrics.begin(), r.metrics.end());
    for (const auto& col : columns) {
      s << ",";
      if (auto it = m.find(col); it != m.end()) s << num(it->second);
    }
    s << "\n";
  }
  return s.str();
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  // On any failure (disk full, read-only folder) the temporary goes and the old file stays whole.
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + why + " (the previous file, if any, is unchanged)");
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(std::strerror(errno));
    out << content;
    out.flush();
    if (!out) fail(errno ? std::strerror(errno) : "write failed");
    out.close();
    if (out.fail()) fail(errno ? std::strerror(errno) : "close failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(ec.message());
}

}  // namespace viaduct::campaigns
