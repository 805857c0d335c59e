#pragma once
/// One run per results folder. A run (or a sweep) takes FOLDER/run.lock before it writes anything in
/// the folder and holds it to its end: the file is flock()ed (LOCK_EX) and holds the owner's pid. The
/// kernel drops a flock when its process ends, however it ends, so a lock file that no process holds
/// was left by a run that died (SIGKILL, power loss) and is taken over.
#include <stdexcept>
#include <string>

namespace pressdem {

/// The folder's lock is held by another live process; what() names the folder and that process's pid.
class FolderInUse : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FolderLock {
 public:
  /// Creates `folder` when missing and takes its run.lock; throws FolderInUse when another process holds
  /// it. A stale lock file is taken over with a note on stderr.
  explicit FolderLock(const std::string& folder);
  /// Removes run.lock, then releases the lock.
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace pressdem
