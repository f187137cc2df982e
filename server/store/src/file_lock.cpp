#include "store/file_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sphbim::store {

FileLock::FileLock(const std::string& database) : path_(database + "-lock") {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot open the lock file " + path_ + ": " + std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  if (error == EWOULDBLOCK) {
    throw DatabaseInUse(database +
                        " is in use by another process (a sphbim-server, or a sphbim sweep "
                        "writing it): stop that process first, or use another file");
  }
  throw std::runtime_error("cannot lock " + path_ + ": " + std::strerror(error));
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // the hold ends with the descriptor
}

}  // namespace sphbim::store
