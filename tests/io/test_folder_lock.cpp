/// FolderLock (io/folder_lock.hpp): one holder per results folder, the exact refusal naming the folder
/// and the holder's pid, the lock file removed at the end, and a lock file whose owner died (SIGKILL)
/// or that no process holds taken over with the note naming the old pid.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "io/folder_lock.hpp"

using namespace pressdem;
namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh folder path under the temporary folder (not created).
fs::path fresh_folder(const std::string& what) {
  const fs::path p = fs::temp_directory_path() / ("pressdem_folder_lock_" + what + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

std::string refusal(const fs::path& folder, pid_t owner) {
  return folder.string() + ": the results folder is in use by another run (pid " + std::to_string(owner) +
         ", holding " + folder.string() + "/run.lock); wait for it to end or choose another folder with --output";
}

std::string takeover_note(const fs::path& folder, const std::string& pid) {
  return "pressdem: note: " + folder.string() + "/run.lock was left by process " + pid +
         ", which no longer holds it (it ended without removing it): taken over\n";
}

/// What `take` writes on stderr.
template <class F>
std::string stderr_of(F take) {
  std::fflush(stderr);
  const int saved = ::dup(2);
  std::FILE* capture = std::tmpfile();
  ::dup2(::fileno(capture), 2);
  take();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::rewind(capture);
  std::string out;
  for (int c; (c = std::fgetc(capture)) != EOF;) out += static_cast<char>(c);
  std::fclose(capture);
  return out;
}

}  // namespace

TEST_CASE("a folder lock creates the folder, holds the pid and refuses a second holder", "[unit][lock]") {
  const fs::path folder = fresh_folder("second") / "deeper";
  {
    const FolderLock lock(folder.string());
    CHECK(lock.path() == folder.string() + "/run.lock");
    CHECK(read_file(lock.path()) == std::to_string(::getpid()) + "\n");
    std::string message = "(no FolderInUse thrown)";
    try {
      const FolderLock second(folder.string());  // another open file: flock refuses it as for another process
    } catch (const FolderInUse& e) {
      message = e.what();
    }
    CHECK(message == refusal(folder, ::getpid()));
    CHECK(read_file(lock.path()) == std::to_string(::getpid()) + "\n");  // the refusal changed nothing
  }
  CHECK_FALSE(fs::exists(folder / "run.lock"));
  std::string note = stderr_of([&] { const FolderLock again(folder.string()); });
  CHECK(note.empty());  // a removed lock is no stale lock
  fs::remove_all(folder.parent_path());
}

TEST_CASE("the lock of a process killed by SIGKILL is taken over, a live one is not", "[unit][lock]") {
  const fs::path folder = fresh_folder("killed");
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::alarm(60);  // never outlives a failed test
    const FolderLock lock(folder.string());
    const char byte = 1;
    if (::write(ready[1], &byte, 1) != 1) std::_Exit(1);
    for (;;) ::pause();
  }
  char byte = 0;
  REQUIRE(::read(ready[0], &byte, 1) == 1);
  std::string message = "(no FolderInUse thrown)";
  try {
    const FolderLock lock(folder.string());
  } catch (const FolderInUse& e) {
    message = e.what();
  }
  CHECK(message == refusal(folder, child));

  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(fs::exists(folder / "run.lock"));  // left behind: SIGKILL runs no destructor
  const std::string note = stderr_of([&] {
    const FolderLock lock(folder.string());
    CHECK(read_file(folder / "run.lock") == std::to_string(::getpid()) + "\n");
  });
  CHECK(note == takeover_note(folder, std::to_string(child)));
  CHECK_FALSE(fs::exists(folder / "run.lock"));
  ::close(ready[0]);
  ::close(ready[1]);
  fs::remove_all(folder);
}

TEST_CASE("a lock file that no process holds is stale whatever pid it names", "[unit][lock]") {
  const fs::path folder = fresh_folder("stale");
  fs::create_directories(folder);
  std::ofstream(folder / "run.lock") << "4194305\n";  // above Linux's largest pid_max: no such process
  const std::string note = stderr_of([&] { const FolderLock lock(folder.string()); });
  CHECK(note == takeover_note(folder, "4194305"));
  std::ofstream(folder / "run.lock") << "";  // an empty lock file (its owner died before writing its pid)
  CHECK(stderr_of([&] { const FolderLock lock(folder.string()); }).empty());
  fs::remove_all(folder);
}
