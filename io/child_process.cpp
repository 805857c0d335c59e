#include "io/child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace pressdem {

int run_program(const std::vector<std::string>& argv, const std::string& output_file, std::string* error) {
  auto fail = [&](const std::string& what, int code) {
    if (error) *error = what + ": " + std::strerror(code);
    return -1;
  };
  if (argv.empty()) return fail("no program given", EINVAL);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  if (const int rc = posix_spawn_file_actions_init(&actions)) return fail("posix_spawn_file_actions_init", rc);
  if (!output_file.empty()) {
    const int rc = posix_spawn_file_actions_addopen(&actions, 1, output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                                    0644);
    if (rc != 0 || posix_spawn_file_actions_adddup2(&actions, 1, 2) != 0) {
      posix_spawn_file_actions_destroy(&actions);
      return fail("cannot redirect the output of " + argv[0] + " to " + output_file, rc ? rc : ENOMEM);
    }
  }
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return fail("cannot start " + argv[0], rc);

  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return fail("waiting for " + argv[0], errno);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace pressdem
