#include "db/database.h"

#include "db/entries.h"
#include "db/preset.h"

#include <fmt/format.h>
#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include <tbb/parallel_for.h>
#include <type_traits>

#include <chrono>
#include <cstring>

#include "common/error.h"
#include "common/version.h"
#include "reeb/mrg_io.h"
#include "reeb/params.h"

namespace topomatch {

namespace {

constexpr int k_busy_timeout_ms = 10000;

const char* k_schema = R"sql(
CREATE TABLE meta(
  key TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);
CREATE TABLE models(
  id INTEGER PRIMARY KEY,
  path TEXT NOT NULL UNIQUE,
  name TEXT NOT NULL,
  hash TEXT NOT NULL,
  size INTEGER NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
  error TEXT,
  vertices INTEGER NOT NULL,
  triangles INTEGER NOT NULL,
  vertices_resampled INTEGER NOT NULL,
  dropped_triangles INTEGER NOT NULL,
  welded_vertices INTEGER NOT NULL,
  shortcut_edges INTEGER NOT NULL,
  base_vertices INTEGER NOT NULL,
  components INTEGER NOT NULL,
  area REAL NOT NULL,
  rnodes INTEGER NOT NULL,
  mrg BLOB,
  d2 BLOB,
  build_ms REAL NOT NULL,
  indexed_at INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX models_by_name ON models(name);
)sql";

// Schema version 2: the search index, one row per model with an MRG, written
// in the transaction of its models row. Small rows first (names and range
// sums, read whole by every search), the packed MRGs apart (read by path for
// the candidates the bound keeps). The index models_search answers "which ok
// rows lack an index row or a descriptor" without reading the large rows.
const char* k_index_schema = R"sql(
CREATE TABLE IF NOT EXISTS search_sums(
  path TEXT PRIMARY KEY NOT NULL,
  name TEXT NOT NULL,
  sums BLOB NOT NULL
);
CREATE TABLE IF NOT EXISTS search_mrg(
  path TEXT PRIMARY KEY NOT NULL,
  packed BLOB NOT NULL
);
CREATE INDEX IF NOT EXISTS models_search ON models(status, path, mrg IS NULL, d2 IS NULL);
)sql";

constexpr std::int32_t k_first_schema_version = 1;  // no search index: still read, upgraded by open_for_writing

// models.indexed_at came within schema version 2, with a default: files
// without it are read (their rows count as written at time 0), and
// open_for_writing adds it. Older writers that name their columns leave it 0.
const char* k_add_indexed_at = "ALTER TABLE models ADD COLUMN indexed_at INTEGER NOT NULL DEFAULT 0";

const char* k_columns =
    "path, name, hash, size, status, error, vertices, triangles, vertices_resampled, dropped_triangles, "
    "welded_vertices, shortcut_edges, base_vertices, components, area, rnodes, mrg, d2, build_ms";

nlohmann::json to_json(const DatabaseParams& p) {
  // A json (not ordered) object: keys sorted, so the stored text is canonical.
  return {{"mrg", nlohmann::json(mrg_params_to_json(p.mrg))},
          {"d2", {{"pairs", p.d2.pairs}, {"bins", p.d2.bins}, {"max_ratio", p.d2.max_ratio}, {"seed", p.d2.seed}}}};
}

DatabaseParams params_from_json(const nlohmann::json& j) {
  DatabaseParams p;
  // Keys of later MRG format versions may be absent (databases written before them): today's defaults.
  p.mrg = mrg_params_from_json(nlohmann::ordered_json(j.at("mrg")), 1, "database params");
  const auto& d = j.at("d2");
  p.d2.pairs = d.at("pairs").get<std::uint32_t>();
  p.d2.bins = d.at("bins").get<std::uint32_t>();
  p.d2.max_ratio = d.at("max_ratio").get<double>();
  p.d2.seed = d.at("seed").get<std::uint64_t>();
  return p;
}

// ", those of --preset NAME" when a preset builds MRGs with `mrg`.
std::string preset_hint(const MrgParams& mrg) {
  for (const std::string& name : preset_names())
    if (mrg_params(preset_configuration(name).pipeline) == mrg) return ", those of --preset " + name;
  return "";
}

// RAII connection and statements; every failure becomes a DatabaseError
// naming the file.
class Connection {
public:
  Connection(const std::filesystem::path& path, int flags) : path_(path.string()) {
    int rc = sqlite3_open_v2(path_.c_str(), &db_, flags, nullptr);
    if (rc != SQLITE_OK) {
      std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
      sqlite3_close_v2(db_);
      db_ = nullptr;
      throw DatabaseError(fmt::format("{}: cannot open: {}", path_, msg));
    }
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, k_busy_timeout_ms);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection() { sqlite3_close_v2(db_); }

  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& context) const {
    int code = sqlite3_errcode(db_) & 0xff;
    std::string reason = sqlite3_errmsg(db_);
    if (code == SQLITE_NOTADB) reason = "not a topomatch database (not an SQLite database at all)";
    else if (code == SQLITE_CORRUPT) reason = "the database file is corrupt (" + reason + ")";
    throw DatabaseError(fmt::format("{}: {}: {}", path_, context, reason));
  }
  void exec(const char* sql, const std::string& context) const {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      sqlite3_free(err);
      fail(context);
    }
  }

