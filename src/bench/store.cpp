#include "voxbench/bench/store.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include "voxbench/bench/run_columns.hpp"

namespace voxbench::bench {
namespace {

// A prepared statement, finalized on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql) { rc_ = sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr); }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  [[nodiscard]] bool ok() const { return rc_ == SQLITE_OK; }
  sqlite3_stmt* get() { return s_; }

  void bind(int i, double v) {
    if (std::isfinite(v)) {
      sqlite3_bind_double(s_, i, v);
    } else {
      sqlite3_bind_null(s_, i);
    }
  }
  void bind(int i, std::optional<double> v) {
    if (v) {
      bind(i, *v);
    } else {
      sqlite3_bind_null(s_, i);
    }
  }
  void bindInt(int i, std::int64_t v) { sqlite3_bind_int64(s_, i, v); }
  void bind(int i, const std::string& v) { sqlite3_bind_text(s_, i, v.c_str(), -1, SQLITE_TRANSIENT); }
  int step() { return sqlite3_step(s_); }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }

  double real(int c) {
    return sqlite3_column_type(s_, c) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                     : sqlite3_column_double(s_, c);
  }
  std::optional<double> optReal(int c) {
    if (sqlite3_column_type(s_, c) == SQLITE_NULL) return std::nullopt;
    return sqlite3_column_double(s_, c);
  }
  std::int64_t integer(int c) { return sqlite3_column_int64(s_, c); }
  std::string text(int c) {
    const auto* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3_stmt* s_ = nullptr;
  int rc_ = SQLITE_ERROR;
};

// A write transaction, rolled back on scope exit unless commit() succeeded: no early return or
// exception leaves it open. An error built before the return reads the failed statement's message.
class Transaction {
 public:
  explicit Transaction(ResultStore& store) : store_(store) {}
  ~Transaction() {
    if (open_) (void)store_.exec("ROLLBACK;");
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  /// Starts it with `sql` ("BEGIN IMMEDIATE;" takes the write lock at once).
  [[nodiscard]] core::Status begin(const char* sql = "BEGIN IMMEDIATE;") {
    core::Status s = store_.exec(sql);
    open_ = s.ok();
    return s;
  }
  [[nodiscard]] core::Status commit() {
    core::Status s = store_.exec("COMMIT;");
    if (s) open_ = false;
    return s;
  }

 private:
  ResultStore& store_;
  bool open_ = false;
};

constexpr const char* kSchema = R"SQL(
CREATE TABLE IF NOT EXISTS experiments
  (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
   totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER,
   version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
   date DATETIME, seed VARCHAR(24), setup TEXT);
CREATE TABLE IF NOT EXISTS plannerConfigs
  (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE IF NOT EXISTS enums
  (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE IF NOT EXISTS progress
  (runid INTEGER, time REAL, best_cost REAL, PRIMARY KEY (runid, time),
   FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS vb_meta (key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE IF NOT EXISTS vb_paths
  (runid INTEGER PRIMARY KEY REFERENCES runs(id) ON DELETE CASCADE, states TEXT, interpolated TEXT);
CREATE TABLE IF NOT EXISTS vb_rejected
  (id INTEGER PRIMARY KEY AUTOINCREMENT, space TEXT, idx INTEGER, attempt INTEGER, reason TEXT);
CREATE TABLE IF NOT EXISTS vb_bounds
  (space TEXT NOT NULL, idx INTEGER NOT NULL, lower_bound REAL, lower_bound_method TEXT,
   lower_bound_seconds REAL, upper_bound REAL, upper_bound_source TEXT, gap REAL, upper_bound_path TEXT,
   PRIMARY KEY (space, idx));
)SQL";

// vb_problems' columns after id and experimentid, in table order: the schema, the insert and the
// select are all made from this one list.
struct ProblemColumn {
  std::string name, type;
  void (*bind)(Stmt&, int, const Problem&);
  void (*read)(Stmt&, int, Problem&);
};

template <core::Pose Problem::*P, double core::Pose::*M>
ProblemColumn poseColumn(const char* name) {
  return {name, "REAL", [](Stmt& q, int i, const Problem& p) { q.bind(i, (p.*P).*M); },
          [](Stmt& q, int c, Problem& p) { (p.*P).*M = q.real(c); }};
}

const std::vector<ProblemColumn>& problemColumns() {
  static const std::vector<ProblemColumn> kColumns = {
      {"space", "TEXT NOT NULL", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.space); },
       [](Stmt& q, int c, Problem& p) { p.space = q.text(c); }},
      {"idx", "INTEGER NOT NULL", [](Stmt& q, int i, const Problem& p) { q.bindInt(i, p.index); },
       [](Stmt& q, int c, Problem& p) { p.index = static_cast<int>(q.integer(c)); }},
      {"seed", "INTEGER",
       [](Stmt& q, int i, const Problem& p) { q.bindInt(i, static_cast<std::int64_t>(p.seed)); },
       [](Stmt& q, int c, Problem& p) { p.seed = static_cast<std::uint64_t>(q.integer(c)); }},
      {"attempts", "INTEGER", [](Stmt& q, int i, const Problem& p) { q.bindInt(i, p.attempts); },
       [](Stmt& q, int c, Problem& p) { p.attempts = static_cast<int>(q.integer(c)); }},
      poseColumn<&Problem::start, &core::Pose::x>("start_x"),
      poseColumn<&Problem::start, &core::Pose::y>("start_y"),
      poseColumn<&Problem::start, &core::Pose::z>("start_z"),
      poseColumn<&Problem::start, &core::Pose::roll>("start_roll"),
      poseColumn<&Problem::start, &core::Pose::pitch>("start_pitch"),
      poseColumn<&Problem::start, &core::Pose::yaw>("start_yaw"),
      poseColumn<&Problem::goal, &core::Pose::x>("goal_x"),
      poseColumn<&Problem::goal, &core::Pose::y>("goal_y"),
      poseColumn<&Problem::goal, &core::Pose::z>("goal_z"),
      poseColumn<&Problem::goal, &core::Pose::roll>("goal_roll"),
      poseColumn<&Problem::goal, &core::Pose::pitch>("goal_pitch"),
      poseColumn<&Problem::goal, &core::Pose::yaw>("goal_yaw"),
      {"gt_planner", "TEXT", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.gtPlanner); },
       [](Stmt& q, int c, Problem& p) { p.gtPlanner = q.text(c); }},
      {"gt_time", "REAL", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.gtTime); },
       [](Stmt& q, int c, Problem& p) { p.gtTime = q.real(c); }},
      {"gt_status", "INTEGER",
       [](Stmt& q, int i, const Problem& p) { q.bindInt(i, static_cast<int>(p.gtStatus)); },
       [](Stmt& q, int c, Problem& p) { p.gtStatus = static_cast<RunStatus>(q.integer(c)); }},
      {"gt_length", "REAL", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.gtLength); },
       [](Stmt& q, int c, Problem& p) { p.gtLength = q.real(c); }},
      {"gt_metres", "REAL", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.gtMetricLength); },
       [](Stmt& q, int c, Problem& p) { p.gtMetricLength = q.real(c); }},
      {"gt_smoothness", "REAL", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.gtSmoothness); },
       [](Stmt& q, int c, Problem& p) { p.gtSmoothness = q.real(c); }},
      {"gt_path", "TEXT", [](Stmt& q, int i, const Problem& p) { q.bind(i, posesToJson(p.gtPath)); },
       [](Stmt& q, int c, Problem& p) {
         auto path = posesFromJson(q.text(c));
         if (path) p.gtPath = std::move(path.value());
       }},
      {"gt_raw_path", "TEXT", [](Stmt& q, int i, const Problem& p) { q.bind(i, posesToJson(p.gtRawPath)); },
       [](Stmt& q, int c, Problem& p) {
         auto path = posesFromJson(q.text(c));
         if (path) p.gtRawPath = std::move(path.value());
       }},
      {"gt_degraded", "INTEGER", [](Stmt& q, int i, const Problem& p) { q.bindInt(i, p.gtDegraded ? 1 : 0); },
       [](Stmt& q, int c, Problem& p) { p.gtDegraded = q.integer(c) != 0; }},
      {"gt_method", "TEXT", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.gtMethod); },
       [](Stmt& q, int c, Problem& p) { p.gtMethod = q.text(c); }},
      {"gt_seconds", "REAL", [](Stmt& q, int i, const Problem& p) { q.bind(i, p.gtSeconds); },
       [](Stmt& q, int c, Problem& p) { p.gtSeconds = q.real(c); }},
      {"solvability_seconds", "REAL",
       [](Stmt& q, int i, const Problem& p) { q.bind(i, p.solvabilitySeconds); },
       [](Stmt& q, int c, Problem& p) { p.solvabilitySeconds = q.real(c); }},
  };
  return kColumns;
}

