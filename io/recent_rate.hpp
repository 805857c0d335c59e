#pragma once
/// The rate of a run in steps per wall-clock second over its recent past, for the progress line's
/// rate and ETA: a press that consolidates under its servo slows down several times after the fill,
/// and the average since the start would promise an end far too early.
#include <cstdint>
#include <deque>

namespace pressdem {

class RecentRate {
 public:
  /// window_seconds: how far back the rate looks (s of wall-clock time).
  explicit RecentRate(double window_seconds = 30.0) : window_(window_seconds) {}

  /// A sample: `step` reached after `seconds` of wall-clock time; samples come in increasing time.
  void add(std::uint64_t step, double seconds) {
    samples_.push_back({step, seconds});
    // Keep the newest sample at or before the window's start, so that the span covers the window.
    while (samples_.size() > 2 && samples_[1].seconds <= seconds - window_) samples_.pop_front();
  }

  /// Steps per second between the oldest kept sample and the newest; 0 until they span some time.
  double steps_per_second() const {
    if (samples_.size() < 2) return 0.0;
    const Sample &from = samples_.front(), &to = samples_.back();
    const double span = to.seconds - from.seconds;
    return span > 0.0 ? static_cast<double>(to.step - from.step) / span : 0.0;
  }

 private:
  struct Sample {
    std::uint64_t step;
    double seconds;
  };
  double window_;
  std::deque<Sample> samples_;
};

}  // namespace pressdem