private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
public:
  Statement(const Connection& c, const std::string& sql, std::string context) : c_(c), context_(std::move(context)) {
    if (sqlite3_prepare_v2(c.get(), sql.c_str(), int(sql.size()), &s_, nullptr) != SQLITE_OK) c.fail(context_);
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(s_); }

  /// True while a row is available.
  bool step() {
    int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    c_.fail(context_);
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  void bind(int i, const std::string& v) { check(sqlite3_bind_text(s_, i, v.data(), int(v.size()), SQLITE_TRANSIENT)); }
  void bind(int i, std::int64_t v) { check(sqlite3_bind_int64(s_, i, v)); }
  void bind(int i, double v) { check(sqlite3_bind_double(s_, i, v)); }
  void bind_null(int i) { check(sqlite3_bind_null(s_, i)); }
  void bind_blob(int i, const void* data, std::size_t n) {
    if (n == 0) return bind_null(i);
    check(sqlite3_bind_blob64(s_, i, data, n, SQLITE_TRANSIENT));
  }
  std::int64_t integer(int i) const { return sqlite3_column_int64(s_, i); }
  double real(int i) const { return sqlite3_column_double(s_, i); }
  bool is_null(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL; }
  std::string text(int i) const {
    const unsigned char* t = sqlite3_column_text(s_, i);
    return t ? std::string(reinterpret_cast<const char*>(t), std::size_t(sqlite3_column_bytes(s_, i))) : std::string();
  }
  template <class Byte>
  std::vector<Byte> blob(int i) const {
    const void* p = sqlite3_column_blob(s_, i);
    std::size_t n = std::size_t(sqlite3_column_bytes(s_, i));
    std::vector<Byte> out(n);
    if (n) std::memcpy(out.data(), p, n);
    return out;
  }

private:
  void check(int rc) {
    if (rc != SQLITE_OK) c_.fail(context_);
  }
  const Connection& c_;
  sqlite3_stmt* s_ = nullptr;
  std::string context_;
};

std::int64_t pragma_int(const Connection& c, const char* pragma) {
  Statement s(c, fmt::format("PRAGMA {}", pragma), fmt::format("reading PRAGMA {}", pragma));
  if (!s.step()) c.fail(fmt::format("reading PRAGMA {}", pragma));
  return s.integer(0);
}

// Result of checking an existing file without writing to it.
struct Checked {
  bool empty = false;  // an SQLite file with no schema at all (e.g. 0 bytes)
  DatabaseParams params;
  std::int32_t version = database_schema_version;
  bool has_indexed_at = true;
};

// Integrity of the b-trees: the whole file, or (OpenCheck::search_index, schema
// 2) only the tables a search reads whole.
void check_integrity(const Connection& c, const char* table) {
  Statement check(c, table ? fmt::format("PRAGMA quick_check({})", table) : std::string("PRAGMA quick_check"),
                  "checking integrity");
  std::string first;
  if (check.step()) first = check.text(0);
  if (first != "ok") throw DatabaseError(fmt::format("{}: the database file is corrupt ({})", c.path(), first));
}

