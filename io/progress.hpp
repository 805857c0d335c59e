#pragma once
/// Progress reporting of long runs: a rewritten line on a terminal, a line every few percent in logs;
/// the rate and the ETA are those of the last 30 s of wall-clock time (io/recent_rate.hpp).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

#include "io/recent_rate.hpp"

namespace pressdem {

class Progress {
 public:
  /// total: steps of the run; quiet: print nothing; dt: time step (s).
  Progress(std::uint64_t total, double dt, bool quiet);
  /// Called every step with the step reached and a short figure of merit ("" for none).
  void update(std::uint64_t step, const std::string& figure);
  void finish();
  double elapsed_seconds() const;

 private:
  std::uint64_t total_;
  double dt_;
  bool quiet_, terminal_;
  std::uint64_t next_report_ = 0;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool started_ = false;
  RecentRate recent_;
};

}  // namespace pressdem
