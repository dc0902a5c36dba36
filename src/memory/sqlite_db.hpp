#pragma once
// A thin SQLite wrapper: a connection with a cache of prepared statements, and a statement
// guard that binds, steps and resets. Private to the memory module (and its benchmark).
#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

#include "droidlet/core/error.hpp"

namespace droidlet::memory::detail {

/// One connection; statements are prepared once per SQL text and reused.
class Db {
 public:
  explicit Db(const std::string& path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
      std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw ConfigError("path", "cannot open memory database '" + path + "': " + msg);
    }
  }
  ~Db() {
    for (auto& [_, s] : cache_) sqlite3_finalize(s);
    sqlite3_close(db_);
  }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  /// Runs SQL without results (schema, pragmas, BEGIN/COMMIT).
  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw Error(std::string("memory database: ") + msg + " in: " + sql);
    }
  }
  /// The cached prepared statement for a string literal (looked up by address: no hashing of
  /// the text on hot paths).
  sqlite3_stmt* prepare(const char* literal) {
    auto it = literal_cache_.find(literal);
    if (it != literal_cache_.end()) return it->second;
    sqlite3_stmt* s = prepare(std::string(literal));
    literal_cache_.emplace(literal, s);
    return s;
  }
  /// The cached prepared statement for `sql`.
  sqlite3_stmt* prepare(const std::string& sql) {
    auto it = cache_.find(sql);
    if (it != cache_.end()) return it->second;
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK)
      throw Error(std::string("memory database: ") + sqlite3_errmsg(db_) + " in: " + sql);
    cache_.emplace(sql, s);
    return s;
  }
  sqlite3* handle() const noexcept { return db_; }
  std::int64_t last_id() const { return sqlite3_last_insert_rowid(db_); }
  int changes() const { return sqlite3_changes(db_); }

 private:
  sqlite3* db_ = nullptr;
  std::unordered_map<std::string, sqlite3_stmt*> cache_;
  std::unordered_map<const char*, sqlite3_stmt*> literal_cache_;
};

/// Binds, steps and resets one cached statement.
class Stmt {
 public:
  Stmt(Db& db, const std::string& sql) : db_(db), s_(db.prepare(sql)) {}
  Stmt(Db& db, const char* literal) : db_(db), s_(db.prepare(literal)) {}
  ~Stmt() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, double v) { check(sqlite3_bind_double(s_, i, v)); return *this; }
  Stmt& bind(int i, std::int64_t v) { check(sqlite3_bind_int64(s_, i, v)); return *this; }
  Stmt& bind(int i, int v) { check(sqlite3_bind_int64(s_, i, v)); return *this; }
  Stmt& bind(int i, std::string_view v) {
    check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  Stmt& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Stmt& bind_blob(int i, const void* p, std::size_t n) {
    check(sqlite3_bind_blob(s_, i, p, static_cast<int>(n), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind_null(int i) { check(sqlite3_bind_null(s_, i)); return *this; }
  /// Steps; true while a row is available.
  bool step() {
    int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Error(std::string("memory database: ") + sqlite3_errmsg(db_.handle()));
  }
  /// Steps to completion (writes).
  void run() {
    while (step()) {
    }
    sqlite3_reset(s_);
  }
  /// Resets for another execution with new bindings.
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::int64_t i64(int c) const { return sqlite3_column_int64(s_, c); }
  double f64(int c) const { return sqlite3_column_double(s_, c); }
  std::string text(int c) const {
    auto p = sqlite3_column_text(s_, c);
    return p ? std::string(reinterpret_cast<const char*>(p), sqlite3_column_bytes(s_, c)) : std::string();
  }
  bool is_null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  const void* blob(int c) const { return sqlite3_column_blob(s_, c); }
  int bytes(int c) const { return sqlite3_column_bytes(s_, c); }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) throw Error(std::string("memory database bind: ") + sqlite3_errmsg(db_.handle()));
  }
  Db& db_;
  sqlite3_stmt* s_;
};

}  // namespace droidlet::memory::detail
