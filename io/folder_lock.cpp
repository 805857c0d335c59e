#include "io/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace pressdem {

namespace {

/// The pid written in a lock file (its first line), or "" when there is none.
std::string owner_of(int fd) {
  char buf[64] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string text = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  text = text.substr(0, text.find('\n'));
  return text.find_first_not_of("0123456789") == std::string::npos ? text : "";
}

bool same_file(int fd, const std::string& path) {
  struct stat held {}, named {};
  return ::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
         held.st_ino == named.st_ino;
}

}  // namespace

FolderLock::FolderLock(const std::string& folder) : path_(folder + "/run.lock") {
  std::filesystem::create_directories(folder);
  for (;;) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(path_ + ": cannot create the results folder's lock: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string owner = owner_of(fd);
      ::close(fd);
      if (error == EWOULDBLOCK)
        throw FolderInUse(folder + ": the results folder is in use by another run (pid " +
                          (owner.empty() ? std::string("not yet written") : owner) + ", holding " + path_ +
                          "); wait for it to end or choose another folder with --output");
      throw std::runtime_error(path_ + ": cannot lock the results folder: " + std::strerror(error));
    }
    // The owner before us may have removed the file between our open() and flock(), and a third run
    // made a new one: then we hold a file nobody else sees and must lock the one the path names now.
    if (same_file(fd, path_)) {
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  const std::string previous = owner_of(fd_);
  if (!previous.empty())
    std::fprintf(stderr, "pressdem: note: %s was left by process %s, which no longer holds it (it ended "
                 "without removing it): taken over\n", path_.c_str(), previous.c_str());
  const std::string pid = std::to_string(::getpid()) + "\n";
  errno = 0;
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno != 0 ? errno : ENOSPC;  // a short write sets no errno: the disk took part of it
    ::unlink(path_.c_str());
    ::close(fd_);
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(error));
  }
}

FolderLock::~FolderLock() {
  ::unlink(path_.c_str());  // while still locked: no other run can have taken this file meanwhile
  ::close(fd_);
}

}  // namespace pressdem
