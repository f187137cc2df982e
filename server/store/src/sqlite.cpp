#include "store/sqlite.hpp"

namespace sphbim::store {

namespace {

/// Prepared statements kept per connection at most (the results queries vary with their
/// filters; the rest is a fixed set).
constexpr std::size_t kMaxPreparedStatements = 64;

[[noreturn]] void throw_error(sqlite3* db, int code, std::string_view what) {
  const std::string detail = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(code);
  throw SqliteError(code, std::string(what) + ": " + detail, detail);
}

void check(sqlite3* db, int code, std::string_view what) {
  if (code != SQLITE_OK) throw_error(db, code, what);
}

}  // namespace

Connection::Connection(const std::string& path, OpenMode mode, int busy_timeout_ms) {
  // Readers open read-write without CREATE and then refuse writes with query_only: a
  // SQLITE_OPEN_READONLY connection cannot create the WAL index when it is the first one.
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX |
                    (mode == OpenMode::read_only ? 0 : SQLITE_OPEN_CREATE);
  const int code = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (code != SQLITE_OK) {
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(code);
    sqlite3_close(db_);
    db_ = nullptr;
    throw SqliteError(code, "cannot open " + path + ": " + message, message);
  }
  sqlite3_extended_result_codes(db_, 1);
  check(db_, sqlite3_busy_timeout(db_, busy_timeout_ms), "busy_timeout");
  exec("PRAGMA foreign_keys = ON");
  if (mode == OpenMode::read_write_create) {
    exec("PRAGMA journal_mode = WAL");
  } else {
    exec("PRAGMA query_only = ON");
  }
  exec("PRAGMA synchronous = FULL");
}

Connection::~Connection() {
  for (auto& [sql, stmt] : prepared_) sqlite3_finalize(stmt);
  sqlite3_close(db_);
}

void Connection::set_durability(Durability durability) {
  if (durability == durability_) return;
  exec(durability == Durability::full ? "PRAGMA synchronous = FULL"
                                      : "PRAGMA synchronous = NORMAL");
  durability_ = durability;
}

sqlite3_stmt* Connection::take_prepared(std::string_view sql) {
  const auto it = prepared_.find(std::string(sql));
  if (it == prepared_.end()) return nullptr;
  sqlite3_stmt* stmt = it->second;
  prepared_.erase(it);
  return stmt;
}

void Connection::give_back_prepared(std::string_view sql, sqlite3_stmt* stmt) {
  sqlite3_reset(stmt);
  sqlite3_clear_bindings(stmt);
  if (prepared_.size() >= kMaxPreparedStatements) {
    sqlite3_finalize(stmt);
    return;
  }
  const auto [it, inserted] = prepared_.try_emplace(std::string(sql), stmt);
  if (!inserted) sqlite3_finalize(stmt);  // another Statement of this text was alive too
}

void Connection::exec(const std::string& sql) {
  char* error = nullptr;
  const int code = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
  if (code != SQLITE_OK) {
    const std::string message = error != nullptr ? error : sqlite3_errstr(code);
    sqlite3_free(error);
    throw SqliteError(code, message);
  }
}

std::int64_t Connection::changes() const {
  return sqlite3_changes64(db_);
}

Statement::Statement(Connection& connection, std::string_view sql)
    : connection_(connection), sql_(sql) {
  stmt_ = connection.take_prepared(sql);
  if (stmt_ != nullptr) return;
  check(connection.handle(),
        sqlite3_prepare_v3(connection.handle(), sql.data(), static_cast<int>(sql.size()),
                           SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr),
        "prepare");
}

Statement::~Statement() {
  if (stmt_ != nullptr) connection_.give_back_prepared(sql_, stmt_);
}

Statement& Statement::bind(int index, std::int64_t value) {
  check(connection_.handle(), sqlite3_bind_int64(stmt_, index, value), "bind");
  return *this;
}

Statement& Statement::bind(int index, double value) {
  check(connection_.handle(), sqlite3_bind_double(stmt_, index, value), "bind");
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  check(
      connection_.handle(),
      sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
      "bind");
  return *this;
}

Statement& Statement::bind_null(int index) {
  check(connection_.handle(), sqlite3_bind_null(stmt_, index), "bind");
  return *this;
}

bool Statement::step() {
  const int code = sqlite3_step(stmt_);
  if (code == SQLITE_ROW) return true;
  if (code == SQLITE_DONE) return false;
  throw_error(connection_.handle(), code, "step");
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::int64_t Statement::int64(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

double Statement::real(int column) const {
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::text(int column) const {
  const auto* data = sqlite3_column_text(stmt_, column);
  if (data == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(data),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::optional<std::string> Statement::optional_text(int column) const {
  if (is_null(column)) return std::nullopt;
  return text(column);
}

ImmediateTransaction::ImmediateTransaction(Connection& connection, Durability durability)
    : connection_(connection) {
  connection_.set_durability(durability);
  connection_.exec("BEGIN IMMEDIATE");
}

ImmediateTransaction::~ImmediateTransaction() {
  if (!open_) return;
  try {
    connection_.exec("ROLLBACK");
  } catch (const SqliteError&) {
    // The transaction may already have been rolled back by SQLite itself.
  }
}

void ImmediateTransaction::commit() {
  connection_.exec("COMMIT");
  open_ = false;
}

ReadTransaction::ReadTransaction(Connection& connection) : connection_(connection) {
  connection_.exec("BEGIN");
}

ReadTransaction::~ReadTransaction() {
  try {
    connection_.exec("COMMIT");
  } catch (const SqliteError&) {
    // Nothing was written; a failed COMMIT of a read leaves nothing to undo.
  }
}

}  // namespace sphbim::store