Checked check_existing(const Connection& c, OpenCheck scope = OpenCheck::whole_file) {
  Checked out;
  const std::string& path = c.path();
  std::int64_t app_id = pragma_int(c, "application_id");
  Statement objects(c, "SELECT count(*) FROM sqlite_master", "reading the schema");
  objects.step();
  std::int64_t object_count = objects.integer(0);
  if (app_id == 0 && object_count == 0) {
    out.empty = true;
    return out;
  }
  if (app_id != database_application_id)
    throw DatabaseError(fmt::format("{}: not a topomatch database (application id {:#x}, expected {:#x})", path,
                                    std::uint32_t(app_id), std::uint32_t(database_application_id)));
  std::int64_t version = pragma_int(c, "user_version");
  if (scope == OpenCheck::search_index && version >= 2) {
    check_integrity(c, "meta");
    check_integrity(c, "search_sums");
  } else {
    check_integrity(c, nullptr);
  }
  if (version < k_first_schema_version || version > database_schema_version)
    throw DatabaseError(fmt::format("{}: schema version {} is not supported (this topomatch reads versions {} to {}){}",
                                    path, version, k_first_schema_version, database_schema_version,
                                    version > database_schema_version ? "; it was written by a newer topomatch" : ""));
  out.version = static_cast<std::int32_t>(version);
  std::map<std::string, std::string> meta;
  {
    Statement s(c, "SELECT key, value FROM meta", "reading the meta table");
    while (s.step()) meta[s.text(0)] = s.text(1);
  }
  if (meta["format"] != "topomatch-db")
    throw DatabaseError(fmt::format("{}: not a topomatch database (meta table has no format 'topomatch-db')", path));
  try {
    out.params = params_from_json(nlohmann::json::parse(meta.at("params")));
  } catch (const std::exception& e) {
    throw DatabaseError(fmt::format("{}: the meta table's build parameters are unreadable ({})", path, e.what()));
  }
  // The columns this version reads must all be there.
  Statement probe(c, fmt::format("SELECT {} FROM models LIMIT 0", k_columns), "reading the models table");
  probe.step();
  Statement column(c, "SELECT count(*) FROM pragma_table_info('models') WHERE name = 'indexed_at'",
                   "reading the models table");
  column.step();
  out.has_indexed_at = column.integer(0) != 0;
  if (out.version >= 2) {
    Statement sums(c, "SELECT path, name, sums FROM search_sums LIMIT 0", "reading the search index");
    sums.step();
    Statement mrgs(c, "SELECT path, packed FROM search_mrg LIMIT 0", "reading the search index");
    mrgs.step();
  }
  return out;
}

void write_meta(const Connection& c, const DatabaseParams& params) {
  Statement s(c, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)", "writing the meta table");
  for (auto [k, v] : std::initializer_list<std::pair<const char*, std::string>>{
           {"format", "topomatch-db"},
           {"schema_version", std::to_string(database_schema_version)},
           {"params", to_json(params).dump()},
           {"written_by", std::string("topomatch ") + version_string()}}) {
    s.reset();
    s.bind(1, std::string(k));
    s.bind(2, v);
    s.step();
  }
}

}  // namespace

std::string describe(const DatabaseParams& params) { return to_json(params).dump(); }

std::string first_params_difference(const DatabaseParams& a, const DatabaseParams& b) {
  if (std::string mrg = first_param_difference(a.mrg, b.mrg); !mrg.empty()) return mrg;
  if (a.d2.pairs != b.d2.pairs) return fmt::format("d2.pairs {} vs {}", a.d2.pairs, b.d2.pairs);
  if (a.d2.bins != b.d2.bins) return fmt::format("d2.bins {} vs {}", a.d2.bins, b.d2.bins);
  if (a.d2.max_ratio != b.d2.max_ratio) return fmt::format("d2.max_ratio {} vs {}", a.d2.max_ratio, b.d2.max_ratio);
  if (a.d2.seed != b.d2.seed) return fmt::format("d2.seed {} vs {}", a.d2.seed, b.d2.seed);
  return "";
}

struct Database::Impl {
  std::unique_ptr<Connection> connection;
  bool has_index = true;  // schema version >= 2
  bool has_indexed_at = true;
  std::int32_t version = database_schema_version;
};

Database::Database(std::filesystem::path path, std::unique_ptr<Impl> impl, DatabaseParams params)
    : path_(std::move(path)), impl_(std::move(impl)), params_(params) {}
Database::Database(Database&&) noexcept = default;
Database& Database::operator=(Database&&) noexcept = default;
Database::~Database() = default;

