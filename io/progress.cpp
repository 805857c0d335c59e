#include "io/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace pressdem {

Progress::Progress(std::uint64_t total, double dt, bool quiet)
    : total_(total), dt_(dt), quiet_(quiet), terminal_(isatty(STDOUT_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(std::uint64_t step, const std::string& figure) {
  if (!started_) {
    started_ = true;
    start_ = std::chrono::steady_clock::now();
    next_report_ = step;
    recent_.add(step, 0.0);
  }
  if (quiet_ || total_ == 0 || step < next_report_) return;
  // Terminal: check the clock every 64 steps, redraw twice a second. Logs: every 5 %.
  const std::uint64_t log_stride = std::max<std::uint64_t>(1, total_ / 20);
  next_report_ = step + (terminal_ ? 64 : log_stride);
  const auto now = std::chrono::steady_clock::now();
  if (terminal_ && std::chrono::duration<double>(now - last_print_).count() < 0.5 && step < total_) return;
  last_print_ = now;
  recent_.add(step, std::chrono::duration<double>(now - start_).count());
  const double rate = recent_.steps_per_second();
  const double eta = rate > 0 ? static_cast<double>(total_ - std::min(step, total_)) / rate : 0.0;
  std::printf("%s%5.1f %%  t = %.4f s  %.0f steps/s  ETA %.0f s%s%s%s", terminal_ ? "\r" : "",
              100.0 * static_cast<double>(step) / static_cast<double>(total_), static_cast<double>(step) * dt_, rate,
              eta, figure.empty() ? "" : "  ", figure.c_str(), terminal_ ? "   " : "\n");
  std::fflush(stdout);
}

void Progress::finish() {
  if (!quiet_ && terminal_) std::printf("\n");
}

}  // namespace pressdem
