#include "campaigns/store/store.hpp"

#include "campaigns/store/store_rows.hpp"

#include "campaigns/cases/case_metrics.hpp"

#include "engine/build_info.hpp"
#include "input/output_safety.hpp"
#include "eurocode/speed_range.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <sstream>

namespace viaduct::campaigns {
using namespace store_rows;

void Store::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("sqlite: " + msg);
  }
}

Store::Store(const std::filesystem::path& dir, const Campaign& campaign, std::size_t n_cases, bool resume) {
  const std::filesystem::path file = file_ = dir / "results.sqlite";
  // Never through a link, and never a file that is not a Viaduct store (issue 38: both were taken over).
  refuse_unsafe_store_files(file);
  const bool existed = std::filesystem::exists(file);
  if (existed) refuse_not_a_store(file);
  else refuse_other_outputs(dir);
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOFOLLOW, nullptr) !=
      SQLITE_OK) {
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
    std::string schema;
    try {
      Statement q(db_, "SELECT value FROM meta WHERE key = 'schema'");
      if (sqlite3_step(q.s) == SQLITE_ROW) schema = q.column_text(0);
    } catch (const std::exception&) {
    }
    refuse_foreign(file, "", schema, campaign);
    if (const std::string damage = damage_of(db_); !damage.empty()) throw StoreDamaged(damaged_message(file, damage));
  }
  // WAL with synchronous=NORMAL: a committed case survives the process being killed (only an OS crash
  // can lose the last commits); one fsync per checkpoint instead of one per case.
  exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  // A batch of a modal study's cases dirties many index pages: 32 MB of page cache (SQLite's default 2 MB)
  // keeps them from spilling to the WAL and being read back mid-batch.
  exec("PRAGMA cache_size=-65536; PRAGMA wal_autocheckpoint=16384;");
  // The schema and the meta rows in one transaction: a run killed while it creates the store leaves a
  // file without tables (taken as new by the next run), never half a schema.
  exec("BEGIN IMMEDIATE");
  exec(schema_sql);
  std::string hash;
  {
    Statement q(db_, "SELECT value FROM meta WHERE key = 'campaign_hash'");
    if (sqlite3_step(q.s) == SQLITE_ROW) hash = q.column_text(0);
  }
  const bool fresh = hash.empty();
  // Rows without the meta that says whose they are (never written so: meta goes in with the schema) are
  // not adopted into this campaign's store.
  if (fresh && !finished_keys().empty())
    throw StoreDamaged(damaged_message(file, "cases stored without the campaign they belong to (no campaign_hash in meta)"));
  if (fresh) {
    Statement ins(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
    for (const auto& [k, v] : std::map<std::string, std::string>{{"schema", results_schema},
                                                                 {"campaign_hash", campaign.hash},
                                                                 {"campaign", campaign.normalised.dump()},
                                                                 {"n_cases", std::to_string(n_cases)},
                                                                 {"viaduct_version", build_info().version},
                                                                 {"git_revision", build_info().git_revision},
                                                                 {"created_utc", utc_now()}}) {
      sqlite3_reset(ins.s);
      ins.text(1, k);
      ins.text(2, v);
      if (sqlite3_step(ins.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    }
  }
  exec("COMMIT");
  if (fresh) return;
  refuse_foreign(file, hash, "", campaign);
  const std::size_t n_done = finished_keys().size();
  if (existed && n_done < n_cases && n_done > 0 && !resume)
    throw StoreConflict(file.string() + " holds a stopped run of this campaign (" + std::to_string(n_done) + " of " +
                        std::to_string(n_cases) + " cases): pass --resume to continue it, or use another folder");
}

Store::~Store() {
  // Rows of finished cases still in the open batch are kept (best effort here: flush() reports failures).
  if (batch_open_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(db_);
}

void Store::flush() {
  if (!batch_open_) return;
  char* err = nullptr;
  if (sqlite3_exec(db_, "COMMIT", nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    // A COMMIT that failed may leave the transaction open: rolled back here, so that nothing (not even the
    // destructor) takes the batch for committed.
    if (!sqlite3_get_autocommit(db_)) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    batch_open_ = false;
    throw std::runtime_error("sqlite: " + msg);
  }
  batch_open_ = false;
  last_commit_ = std::chrono::steady_clock::now();
}

void Store::flush_if_due() {
  if (std::chrono::steady_clock::now() - last_commit_ >= std::chrono::duration<double>(batch_seconds)) flush();
}

void Store::index_metrics() {
  flush();
  exec(metrics_index_sql);
}

std::set<std::string> Store::finished_keys() const {
  std::set<std::string> keys;
  Statement q(db_, "SELECT key FROM cases");
  while (sqlite3_step(q.s) == SQLITE_ROW) keys.insert(q.column_text(0));
  return keys;
}

void Store::insert(const Case& c, const Campaign& campaign, const CaseResult& r) { insert_block({&c}, campaign, {&r}); }

void Store::insert_block(const std::vector<const Case*>& cases, const Campaign& campaign,
                         const std::vector<const CaseResult*>& results) {
  if (cases.size() != results.size()) throw std::logic_error("Store::insert_block: one result per case");
  if (cases.empty()) return;
  // A block is committed with those before it once the last commit is batch_seconds old, so slow blocks
  // (FE, interaction) commit one by one as before and fast ones (modal: milliseconds each) a few times a
  // second (issue 41: a commit per block of 16 modal cases still took a third of the run); a killed run
  // loses at most that much of its finished cases. Each block is its own savepoint, so a failing block
  // leaves the earlier ones to be committed.
  if (!batch_open_) {
    exec("BEGIN IMMEDIATE");
    batch_open_ = true;
  }
  exec("SAVEPOINT viaduct_block");
  try {
    // Each statement compiled once for the block (issue 41: a modal case's row took longer to store than
    // to compute when every case compiled its three statements and committed alone).
    Statement ins(db_, std::string("INSERT INTO cases(") + row_columns + ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    Statement stale(db_, "DELETE FROM metrics WHERE case_id = ?");
    Statement tidy(db_, "INSERT INTO metrics(case_id, metric, location, value, unit, checksum) VALUES (?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const Case& c = *cases[i];
      const CaseResult& r = *results[i];
      const TrainGroup& g = campaign.groups[c.group];
      nlohmann::json m = nlohmann::json::array();
      for (const auto& [name, value] : r.metrics) m.push_back({name, value});  // ordered; doubles round-trip exactly
      const std::string group = g.name, train = g.trains[c.train].name;
      const std::string band = c.band < 0 ? "smooth" : campaign.irregularities.band_sets[c.band].name;
      const double speed = eurocode::speed_kmh(c.speed_m_per_s);
      const std::string metrics = m.dump();
      const std::string sum = row_checksum(c.index, c.key, group, train, band, speed, c.realisation,
                                           static_cast<sqlite3_int64>(c.seed), r.status, r.message, metrics, r.wall_time_s);
      sqlite3_reset(ins.s);
      sqlite3_clear_bindings(ins.s);
      sqlite3_bind_int(ins.s, 1, c.index);
      ins.text(2, c.key);
      ins.text(3, group);
      ins.text(4, train);
      ins.text(5, band);
      sqlite3_bind_double(ins.s, 6, speed);
      sqlite3_bind_int(ins.s, 7, c.realisation);
      sqlite3_bind_int64(ins.s, 8, static_cast<sqlite3_int64>(c.seed));
      ins.text(9, r.status);
      ins.text(10, r.message);
      ins.text(11, metrics);
      sqlite3_bind_double(ins.s, 12, r.wall_time_s);
      ins.text(13, sum);
      if (sqlite3_step(ins.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
      // The tidy rows are derived from the case's: any left by a row removed by hand are replaced.
      sqlite3_reset(stale.s);
      sqlite3_bind_int(stale.s, 1, c.index);
      if (sqlite3_step(stale.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
      for (const auto& [name, value] : r.metrics) {
        const MetricName mn = split_metric(name);
        sqlite3_reset(tidy.s);
        sqlite3_bind_int(tidy.s, 1, c.index);
        tidy.text(2, mn.metric);
        tidy.text(3, mn.location);
        if (std::isfinite(value)) sqlite3_bind_double(tidy.s, 4, value);
        else sqlite3_bind_null(tidy.s, 4);
        tidy.text(5, mn.unit);
        tidy.text(6, tidy_checksum(c.index, mn.metric, mn.location, value, mn.unit));
        if (sqlite3_step(tidy.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
      }
      if (!r.history_csv.empty()) write_history(c.key, r.history_csv);
    }
    exec("RELEASE viaduct_block");
  } catch (...) {
    // Not exec(): after SQLITE_FULL SQLite may have rolled back the whole transaction already.
    sqlite3_exec(db_, "ROLLBACK TO viaduct_block", nullptr, nullptr, nullptr);
    sqlite3_exec(db_, "RELEASE viaduct_block", nullptr, nullptr, nullptr);
    batch_open_ = false;
    if (!sqlite3_get_autocommit(db_) && sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK &&
        !sqlite3_get_autocommit(db_))
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  flush_if_due();
}

void Store::in_transaction(const std::function<void()>& body) {
  flush();
  exec("BEGIN IMMEDIATE");
  try {
    body();
    exec("COMMIT");
  } catch (...) {
    // Not exec(): after SQLITE_FULL SQLite may have rolled back already, and the error of a second
    // ROLLBACK would replace the one that tells the user the disk is full.
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void Store::write_history(const std::string& key, const std::string& csv) {
  Statement h(db_, "INSERT OR REPLACE INTO histories(key, csv, checksum) VALUES (?, ?, ?)");
  h.text(1, key);
  h.text(2, csv);
  h.text(3, history_checksum(key, csv));
  if (sqlite3_step(h.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
}

std::vector<CaseResult> Store::load() const { return rows_of(db_, file_, false); }

void Store::insert_history(const std::string& key, const std::string& csv) {
  in_transaction([&] { write_history(key, csv); });
}

// The uncertainty results of summary.json as tables (tidy: one row per run and parameter, per run and
// check, per check and estimate).
void Store::record_uncertainty(const nlohmann::json& u) {
  using json = nlohmann::json;
  exec(R"sql(
CREATE TABLE IF NOT EXISTS uncertain_runs(run TEXT NOT NULL, parameter TEXT NOT NULL, pointer TEXT NOT NULL,
  value REAL NOT NULL, checksum TEXT, PRIMARY KEY(run, parameter));
CREATE TABLE IF NOT EXISTS uncertain_responses(check_id TEXT NOT NULL, run TEXT NOT NULL, value REAL, checksum TEXT,
  PRIMARY KEY(check_id, run));
CREATE TABLE IF NOT EXISTS uncertainty(check_id TEXT NOT NULL, estimate TEXT NOT NULL, value REAL, lower REAL,
  upper REAL, n INTEGER, checksum TEXT, PRIMARY KEY(check_id, estimate));
DELETE FROM uncertain_runs; DELETE FROM uncertain_responses; DELETE FROM uncertainty;)sql");
  auto step = [&](Statement& st, const char* table) {
    if (sqlite3_step(st.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    seal_last_row(db_, sealed_table(table));
  };
  auto real_or_null = [](Statement& st, int i, const json& x) {
    if (x.is_number()) sqlite3_bind_double(st.s, i, x.get<double>());
    else sqlite3_bind_null(st.s, i);
  };
  Statement runs(db_, "INSERT INTO uncertain_runs(run, parameter, pointer, value) VALUES (?, ?, ?, ?)");
  const json& params = u.at("parameters");
  for (const json& r : u.at("run_values"))
    for (std::size_t i = 0; i < params.size(); ++i) {
      sqlite3_reset(runs.s);
      runs.text(1, r.at("name").get<std::string>());
      runs.text(2, params[i].at("name").get<std::string>());
      runs.text(3, params[i].at("pointer").get<std::string>());
      sqlite3_bind_double(runs.s, 4, r.at("values").at(i).get<double>());
      step(runs, "uncertain_runs");
    }
  Statement resp(db_, "INSERT INTO uncertain_responses(check_id, run, value) VALUES (?, ?, ?)");
  Statement est(db_, "INSERT INTO uncertainty(check_id, estimate, value, lower, upper, n) VALUES (?, ?, ?, ?, ?, ?)");
  for (const json& ch : u.at("checks")) {
    const std::string id = ch.at("id").get<std::string>();
    const json& y = ch.at("responses");
    const json& rv = u.at("run_values");
    for (std::size_t r = 0; r < y.size(); ++r) {
      sqlite3_reset(resp.s);
      resp.text(1, id);
      resp.text(2, rv.at(r).at("name").get<std::string>());
      real_or_null(resp, 3, y[r]);
      step(resp, "uncertain_responses");
    }
    auto row = [&](const std::string& name, const json& value, const json& interval) {
      sqlite3_reset(est.s);
      est.text(1, id);
      est.text(2, name);
      real_or_null(est, 3, value);
      real_or_null(est, 4, interval.is_array() ? interval[0] : json());
      real_or_null(est, 5, interval.is_array() ? interval[1] : json());
      real_or_null(est, 6, ch.value("n", json()));
      step(est, "uncertainty");
    };
    if (ch.at("status") != "ok") continue;
    row("probability_of_exceedance", ch["probability_of_exceedance"], ch["wilson"]);
    row("probability_of_exceedance_clopper_pearson", ch["probability_of_exceedance"], ch["clopper_pearson"]);
    row("characteristic_" + u.at("statistic").get<std::string>(), ch["characteristic"], ch["characteristic_bootstrap"]);
    row("mean", ch["mean"], json());
    row("std", ch["std"], json());
    if (ch.contains("sensitivity") && ch["sensitivity"].contains("first_order"))  // else "not computable"
      for (std::size_t i = 0; i < params.size(); ++i) {
        const std::string name = params[i].at("name").get<std::string>();
        row("first_order:" + name, ch["sensitivity"]["first_order"][i], ch["sensitivity"]["first_order_ci"][i]);
        row("total:" + name, ch["sensitivity"]["total"][i], ch["sensitivity"]["total_ci"][i]);
      }
  }
}

// Issue 39 item 3: summary.json's design_load_effects as a tidy table, one row per deck and section and per
// deck and support (the Eq. (6.15) design values as summary.json has them, never recomputed), replaced at
// every export (a resume or a merge rewrites it from its summary, never appends to it).
void Store::record_design_load_effects(const nlohmann::json& dle) {
  using json = nlohmann::json;
  if (dle.is_object())
    exec(R"sql(
CREATE TABLE IF NOT EXISTS design_load_effects(kind TEXT NOT NULL, deck INTEGER NOT NULL, x_m REAL NOT NULL,
  design_moment_Nm REAL, moment_governed_by TEXT, design_shear_N REAL, shear_governed_by TEXT,
  models_moment_Nm REAL, models_shear_N REAL,
  design_reaction_max_N REAL, reaction_max_governed_by TEXT, design_reaction_min_N REAL, reaction_min_governed_by TEXT,
  uplift INTEGER, models_reaction_max_N REAL, models_reaction_min_N REAL, permanent_reaction_N REAL,
  bearing_net_min_N REAL, bearing_uplift INTEGER, status TEXT NOT NULL, note TEXT NOT NULL, checksum TEXT,
  PRIMARY KEY(kind, deck, x_m));)sql");
  if (!has_table(db_, "design_load_effects")) return;
  exec("DELETE FROM design_load_effects");
  if (!dle.is_object() || !dle.contains("decks") || !dle["decks"].is_array()) return;
  Statement ins(db_,
                "INSERT INTO design_load_effects(kind, deck, x_m, design_moment_Nm, moment_governed_by, design_shear_N,"
                " shear_governed_by, models_moment_Nm, models_shear_N, design_reaction_max_N, reaction_max_governed_by,"
                " design_reaction_min_N, reaction_min_governed_by, uplift, models_reaction_max_N, models_reaction_min_N,"
                " permanent_reaction_N, bearing_net_min_N, bearing_uplift, status, note)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  // A member of o, by name: a number, a string or a boolean, else NULL.
  auto bind = [&](int i, const json& o, const char* k) {
    const json* x = o.is_object() && o.contains(k) ? &o[k] : nullptr;
    if (x && x->is_number()) sqlite3_bind_double(ins.s, i, x->get<double>());
    else if (x && x->is_string()) ins.text(i, x->get<std::string>());
    else if (x && x->is_boolean()) sqlite3_bind_int(ins.s, i, x->get<bool>() ? 1 : 0);
    else sqlite3_bind_null(ins.s, i);
  };
  auto insert_row = [&] {
    if (sqlite3_step(ins.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    seal_last_row(db_, sealed_table("design_load_effects"));
  };
  for (const json& deck : dle["decks"]) {
    const json none = json::object();
    for (const json& sec : deck.value("sections", json::array())) {
      const json& d = sec.contains("design") && sec["design"].is_object() ? sec["design"] : none;
      sqlite3_reset(ins.s);
      sqlite3_clear_bindings(ins.s);
      ins.text(1, "section");
      bind(2, deck, "deck");
      bind(3, sec, "x_m");
      bind(4, d, "moment_Nm");
      bind(5, d, "moment_governed_by");
      bind(6, d, "shear_N");
      bind(7, d, "shear_governed_by");
      bind(8, sec, "static_moment_Nm");
      bind(9, d, "shear_static_models_N");
      bind(20, sec, "status");
      std::string note = d.value("moment_note", "");
      if (d.contains("shear_note")) note += (note.empty() ? "" : "; ") + d["shear_note"].get<std::string>();
      ins.text(21, note);
      insert_row();
    }
    for (const json& sup : deck.value("supports", json::array())) {
      const json& d = sup.contains("design") && sup["design"].is_object() ? sup["design"] : none;
      const json& up = sup.contains("bearing_uplift") ? sup["bearing_uplift"] : none;
      sqlite3_reset(ins.s);
      sqlite3_clear_bindings(ins.s);
      ins.text(1, "support");
      bind(2, deck, "deck");
      bind(3, sup, "x_m");
      bind(10, d, "reaction_max_N");
      bind(11, d, "reaction_max_governed_by");
      bind(12, d, "reaction_min_N");
      bind(13, d, "reaction_min_governed_by");
      bind(14, d, "uplift");
      bind(15, sup, "reaction_max_N");
      bind(16, sup, "reaction_min_N");
      bind(17, sup, "permanent_reaction_N");
      bind(18, up, "net_min_N");
      bind(19, up, "uplift");
      ins.text(20, sup.contains("design") && sup["design"].is_object() ? "info" : "not_checked");
      bind(21, sup, "note");
      insert_row();
    }
  }
}

void Store::record_export(const nlohmann::json& provenance, const nlohmann::json& verdicts, const nlohmann::json& uncertainty,
                          const nlohmann::json& design_load_effects) {
  using json = nlohmann::json;
  index_metrics();  // an export's store is always indexed by name (a resumed run's too)
  in_transaction([&] {
    Statement ins(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
    for (const auto& [k, v] : std::map<std::string, std::string>{{"last_run", provenance.dump()},
                                                                 {"last_run_utc", provenance.value("date_utc", "")}}) {
      sqlite3_reset(ins.s);
      ins.text(1, k);
      ins.text(2, v);
      if (sqlite3_step(ins.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
    }
    // The verdicts of this export, as summary.json has them (one row per check).
    exec("DELETE FROM verdicts");
    Statement v(db_,
                "INSERT INTO verdicts(id, status, value, limit_value, unit, utilisation, clause, limit_source, governing_cell,"
                " governing_speed_kmh, governing_variant, governing_x_m, governing_vehicle, note)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    auto text_of = [](const json& o, const char* k) {
      return o.is_object() && o.contains(k) && o[k].is_string() ? o[k].get<std::string>() : std::string();
    };
    auto number = [&](int i, const json& o, const char* k) {
      if (o.is_object() && o.contains(k) && o[k].is_number()) sqlite3_bind_double(v.s, i, o[k].get<double>());
      else sqlite3_bind_null(v.s, i);
    };
    auto text_or_null = [&](int i, const json& o, const char* k) {
      if (o.is_object() && o.contains(k) && o[k].is_string()) v.text(i, o[k].get<std::string>());
      else sqlite3_bind_null(v.s, i);
    };
    for (const json& d : verdicts.is_array() ? verdicts : json::array()) {
      const json& g = d.contains("governing") ? d["governing"] : json();
      sqlite3_reset(v.s);
      v.text(1, text_of(d, "id"));
      v.text(2, text_of(d, "status"));
      number(3, d, "value");
      number(4, d, "limit");
      v.text(5, text_of(d, "unit"));
      number(6, d, "utilisation");
      v.text(7, text_of(d, "clause"));
      v.text(8, text_of(d, "limit_source"));
      text_or_null(9, g, "train");
      number(10, g, "speed_kmh");
      text_or_null(11, g, "variant");
      number(12, g, "x_m");
      number(13, g, "vehicle");
      v.text(14, text_of(d, "note"));
      if (sqlite3_step(v.s) != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
      seal_last_row(db_, sealed_table("verdicts"));
    }
    if (uncertainty.is_object()) record_uncertainty(uncertainty);
    record_design_load_effects(design_load_effects);
  });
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
      << csv_field(c.band < 0 ? "smooth" : campaign.irregularities.band_sets[c.band].name) << ","
      << num(eurocode::speed_kmh(c.speed_m_per_s)) << "," << c.realisation << "," << c.seed << "," << r.status;
    std::map<std::string, double> m(r.metrics.begin(), r.metrics.end());
    for (const auto& col : columns) {
      s << ",";
      if (auto it = m.find(col); it != m.end()) s << num(it->second);
    }
    s << "\n";
  }
  return s.str();
}

std::string metrics_csv(const Campaign& campaign, const std::vector<Case>& cases, const std::vector<CaseResult>& results) {
  std::ostringstream s;
  s << "case_id,key,group,train,band,speed_kmh,realisation,metric,location,value,unit\n";
  for (const auto& r : results) {
    const Case& c = cases.at(static_cast<std::size_t>(r.index));
    const TrainGroup& g = campaign.groups[c.group];
    std::ostringstream lead;
    lead << c.index << "," << csv_field(c.key) << "," << csv_field(g.name) << "," << csv_field(g.trains[c.train].name) << ","
         << csv_field(c.band < 0 ? "smooth" : campaign.irregularities.band_sets[c.band].name) << ","
         << num(eurocode::speed_kmh(c.speed_m_per_s)) << "," << c.realisation << ",";
    const std::string l = lead.str();
    for (const auto& [name, value] : r.metrics) {
      const MetricName m = split_metric(name);
      s << l << csv_field(m.metric) << "," << csv_field(m.location) << "," << (std::isfinite(value) ? num(value) : "") << ","
        << csv_field(m.unit) << "\n";
    }
  }
  return s.str();
}

// One implementation for every output file (input/output_safety.hpp): a temporary only Viaduct makes,
// never written through a link.
void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  viaduct::write_file_atomically(path, content);
}

}  // namespace viaduct::campaigns