std::string problemsTableSql() {
  std::string sql =
      "CREATE TABLE IF NOT EXISTS vb_problems (id INTEGER PRIMARY KEY AUTOINCREMENT, "
      "experimentid INTEGER REFERENCES experiments(id)";
  for (const ProblemColumn& c : problemColumns()) sql += ", " + c.name + " " + c.type;
  return sql + ", UNIQUE (space, idx));";
}

// `present` says whether a column exists: a database from before a column reads it as NULL.
template <typename Present>
std::string problemSelectSql(Present present) {
  std::string sql = "SELECT id";
  for (const ProblemColumn& c : problemColumns()) sql += ", " + (present(c.name) ? c.name : "NULL");
  return sql + " FROM vb_problems";
}

Problem readProblem(Stmt& q) {
  Problem p;
  p.id = q.integer(0);
  int c = 1;
  for (const ProblemColumn& col : problemColumns()) col.read(q, c++, p);
  return p;
}

std::string runsTableSql() {
  std::string sql =
      "CREATE TABLE IF NOT EXISTS runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, "
      "plannerid INTEGER";
  for (const RunColumn& c : runColumns()) sql += ", " + c.column() + " " + c.type;
  sql +=
      ", seed INTEGER, vb_problem_id INTEGER, failure TEXT, vb_stderr TEXT, cores TEXT"
      ", FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE"
      ", FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);"
      "CREATE UNIQUE INDEX IF NOT EXISTS vb_runs_key ON runs (experimentid, plannerid, problem, run);"
      // The views ompl_benchmark_statistics adds and Planner Arena reads. voxbench stores one
      // configuration per planner name, so each planner's configuration is its best one.
      "CREATE VIEW IF NOT EXISTS bestPlannerConfigsPerExperiment AS "
      "SELECT plannerid, experimentid, AVG(solved) AS avg_solved, AVG(time) AS avg_total_time "
      "FROM runs GROUP BY plannerid, experimentid ORDER BY avg_solved DESC, avg_total_time ASC;"
      "CREATE VIEW IF NOT EXISTS bestPlannerConfigs AS "
      "SELECT plannerid, AVG(solved) AS avg_solved, AVG(time) AS avg_total_time "
      "FROM runs GROUP BY plannerid ORDER BY avg_solved DESC, avg_total_time ASC;";
  return sql;
}

}  // namespace