Database Database::open(const std::filesystem::path& path, OpenCheck check) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw DatabaseError(fmt::format("{}: no such database file (build one with `topomatch index`)", path.string()));
  auto impl = std::make_unique<Impl>();
  impl->connection = std::make_unique<Connection>(path, SQLITE_OPEN_READONLY);
  Checked checked = check_existing(*impl->connection, check);
  if (checked.empty)
    throw DatabaseError(fmt::format("{}: empty database (build one with `topomatch index`)", path.string()));
  impl->has_index = checked.version >= 2;
  impl->has_indexed_at = checked.has_indexed_at;
  impl->version = checked.version;
  return Database(path, std::move(impl), checked.params);
}

std::int32_t Database::schema_version() const { return impl_->version; }

Database Database::open_for_writing(const std::filesystem::path& path, const DatabaseParams& params, bool rebuild) {
  std::error_code ec;
  bool fresh = !std::filesystem::exists(path, ec);
  std::optional<DatabaseParams> stored;
  std::int32_t version = database_schema_version;
  bool has_indexed_at = true;
  if (!fresh) {
    if (!std::filesystem::is_regular_file(path, ec))
      throw DatabaseError(fmt::format("{}: not a regular file", path.string()));
    Connection ro(path, SQLITE_OPEN_READONLY);
    Checked checked = check_existing(ro);
    fresh = checked.empty;
    if (!fresh) stored = checked.params;
    version = checked.version;
    has_indexed_at = checked.has_indexed_at || fresh;
    if (stored && *stored != params && !rebuild)
      throw DatabaseError(fmt::format(
          "{}: built with other parameters (stored {}{}, requested {}); use the same options or --rebuild to "
          "rebuild it",
          path.string(), describe(*stored), preset_hint(stored->mrg), describe(params)));
  }
  auto impl = std::make_unique<Impl>();
  impl->connection = std::make_unique<Connection>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const Connection& c = *impl->connection;
  c.exec("PRAGMA journal_mode=WAL", "enabling WAL mode");
  c.exec("PRAGMA synchronous=FULL", "setting synchronous mode");
  if (fresh) {
    c.exec("BEGIN IMMEDIATE", "creating the schema");
    // Someone may have created it since the check; then check it again.
    Statement objects(c, "SELECT count(*) FROM sqlite_master", "reading the schema");
    objects.step();
    if (objects.integer(0) != 0) {
      c.exec("ROLLBACK", "creating the schema");
      throw DatabaseError(fmt::format("{}: created by another process meanwhile; run again", path.string()));
    }
    c.exec(fmt::format("PRAGMA application_id={}", database_application_id).c_str(), "creating the schema");
    c.exec(fmt::format("PRAGMA user_version={}", database_schema_version).c_str(), "creating the schema");
    c.exec(k_schema, "creating the schema");
    c.exec(k_index_schema, "creating the schema");
    write_meta(c, params);
    c.exec("COMMIT", "creating the schema");
  } else {
    if (version < 2) {
      // Version 1 to 2 in one transaction: the index tables, empty; models
      // without an index row are decoded from their blobs until indexed again.
      c.exec("BEGIN IMMEDIATE", "upgrading the schema");
      c.exec(k_index_schema, "upgrading the schema");
      c.exec(fmt::format("PRAGMA user_version={}", database_schema_version).c_str(), "upgrading the schema");
      write_meta(c, *stored);
      c.exec("COMMIT", "upgrading the schema");
    }
    if (!has_indexed_at) c.exec(k_add_indexed_at, "adding the column indexed_at");
    if (*stored != params) {
      c.exec("BEGIN IMMEDIATE", "rebuilding");
      c.exec("DELETE FROM models", "rebuilding");
      c.exec("DELETE FROM search_sums", "rebuilding");
      c.exec("DELETE FROM search_mrg", "rebuilding");
      write_meta(c, params);
      c.exec("COMMIT", "rebuilding");
    }
  }
  return Database(path, std::move(impl), params);
}

