#pragma once
// A thin RAII layer over the SQLite C API: a connection, a prepared statement, and an
// immediate transaction. Every failure throws SqliteError with SQLite's message; nothing here
// knows about sweeps.

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

namespace sphbim::store {

class SqliteError : public std::runtime_error {
 public:
  /// `message` says what failed; `detail` is SQLite's own text (the message when not given).
  SqliteError(int code, const std::string& message, std::string detail = {})
      : std::runtime_error(message),
        code_(code),
        detail_(detail.empty() ? message : std::move(detail)) {}
  int code() const { return code_; }
  /// SQLite's own words ("no such table: sweeps"), without what was being done.
  const std::string& detail() const { return detail_; }
  /// The file could not be opened at all (a directory, no permission, missing).
  bool cannot_open() const { return (code_ & 0xff) == SQLITE_CANTOPEN; }
  /// SQLITE_FULL: the disk is full, or the database reached its max_page_count. Nothing of
  /// the failed transaction was written; retrying once space returns may succeed.
  bool full() const { return (code_ & 0xff) == SQLITE_FULL; }
  /// SQLITE_BUSY or SQLITE_LOCKED: another connection holds the lock; retrying may succeed.
  bool busy() const {
    const int primary = code_ & 0xff;
    return primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
  }

 private:
  int code_;
  std::string detail_;
};

enum class OpenMode { read_write_create, read_only };

/// How far a commit is pushed towards the disk (PRAGMA synchronous, in WAL mode):
///   full     the WAL is fsynced at every commit: the transaction survives a power loss;
///   relaxed  (NORMAL) the WAL is written at every commit and fsynced at checkpoints: the
///            transaction survives a crash or kill -9 of the process (the OS has the pages),
///            and a power loss can only lose a suffix of the latest relaxed transactions,
///            never corrupt the file or reorder them (a later full commit fsyncs them too).
enum class Durability { full, relaxed };

/// One connection, configured the way the service promises: WAL, busy_timeout,
/// foreign_keys=ON, synchronous=FULL (ImmediateTransaction may relax one transaction).
///
/// Prepared statements are kept per connection: a Statement of the same SQL text reuses the
/// compiled program of an earlier one instead of preparing it again.
class Connection {
 public:
  Connection(const std::string& path, OpenMode mode, int busy_timeout_ms = 5000);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs one or more statements that return no rows.
  void exec(const std::string& sql);
  std::int64_t changes() const;
  sqlite3* handle() const { return db_; }

  /// Sets PRAGMA synchronous (FULL or NORMAL) if it is not set so already. Outside
  /// transactions only.
  void set_durability(Durability durability);

 private:
  friend class Statement;
  /// A prepared statement of this SQL text not in use, or null (the caller prepares one).
  sqlite3_stmt* take_prepared(std::string_view sql);
  /// Keeps a reset statement for the next Statement of the same text (or finalizes it).
  void give_back_prepared(std::string_view sql, sqlite3_stmt* stmt);

  sqlite3* db_ = nullptr;
  Durability durability_ = Durability::full;
  std::unordered_map<std::string, sqlite3_stmt*> prepared_;
};

/// A prepared statement. Bind with 1-based indices, step, read columns with 0-based ones.
/// Destruction resets it and hands it back to its connection for reuse.
class Statement {
 public:
  Statement(Connection& connection, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind_null(int index);

  /// True while a row is available.
  bool step();
  /// Steps a statement that returns no rows (or ignores them).
  void run();
  void reset();

  bool is_null(int column) const;
  std::int64_t int64(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  std::optional<std::string> optional_text(int column) const;

 private:
  Connection& connection_;
  std::string sql_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// BEGIN IMMEDIATE on construction, ROLLBACK on destruction unless committed: every write of
/// the service goes through one of these, so a write never waits to upgrade a read lock.
/// `durability` applies to its commit (see Durability); full unless the caller says why not.
class ImmediateTransaction {
 public:
  explicit ImmediateTransaction(Connection& connection, Durability durability = Durability::full);
  ~ImmediateTransaction();
  ImmediateTransaction(const ImmediateTransaction&) = delete;
  ImmediateTransaction& operator=(const ImmediateTransaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  bool open_ = true;
};

/// BEGIN (deferred) for a consistent multi-statement read.
class ReadTransaction {
 public:
  explicit ReadTransaction(Connection& connection);
  ~ReadTransaction();
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  Connection& connection_;
};

}  // namespace sphbim::store