ResultStore::ResultStore(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}
ResultStore::ResultStore(ResultStore&& o) noexcept : db_(o.db_), path_(std::move(o.path_)) {
  o.db_ = nullptr;
}
ResultStore& ResultStore::operator=(ResultStore&& o) noexcept {
  if (this != &o) {
    sqlite3_close(db_);
    db_ = o.db_;
    path_ = std::move(o.path_);
    o.db_ = nullptr;
  }
  return *this;
}
ResultStore::~ResultStore() {
  sqlite3_close(db_);
}

core::Error ResultStore::sqlError(const std::string& what) const {
  return core::Error{path_.string() + ": " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "no database")};
}

core::Status ResultStore::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    return core::Error{path_.string() + ": " + msg};
  }
  return {};
}

core::Result<ResultStore> ResultStore::open(const std::filesystem::path& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return core::Error{path.string() + ": cannot open results database: " + msg};
  }
  ResultStore store(db, path);
  sqlite3_busy_timeout(db, 5000);
  // A non-empty database voxbench did not create is refused before anything is written to it.
  {
    Stmt q(db,
           "SELECT group_concat(name, ', '), max(name = 'vb_meta') FROM sqlite_master WHERE type = 'table'");
    if (q.ok() && q.step() == SQLITE_ROW && !q.text(0).empty() && q.integer(1) == 0) {
      return core::Error{path.string() + ": a SQLite database that voxbench did not create (tables: " +
                         q.text(0) + "); refusing to add tables to it: choose another --out"};
    }
  }
  if (auto s = store.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;"); !s) {
    return core::Error{path.string() + ": not a usable SQLite database (" + s.error().message + ")"};
  }
  if (auto s = store.createSchema(); !s) return s.error();
  return store;
}

core::Status ResultStore::makeSelfContained() {
  // Every committed page into the main file, then rollback-journal mode: no -wal or -shm file
  // is needed to open it, also from a read-only folder.
  if (auto s = exec("PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode=DELETE;"); !s) {
    return core::Error{path_.string() +
                       ": cannot checkpoint the database into one file: " + s.error().message};
  }
  return {};
}