std::map<std::string, StoredFile> Database::stored_files(bool verify_blobs) const {
  std::map<std::string, StoredFile> out;
  Statement s(
      *impl_->connection,
      fmt::format("SELECT m.path, m.hash, m.status, m.mrg IS NOT NULL, m.d2 IS NOT NULL, {}, {}{} FROM models m",
                  impl_->has_index ? "m.path IN (SELECT path FROM search_sums)" : "0",
                  impl_->has_indexed_at ? "m.indexed_at" : "0", verify_blobs ? ", m.mrg, m.d2" : ""),
      "reading the models table");
  while (s.step()) {
    StoredFile& f = out[s.text(0)] = {
        s.text(1), s.text(2) == "ok", s.integer(3) != 0, s.integer(4) != 0, s.integer(5) != 0, false, s.integer(6)};
    if (!verify_blobs || !f.ok) continue;
    try {
      if (f.has_mrg && !(decode_mrg(s.blob<std::byte>(7)).params == params_.mrg)) f.damaged = true;
      if (f.has_d2) decode_d2(s.blob<std::uint8_t>(8), "D2");
    } catch (const InputError&) {
      f.damaged = true;
    }
  }
  if (verify_blobs && impl_->has_index) {
    Statement index(*impl_->connection,
                    "SELECT s.path, s.sums, p.packed FROM search_sums s LEFT JOIN search_mrg p ON p.path = s.path",
                    "reading the search index");
    while (index.step()) {
      auto it = out.find(index.text(0));
      if (it == out.end() || !it->second.ok) continue;
      ModelRecord row;
      row.search_sums = index.blob<std::byte>(1);
      row.search_mrg = index.blob<std::byte>(2);
      try {
        const Entry e = entry_of_row(std::move(row), params_, it->first);
        if (e.mrg.empty()) throw InputError("no packed MRG");
        (void)e.mrg.prepare(it->first);
      } catch (const InputError&) {
        it->second.damaged = true;
      }
    }
  }
  return out;
}

namespace {

void insert(Statement& s, const ModelRecord& r) {
  s.reset();
  s.bind(1, r.path);
  s.bind(2, r.name);
  s.bind(3, r.hash);
  s.bind(4, std::int64_t(r.size));
  s.bind(5, std::string(r.ok ? "ok" : "failed"));
  if (r.ok) s.bind_null(6);
  else s.bind(6, r.error);
  int column = 7;  // the MeshStats columns, in field order
  for_each_field(r.stats, [&](const char*, const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) s.bind(column++, v);
    else s.bind(column++, std::int64_t(v));
  });
  s.bind(16, std::int64_t(r.rnodes));
  s.bind_blob(17, r.mrg.data(), r.mrg.size());
  s.bind_blob(18, r.d2.data(), r.d2.size());
  s.bind(19, r.build_ms);
  s.bind(20, r.indexed_at);
  s.step();
}

// The search index rows of r: written with its models row, removed when it has none.
void insert_index(Statement& sums, Statement& mrg, Statement& drop_sums, Statement& drop_mrg, const ModelRecord& r) {
  if (r.ok && !r.search_sums.empty() && !r.search_mrg.empty()) {
    sums.reset();
    sums.bind(1, r.path);
    sums.bind(2, r.name);
    sums.bind_blob(3, r.search_sums.data(), r.search_sums.size());
    sums.step();
    mrg.reset();
    mrg.bind(1, r.path);
    mrg.bind_blob(2, r.search_mrg.data(), r.search_mrg.size());
    mrg.step();
    return;
  }
  for (Statement* drop : {&drop_sums, &drop_mrg}) {
    drop->reset();
    drop->bind(1, r.path);
    drop->step();
  }
}

std::string insert_sql() {
  return fmt::format(
      "INSERT OR REPLACE INTO models({}, indexed_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
      "?)",
      k_columns);
}

std::int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void Database::put(const ModelRecord& record) { put_all({record}); }

