#pragma once
// One process at a time on a database file: the server, or `sphbim sweep --out FILE.db`.
// Two of them would both recover and compute the same points.
//
// The hold is flock(2) on FILE-lock beside the database, for the holder's lifetime: the kernel
// drops it when the process exits or dies, so a crash leaves nothing stale. It is not taken on
// the database file itself: closing any descriptor of that file drops every fcntl(2) lock the
// process holds on it, SQLite's included, and a refused attempt closes its descriptor.
#include <stdexcept>
#include <string>

namespace sphbim::store {

/// Another process holds the database.
class DatabaseInUse : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FileLock {
 public:
  /// Takes the exclusive hold on `database`'s lock file at once, or throws DatabaseInUse
  /// (another process holds it) or std::runtime_error (the lock file cannot be opened).
  explicit FileLock(const std::string& database);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace sphbim::store
