#pragma once
/// Helper programs (the plot script) are started with an argument vector, never through a shell, so
/// that no text of a scene (its name, its results folder) can be read as a command.
#include <string>
#include <vector>

namespace pressdem {

/// Runs argv[0] (a path: no PATH search) with the arguments argv and waits for it. With output_file
/// set, its stdout and stderr go to that file (created or truncated, mode 0644); otherwise they are
/// this process's. Returns the program's exit status, 128 + N when signal N ended it, or -1 when it
/// could not be started (then `error` says why).
int run_program(const std::vector<std::string>& argv, const std::string& output_file = "",
                std::string* error = nullptr);

}  // namespace pressdem