void Database::put_all(const std::vector<ModelRecord>& records, bool keep_times) {
  const Connection& c = *impl_->connection;
  c.exec("BEGIN IMMEDIATE", "writing a model");
  const std::int64_t now = now_us();
  try {
    Statement s(c, insert_sql(), "writing a model");
    Statement sums(c, "INSERT OR REPLACE INTO search_sums(path, name, sums) VALUES (?, ?, ?)", "writing the index");
    Statement mrg(c, "INSERT OR REPLACE INTO search_mrg(path, packed) VALUES (?, ?)", "writing the index");
    Statement drop_sums(c, "DELETE FROM search_sums WHERE path = ?", "writing the index");
    Statement drop_mrg(c, "DELETE FROM search_mrg WHERE path = ?", "writing the index");
    for (const ModelRecord& r : records) {
      if (keep_times) {
        insert(s, r);
      } else {
        ModelRecord stamped = r;
        stamped.indexed_at = now;
        insert(s, stamped);
      }
      insert_index(sums, mrg, drop_sums, drop_mrg, r);
    }
  } catch (...) {
    sqlite3_exec(c.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  c.exec("COMMIT", "committing a model");
}

std::size_t Database::remove(const std::vector<std::string>& paths) {
  const Connection& c = *impl_->connection;
  std::size_t removed = 0;
  c.exec("BEGIN IMMEDIATE", "removing models");
  try {
    Statement s(c, "DELETE FROM models WHERE path = ?1", "removing a model");
    for (const std::string& path : paths) {
      s.bind(1, path);
      s.step();
      removed += std::size_t(sqlite3_changes(c.get()));
      s.reset();
    }
    // The search index's rows of the removed models go with them.
    if (impl_->has_index)
      for (const char* table : {"search_sums", "search_mrg"}) {
        Statement drop(c, fmt::format("DELETE FROM {} WHERE path = ?1", table), "removing a model's search index");
        for (const std::string& path : paths) {
          drop.bind(1, path);
          drop.step();
          drop.reset();
        }
      }
  } catch (...) {
    sqlite3_exec(c.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  c.exec("COMMIT", "committing the removal");
  return removed;
}

void Database::rename(const std::string& path, const std::string& name) {
  const Connection& c = *impl_->connection;
  c.exec("BEGIN IMMEDIATE", "renaming a model");
  try {
    Statement s(c, "UPDATE models SET name = ?1 WHERE path = ?2", "renaming a model");
    s.bind(1, name);
    s.bind(2, path);
    s.step();
    if (sqlite3_changes(c.get()) != 1)
      throw DatabaseError(fmt::format("{}: no model with path {}", path_.string(), path));
    if (impl_->has_index) {  // searches read names from the index
      Statement index(c, "UPDATE search_sums SET name = ?1 WHERE path = ?2", "renaming a model in the search index");
      index.bind(1, name);
      index.bind(2, path);
      index.step();
    }
  } catch (...) {
    sqlite3_exec(c.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  c.exec("COMMIT", "committing the new name");
}

namespace {

// The row at `s`, a SELECT of k_columns then indexed_at.
ModelRecord row_of(const Statement& s, bool with_blobs) {
  ModelRecord r;
  r.path = s.text(0);
  r.name = s.text(1);
  r.hash = s.text(2);
  r.size = std::uint64_t(s.integer(3));
  r.ok = s.text(4) == "ok";
  r.error = s.text(5);
  int column = 6;  // the MeshStats columns, in field order
  for_each_field(r.stats, [&](const char*, auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>) v = s.real(column++);
    else v = std::uint64_t(s.integer(column++));
  });
  r.rnodes = std::uint64_t(s.integer(15));
  if (with_blobs) {
    r.mrg = s.blob<std::byte>(16);
    r.d2 = s.blob<std::uint8_t>(17);
  }
  r.build_ms = s.real(18);
  r.indexed_at = s.integer(19);
  return r;
}

}  // namespace

std::string Database::select_rows_sql() const {
  return fmt::format("SELECT {}, {} FROM models", k_columns, impl_->has_indexed_at ? "indexed_at" : "0");
}

void Database::add_index_rows(std::vector<ModelRecord>& rows) const {
  if (!impl_->has_index) return;
  Statement sums(*impl_->connection, "SELECT sums FROM search_sums WHERE path = ?", "reading the search index");
  Statement mrg(*impl_->connection, "SELECT packed FROM search_mrg WHERE path = ?", "reading the search index");
  for (ModelRecord& r : rows) {
    sums.reset();
    sums.bind(1, r.path);
    if (sums.step()) r.search_sums = sums.blob<std::byte>(0);
    mrg.reset();
    mrg.bind(1, r.path);
    if (mrg.step()) r.search_mrg = mrg.blob<std::byte>(0);
  }
}

std::vector<ModelRecord> Database::records(bool with_blobs) const {
  std::vector<ModelRecord> out;
  Statement s(*impl_->connection, select_rows_sql() + " ORDER BY path", "reading the models table");
  while (s.step()) out.push_back(row_of(s, with_blobs));
  if (with_blobs) add_index_rows(out);
  return out;
}

std::vector<ModelRecord> Database::records_of(const std::vector<std::string>& paths) const {
  std::vector<ModelRecord> out;
  Statement s(*impl_->connection, select_rows_sql() + " WHERE path = ?", "reading the models table");
  for (const std::string& path : paths) {
    s.reset();
    s.bind(1, path);
    if (s.step()) out.push_back(row_of(s, true));
  }
  add_index_rows(out);
  return out;
}

std::size_t Database::count() const {
  Statement s(*impl_->connection, "SELECT count(*) FROM models", "reading the models table");
  s.step();
  return std::size_t(s.integer(0));
}

std::vector<ModelRecord> Database::searchable(Descriptor descriptor, bool with_packed, std::size_t* missing) const {
  const Connection& c = *impl_->connection;
  std::vector<ModelRecord> out;
  std::size_t lacking = 0;
  // Inside a caller's ReadSnapshot the rows are read in its transaction.
  const bool own = sqlite3_get_autocommit(c.get()) != 0;
  if (own) c.exec("BEGIN", "reading the models");
  try {
    if (descriptor == Descriptor::mrg && impl_->has_index) {
      // Models with an index row: name, path and sums (and the packed MRG) from the index alone.
      Statement s(
          c,
          fmt::format("SELECT s.name, s.path, s.sums{} FROM search_sums s{} ORDER BY s.name, s.path",
                      with_packed ? ", p.packed" : "", with_packed ? " LEFT JOIN search_mrg p ON p.path = s.path" : ""),
          "reading the search index");
      while (s.step()) {
        ModelRecord r;
        r.name = s.text(0);
        r.path = s.text(1);
        r.ok = true;
        r.search_sums = s.blob<std::byte>(2);
        if (with_packed) r.search_mrg = s.blob<std::byte>(3);
        out.push_back(std::move(r));
      }
    }
    // The others (schema version 1, or rows written without an index): the descriptor blob.
    const char* column = descriptor == Descriptor::mrg ? "mrg" : "d2";
    const std::string unindexed =
        descriptor == Descriptor::mrg && impl_->has_index ? " AND path NOT IN (SELECT path FROM search_sums)" : "";
    std::vector<std::string> paths;
    {
      Statement s(c, fmt::format("SELECT path, {} IS NULL FROM models WHERE status = 'ok'{}", column, unindexed),
                  "reading the models");
      while (s.step()) {
        if (s.integer(1) != 0) ++lacking;
        else paths.push_back(s.text(0));
      }
    }
    Statement s(c, fmt::format("SELECT name, {} FROM models WHERE path = ?", column), "reading the models");
    for (std::string& path : paths) {
      s.reset();
      s.bind(1, path);
      if (!s.step()) continue;  // not reachable inside one transaction
      ModelRecord r;
      r.name = s.text(0);
      r.path = std::move(path);
      r.ok = true;
      if (descriptor == Descriptor::mrg) r.mrg = s.blob<std::byte>(1);
      else r.d2 = s.blob<std::uint8_t>(1);
      out.push_back(std::move(r));
    }
  } catch (...) {
    if (own) sqlite3_exec(c.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  if (own) c.exec("COMMIT", "reading the models");
  if (missing) *missing = lacking;
  // The indexed rows come sorted; only rows without an index need the sort.
  const auto by_name = [](const ModelRecord& x, const ModelRecord& y) {
    return x.name != y.name ? x.name < y.name : x.path < y.path;
  };
  if (!std::is_sorted(out.begin(), out.end(), by_name)) std::sort(out.begin(), out.end(), by_name);
  return out;
}

Database::ReadSnapshot::ReadSnapshot(const Database& db) : db_(&db) {
  db.impl_->connection->exec("BEGIN", "starting a read transaction");
  // A deferred transaction takes its snapshot at the first read: read now.
  Statement s(*db.impl_->connection, "SELECT count(*) FROM meta", "starting a read transaction");
  s.step();
}

Database::ReadSnapshot::~ReadSnapshot() {
  sqlite3_exec(db_->impl_->connection->get(), "COMMIT", nullptr, nullptr, nullptr);
}

std::vector<std::byte> Database::stored_packed_mrg(const std::string& path) const {
  if (!impl_->has_index) return {};
  Statement s(*impl_->connection, "SELECT packed FROM search_mrg WHERE path = ?", "reading the search index");
  s.bind(1, path);
  return s.step() ? s.blob<std::byte>(0) : std::vector<std::byte>{};
}

}  // namespace topomatch
