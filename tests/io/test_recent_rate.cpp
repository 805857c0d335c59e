/// The progress line's rate (io/recent_rate.hpp) follows a run that slows down: it is the rate of
/// the last window of wall-clock time, not the average since the start.
#include <catch2/catch.hpp>

#include "io/recent_rate.hpp"

using namespace pressdem;

TEST_CASE("the recent rate is the last window's, not the run's average", "[unit][progress]") {
  RecentRate r(30.0);
  CHECK(r.steps_per_second() == 0.0);  // no span yet
  r.add(0, 0.0);
  CHECK(r.steps_per_second() == 0.0);
  // 60 s at 1000 steps/s (a sample every 0.5 s), then 60 s at 250 steps/s: a consolidating press.
  std::uint64_t step = 0;
  double t = 0.0;
  for (int k = 0; k < 120; ++k) r.add(step += 500, t += 0.5);
  CHECK(r.steps_per_second() == Approx(1000.0).epsilon(1e-12));
  for (int k = 0; k < 20; ++k) r.add(step += 125, t += 0.5);
  // 10 s into the slow part: the window holds 20 s of the fast and 10 s of the slow rate.
  CHECK(r.steps_per_second() == Approx((20.0 * 1000 + 10.0 * 250) / 30.0).epsilon(1e-12));
  for (int k = 0; k < 100; ++k) r.add(step += 125, t += 0.5);
  CHECK(r.steps_per_second() == Approx(250.0).epsilon(1e-12));
  // The average since the start, which the ETA used before, would be 75000 steps / 120 s = 625.
}

TEST_CASE("samples sparser than the window: the rate of the last interval", "[unit][progress]") {
  RecentRate r(30.0);
  r.add(0, 0.0);
  r.add(1000, 100.0);  // 10 steps/s
  r.add(1500, 200.0);  // 5 steps/s
  CHECK(r.steps_per_second() == Approx(5.0).epsilon(1e-12));
}