core::Status ResultStore::snapshotTo(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) {
    return core::Error{file.string() + ": exists already; choose a new file for the snapshot"};
  }
  Stmt q(db_, "VACUUM INTO ?");
  q.bind(1, file.string());
  if (!q.ok() || q.step() != SQLITE_DONE) return sqlError("cannot write the snapshot " + file.string());
  sqlite3* out = nullptr;
  const bool ok = sqlite3_open_v2(file.c_str(), &out, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK &&
                  sqlite3_exec(out, "PRAGMA journal_mode=DELETE;", nullptr, nullptr, nullptr) == SQLITE_OK;
  const std::string msg = out ? sqlite3_errmsg(out) : "out of memory";
  sqlite3_close(out);
  if (!ok) return core::Error{file.string() + ": cannot set the snapshot's journal mode: " + msg};
  return {};
}

namespace {

// "file:" URI of `path` with `?immutable=1`: '%', '?' and '#' escaped.
std::string immutableUri(const std::filesystem::path& path) {
  std::string uri = "file:";
  for (char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(c));
      uri += buf;
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

core::Result<ResultStore> ResultStore::openReadOnly(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return core::Error{path.string() + ": results database not found"};
  sqlite3* db = nullptr;
  // A WAL database in a folder we cannot write (a read-only copy, a mount) cannot make its -shm
  // file and does not open read-only; opened as immutable it does (nothing writes it meanwhile).
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const bool immutable = ::access(dir.c_str(), W_OK) != 0;
  const std::string name = immutable ? immutableUri(path) : path.string();
  const int flags = SQLITE_OPEN_READONLY | (immutable ? SQLITE_OPEN_URI : 0);
  if (sqlite3_open_v2(name.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return core::Error{path.string() + ": cannot open results database: " + msg};
  }
  ResultStore store(db, path);
  sqlite3_busy_timeout(db, 5000);
  Stmt check(db, "SELECT count(*) FROM sqlite_master WHERE name IN ('runs','experiments','vb_problems')");
  if (!check.ok() || check.step() != SQLITE_ROW) {
    return core::Error{path.string() + ": not a voxbench results database (" + sqlite3_errmsg(db) + ")"};
  }
  if (check.integer(0) < 3)
    return core::Error{path.string() + ": not a voxbench results database (tables missing)"};
  return store;
}

core::Status ResultStore::createSchema() {
  Transaction tx(*this);
  core::Status schema = tx.begin("BEGIN;");
  if (schema) schema = exec(std::string(kSchema) + problemsTableSql() + runsTableSql());
  if (!schema)
    return core::Error{path_.string() + ": cannot create the results schema: " + schema.error().message};
  // Databases from before vb_paths.interpolated, runs.cores and vb_bounds.upper_bound_path get the
  // columns (empty for their rows).
  for (const auto& [table, column] : {std::pair<const char*, const char*>{"vb_paths", "interpolated"},
                                      std::pair<const char*, const char*>{"runs", "cores"},
                                      std::pair<const char*, const char*>{"vb_bounds", "upper_bound_path"}}) {
    if (hasColumn(table, column)) continue;
    if (auto s = exec(std::string("ALTER TABLE ") + table + " ADD COLUMN " + column + " TEXT;"); !s) {
      return s.error();
    }
  }
  // Databases from before a vb_problems column get it (NULL for their problems).
  for (const ProblemColumn& c : problemColumns()) {
    if (hasColumn("vb_problems", c.name)) continue;
    if (auto s = exec("ALTER TABLE vb_problems ADD COLUMN " + c.name + " " + c.type + ";"); !s)
      return s.error();
  }
  // Databases from before a run column was added get it (NULL for their runs).
  for (const RunColumn& c : runColumns()) {
    if (hasColumn("runs", c.column())) continue;
    if (auto s = exec("ALTER TABLE runs ADD COLUMN " + c.column() + " " + c.type + ";"); !s) return s.error();
  }
  // Databases from before runs.vb_stderr get the column (empty for their runs).
  if (!hasColumn("runs", "vb_stderr")) {
    if (auto s = exec("ALTER TABLE runs ADD COLUMN vb_stderr TEXT;"); !s) return s.error();
  }
  // OMPL's status enum, plus voxbench's out-of-memory value.
  Stmt ins(db_, "INSERT OR IGNORE INTO enums VALUES ('status', ?, ?)");
  for (int v = 0; v < kRunStatusCount; ++v) {
    ins.bindInt(1, v);
    ins.bind(2, std::string(statusName(static_cast<RunStatus>(v))));
    if (ins.step() != SQLITE_DONE) return sqlError("cannot write enums");
    ins.reset();
  }
  return tx.commit();
}

core::Result<std::vector<std::pair<std::string, std::string>>> ResultStore::metaEntries() {
  Stmt q(db_, "SELECT key, value FROM vb_meta ORDER BY key");
  if (!q.ok()) return sqlError("cannot read vb_meta");
  std::vector<std::pair<std::string, std::string>> out;
  while (q.step() == SQLITE_ROW) out.emplace_back(q.text(0), q.text(1));
  return out;
}

core::Result<std::optional<std::string>> ResultStore::meta(const std::string& key) {
  Stmt q(db_, "SELECT value FROM vb_meta WHERE key = ?");
  if (!q.ok()) return sqlError("cannot read vb_meta");
  q.bind(1, key);
  const int rc = q.step();
  if (rc == SQLITE_ROW) return std::optional<std::string>(q.text(0));
  if (rc == SQLITE_DONE) return std::optional<std::string>();
  return sqlError("cannot read vb_meta");
}

core::Status ResultStore::setMeta(const std::string& key, const std::string& value) {
  Stmt q(db_, "INSERT OR REPLACE INTO vb_meta (key, value) VALUES (?, ?)");
  q.bind(1, key);
  q.bind(2, value);
  if (!q.ok() || q.step() != SQLITE_DONE) return sqlError("cannot write vb_meta");
  return {};
}

core::Result<std::int64_t> ResultStore::ensureExperiment(const ExperimentRow& row) {
  // The check and the insert in one write transaction: two writers cannot both insert.
  Transaction tx(*this);
  if (auto s = tx.begin(); !s) return s.error();
  std::int64_t id = 0;
  {
    Stmt q(db_, "SELECT id FROM experiments WHERE name = ?");
    if (!q.ok()) return sqlError("cannot read experiments");
    q.bind(1, row.name);
    if (q.step() == SQLITE_ROW) id = q.integer(0);
  }
  if (id == 0) {
    Stmt q(db_,
           "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, "
           "cpuinfo, date, seed, setup) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
    q.bind(1, row.name);
    q.bind(2, row.totalTime);
    q.bind(3, row.timeLimit);
    q.bind(4, row.memoryLimit);
    q.bindInt(5, row.runCount);
    q.bind(6, row.version);
    q.bind(7, row.hostname);
    q.bind(8, row.cpuinfo);
    q.bind(9, row.date);
    q.bind(10, row.seed);
    q.bind(11, row.setup);
    if (!q.ok() || q.step() != SQLITE_DONE) return sqlError("cannot write experiments");
    id = static_cast<std::int64_t>(sqlite3_last_insert_rowid(db_));
  }
  if (auto s = tx.commit(); !s) return sqlError("cannot commit experiments");
  return id;
}

core::Status ResultStore::clearExperiment() {
  Transaction tx(*this);
  if (auto s = tx.begin(); !s) return s.error();
  if (auto s = exec("DELETE FROM progress; DELETE FROM vb_paths; DELETE FROM runs; DELETE FROM vb_problems; "
                    "DELETE FROM vb_rejected; DELETE FROM vb_bounds; DELETE FROM plannerConfigs; "
                    "DELETE FROM experiments; DELETE FROM vb_meta;");
      !s) {
    return s.error();
  }
  return tx.commit();
}

core::Status ResultStore::setExperimentTotalTime(std::int64_t experimentId, double seconds) {
  Stmt q(db_, "UPDATE experiments SET totaltime = ? WHERE id = ?");
  q.bind(1, seconds);
  q.bindInt(2, experimentId);
  if (!q.ok() || q.step() != SQLITE_DONE) return sqlError("cannot update experiments");
  return {};
}

core::Result<std::int64_t> ResultStore::ensurePlanner(const std::string& name, const std::string& settings) {
  Transaction tx(*this);
  if (auto s = tx.begin(); !s) return s.error();
  std::int64_t id = 0;
  {
    Stmt q(db_, "SELECT id FROM plannerConfigs WHERE name = ? AND settings = ?");
    if (!q.ok()) return sqlError("cannot read plannerConfigs");
    q.bind(1, name);
    q.bind(2, settings);
    if (q.step() == SQLITE_ROW) id = q.integer(0);
  }
  if (id == 0) {
    Stmt q(db_, "INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)");
    q.bind(1, name);
    q.bind(2, settings);
    if (!q.ok() || q.step() != SQLITE_DONE) return sqlError("cannot write plannerConfigs");
    id = static_cast<std::int64_t>(sqlite3_last_insert_rowid(db_));
  }
  if (auto s = tx.commit(); !s) return sqlError("cannot commit plannerConfigs");
  return id;
}

core::Result<std::int64_t> ResultStore::insertProblem(std::int64_t experimentId, Problem& p) {
  std::string names = "experimentid", values = "?";
  for (const ProblemColumn& c : problemColumns()) {
    names += ", " + c.name;
    values += ",?";
  }
  Stmt q(db_, "INSERT INTO vb_problems (" + names + ") VALUES (" + values + ")");
  q.bindInt(1, experimentId);
  int i = 2;
  for (const ProblemColumn& c : problemColumns()) c.bind(q, i++, p);
  if (!q.ok() || q.step() != SQLITE_DONE) return sqlError("cannot write vb_problems");
  p.id = static_cast<std::int64_t>(sqlite3_last_insert_rowid(db_));
  return p.id;
}

core::Status ResultStore::insertRejected(const std::string& space, int index, int attempt,
                                         const std::string& reason) {
  Stmt q(db_, "INSERT INTO vb_rejected (space, idx, attempt, reason) VALUES (?,?,?,?)");
  q.bind(1, space);
  q.bindInt(2, index);
  q.bindInt(3, attempt);
  q.bind(4, reason);
  if (!q.ok() || q.step() != SQLITE_DONE) return sqlError("cannot write vb_rejected");
  return {};
}

core::Result<std::int64_t> ResultStore::insertRun(std::int64_t experimentId, std::int64_t plannerId,
                                                  std::int64_t problemId, const RunRecord& run) {
  const auto& cols = runColumns();
  std::string sql = "INSERT INTO runs (experimentid, plannerid";
  std::string values = "?,?";
  for (const RunColumn& c : cols) {
    sql += ", " + c.column();
    values += ",?";
  }
  sql += ", seed, vb_problem_id, failure, vb_stderr, cores) VALUES (" + values + ",?,?,?,?,?)";
  Transaction tx(*this);
  if (auto s = tx.begin(); !s) return s.error();
  std::int64_t runId = 0;
  {
    Stmt q(db_, sql);
    if (!q.ok()) return sqlError("cannot prepare the runs insert");
    int i = 1;
    q.bindInt(i++, experimentId);
    q.bindInt(i++, plannerId);
    for (const RunColumn& c : cols) q.bind(i++, c.value(run));
    q.bindInt(i++, static_cast<std::int64_t>(run.seed));
    q.bindInt(i++, problemId);
    q.bind(i++, run.failure);
    q.bind(i++, run.stderrText);
    q.bind(i++, run.cores);
    if (q.step() != SQLITE_DONE) return sqlError("cannot write runs");
    runId = static_cast<std::int64_t>(sqlite3_last_insert_rowid(db_));
  }
  {
    Stmt q(db_, "INSERT OR REPLACE INTO progress (runid, time, best_cost) VALUES (?,?,?)");
    for (const ProgressPoint& p : run.progress) {
      q.bindInt(1, runId);
      q.bind(2, p.time);
      q.bind(3, p.bestCost);
      if (q.step() != SQLITE_DONE) return sqlError("cannot write progress");
      q.reset();
    }
  }
  {
    Stmt q(db_, "INSERT INTO vb_paths (runid, states, interpolated) VALUES (?, ?, ?)");
    q.bindInt(1, runId);
    q.bind(2, posesToJson(run.path));
    q.bind(3, posesToJson(run.interpolatedPath));
    if (q.step() != SQLITE_DONE) return sqlError("cannot write vb_paths");
  }
  if (auto s = tx.commit(); !s) return sqlError("cannot commit the run");
  return runId;
}

core::Result<std::vector<ExperimentRow>> ResultStore::experiments() {
  Stmt q(db_,
         "SELECT id, name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, "
         "seed, setup FROM experiments ORDER BY id");
  if (!q.ok()) return sqlError("cannot read experiments");
  std::vector<ExperimentRow> out;
  while (q.step() == SQLITE_ROW) {
    ExperimentRow r;
    r.id = q.integer(0);
    r.name = q.text(1);
    r.totalTime = q.real(2);
    r.timeLimit = q.real(3);
    r.memoryLimit = q.real(4);
    r.runCount = static_cast<int>(q.integer(5));
    r.version = q.text(6);
    r.hostname = q.text(7);
    r.cpuinfo = q.text(8);
    r.date = q.text(9);
    r.seed = q.text(10);
    r.setup = q.text(11);
    out.push_back(std::move(r));
  }
  return out;
}

core::Result<std::vector<PlannerRow>> ResultStore::planners() {
  Stmt q(db_, "SELECT id, name, settings FROM plannerConfigs ORDER BY id");
  if (!q.ok()) return sqlError("cannot read plannerConfigs");
  std::vector<PlannerRow> out;
  while (q.step() == SQLITE_ROW) out.push_back({q.integer(0), q.text(1), q.text(2)});
  return out;
}

core::Result<std::optional<Problem>> ResultStore::findProblem(const std::string& space, int index) {
  Stmt q(db_, problemSelectSql([this](const std::string& c) { return hasColumn("vb_problems", c); }) +
                  " WHERE space = ? AND idx = ?");
  if (!q.ok()) return sqlError("cannot read vb_problems");
  q.bind(1, space);
  q.bindInt(2, index);
  if (q.step() == SQLITE_ROW) return std::optional<Problem>(readProblem(q));
  return std::optional<Problem>();
}

core::Result<std::vector<Problem>> ResultStore::problems() {
  Stmt q(db_, problemSelectSql([this](const std::string& c) { return hasColumn("vb_problems", c); }) +
                  " ORDER BY id");
  if (!q.ok()) return sqlError("cannot read vb_problems");
  std::vector<Problem> out;
  while (q.step() == SQLITE_ROW) out.push_back(readProblem(q));
  return out;
}

core::Status ResultStore::putBounds(const ProblemBounds& b) {
  Stmt q(
      db_,
      "INSERT OR REPLACE INTO vb_bounds (space, idx, lower_bound, lower_bound_method, lower_bound_seconds, "
      "upper_bound, upper_bound_source, gap, upper_bound_path) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!q.ok()) return sqlError("cannot write vb_bounds");
  q.bind(1, b.space);
  q.bindInt(2, b.index);
  q.bind(3, b.lower);
  q.bind(4, b.lowerMethod);
  q.bind(5, b.lowerSeconds);
  q.bind(6, b.upper);
  q.bind(7, b.upperSource);
  q.bind(8, b.gap());
  q.bind(9, posesToJson(b.upperPath));
  if (q.step() != SQLITE_DONE) return sqlError("cannot write vb_bounds");
  return {};
}

core::Result<std::vector<ProblemBounds>> ResultStore::bounds() {
  std::vector<ProblemBounds> out;
  Stmt exists(db_, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'vb_bounds'");
  if (!exists.ok()) return sqlError("cannot read the schema");
  if (exists.step() != SQLITE_ROW) return out;  // a database from before the bounds
  // Read-only databases from before upper_bound_path read it empty.
  const bool withPath = hasColumn("vb_bounds", "upper_bound_path");
  Stmt q(db_,
         std::string("SELECT space, idx, lower_bound, lower_bound_method, lower_bound_seconds, upper_bound, "
                     "upper_bound_source, ") +
             (withPath ? "upper_bound_path" : "''") + " FROM vb_bounds ORDER BY space, idx");
  if (!q.ok()) return sqlError("cannot read vb_bounds");
  while (q.step() == SQLITE_ROW) {
    ProblemBounds b;
    b.space = q.text(0);
    b.index = static_cast<int>(q.integer(1));
    b.lower = q.real(2);
    b.lowerMethod = q.text(3);
    b.lowerSeconds = q.real(4);
    b.upper = q.real(5);
    b.upperSource = q.text(6);
    if (const std::string path = q.text(7); !path.empty()) {
      auto poses = posesFromJson(path);
      if (!poses)
        return core::Error{path_.string() + ": vb_bounds.upper_bound_path of " + b.space + " problem " +
                           std::to_string(b.index) + ": " + poses.error().message};
      b.upperPath = std::move(poses.value());
    }
    out.push_back(std::move(b));
  }
  return out;
}

core::Result<bool> ResultStore::hasRun(std::int64_t experimentId, std::int64_t plannerId, int problemIndex,
                                       int runIndex) {
  Stmt q(db_, "SELECT 1 FROM runs WHERE experimentid = ? AND plannerid = ? AND problem = ? AND run = ?");
  if (!q.ok()) return sqlError("cannot read runs");
  q.bindInt(1, experimentId);
  q.bindInt(2, plannerId);
  q.bindInt(3, problemIndex);
  q.bindInt(4, runIndex);
  return q.step() == SQLITE_ROW;
}

bool ResultStore::hasColumn(const std::string& table, const std::string& column) {
  Stmt q(db_, "SELECT count(*) FROM pragma_table_info(?) WHERE name = ?");
  q.bind(1, table);
  q.bind(2, column);
  return q.ok() && q.step() == SQLITE_ROW && q.integer(0) > 0;
}

core::Result<std::size_t> ResultStore::runCount() {
  Stmt q(db_, "SELECT count(*) FROM runs");
  if (!q.ok() || q.step() != SQLITE_ROW) return sqlError("cannot read runs");
  return static_cast<std::size_t>(q.integer(0));
}

core::Result<std::vector<StoredRun>> ResultStore::runs(std::optional<std::int64_t> experimentId) {
  const auto& cols = runColumns();
  // Databases written before runs.cores existed (opened read-only) have no cores.
  std::string sql =
      "SELECT r.id, r.experimentid, r.plannerid, r.vb_problem_id, r.seed, r.failure, p.name, e.name, " +
      std::string(hasColumn("runs", "vb_stderr") ? "r.vb_stderr" : "''") +  // older databases have none
      std::string(hasColumn("runs", "cores") ? ", r.cores" : ", ''");
  // A database from before a column was added (opened read-only, not migrated) reads it as NULL.
  for (const RunColumn& c : cols) sql += hasColumn("runs", c.column()) ? ", r." + c.column() : ", NULL";
  sql +=
      " FROM runs r JOIN plannerConfigs p ON p.id = r.plannerid JOIN experiments e ON e.id = r.experimentid";
  if (experimentId) sql += " WHERE r.experimentid = ?";
  sql += " ORDER BY r.id";
  Stmt q(db_, sql);
  if (!q.ok()) return sqlError("cannot read runs");
  if (experimentId) q.bindInt(1, *experimentId);
  std::vector<StoredRun> out;
  std::map<std::int64_t, std::size_t> byId;
  while (q.step() == SQLITE_ROW) {
    StoredRun s;
    s.id = q.integer(0);
    s.experimentId = q.integer(1);
    s.plannerId = q.integer(2);
    s.problemId = q.integer(3);
    s.record.seed = static_cast<std::uint64_t>(q.integer(4));
    s.record.failure = q.text(5);
    s.record.planner = q.text(6);
    s.record.space = q.text(7);
    s.record.stderrText = q.text(8);
    s.record.cores = q.text(9);
    int c = 10;
    for (const RunColumn& col : cols) col.set(s.record, q.optReal(c++));
    byId[s.id] = out.size();
    out.push_back(std::move(s));
  }
  {
    Stmt p(db_, "SELECT runid, time, best_cost FROM progress ORDER BY runid, time");
    if (!p.ok()) return sqlError("cannot read progress");
    while (p.step() == SQLITE_ROW) {
      auto it = byId.find(p.integer(0));
      if (it != byId.end()) out[it->second].record.progress.push_back({p.real(1), p.real(2)});
    }
  }
  {
    // Databases written before vb_paths.interpolated existed have only the states.
    const bool hasDense = hasColumn("vb_paths", "interpolated");
    Stmt p(db_, hasDense ? "SELECT runid, states, interpolated FROM vb_paths"
                         : "SELECT runid, states FROM vb_paths");
    if (!p.ok()) return sqlError("cannot read vb_paths");
    while (p.step() == SQLITE_ROW) {
      auto it = byId.find(p.integer(0));
      if (it == byId.end()) continue;
      auto path = posesFromJson(p.text(1));
      if (!path)
        return core::Error{path_.string() + ": run " + std::to_string(it->first) + ": " +
                           path.error().message};
      out[it->second].record.path = std::move(path.value());
      if (hasDense && !p.text(2).empty()) {
        auto dense = posesFromJson(p.text(2));
        if (!dense)
          return core::Error{path_.string() + ": run " + std::to_string(it->first) + ": " +
                             dense.error().message};
        out[it->second].record.interpolatedPath = std::move(dense.value());
      }
    }
  }
  return out;
}

}  // namespace voxbench::bench
