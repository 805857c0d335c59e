// RoundFlags: an item counts as done in a round once marked in it or a later round, and what the
// marking thread wrote before the mark is seen by the thread that waited for it.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "core/round_flags.hpp"

using pressdem::RoundFlags;

TEST_CASE("an item is done in the round it was marked in and in every earlier one, not in later ones") {
  RoundFlags flags;
  flags.resize(3);
  CHECK(flags.size() == 3);
  CHECK_FALSE(flags.done(0, 1));  // nothing is done before the first mark
  flags.mark_done(1, 5);
  CHECK(flags.done(1, 5));
  CHECK(flags.done(1, 4));
  CHECK_FALSE(flags.done(1, 6));  // the next round needs no reset
  CHECK_FALSE(flags.done(0, 5));
  CHECK_FALSE(flags.done(2, 5));
  CHECK_FALSE(flags.all_done(0, 2, 5));
  flags.mark_done(0, 6);
  flags.mark_done(2, 5);
  CHECK(flags.all_done(0, 2, 5));
  CHECK_FALSE(flags.all_done(0, 2, 6));
  CHECK(flags.all_done(0, 0, 6));
  flags.wait_all_done(0, 2, 5);  // returns at once
}

TEST_CASE("a waiting thread sees the data written before each mark, round after round") {
  // Thread 0 fills item k's slot with round-dependent values and marks it; thread 1 waits for each
  // item in turn and checks the whole slot against the current round's values. A wait that returned
  // before the mark, or a mark the compiler moved before the writes, shows as a wrong value (on x86
  // the hardware itself keeps stores in order, so a missing fence alone would not show here).
  constexpr std::size_t kItems = 64, kSlot = 32;
  constexpr std::uint64_t kRounds = 200;
  RoundFlags flags;
  flags.resize(kItems);
  std::vector<std::uint64_t> data(kItems * kSlot, 0);
  std::uint64_t wrong = 0;
  // Round r + 1 may only start once thread 1 read round r: a second set of flags hands that back.
  RoundFlags read;
  read.resize(kItems);
  int team = 0;
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num();
#pragma omp single
    team = omp_get_num_threads();
    for (std::uint64_t round = 1; round <= kRounds; ++round)
      for (std::size_t k = 0; k < kItems; ++k) {
        if (t == 0) {
          if (round > 1 && team == 2) read.wait_all_done(k, k, round - 1);
          for (std::size_t c = 0; c < kSlot; ++c) data[k * kSlot + c] = round * 1000 + c;
          flags.mark_done(k, round);
        } else {
          flags.wait_all_done(k, k, round);
          for (std::size_t c = 0; c < kSlot; ++c) wrong += data[k * kSlot + c] != round * 1000 + c;
          read.mark_done(k, round);
        }
      }
  }
  REQUIRE(team == 2);
  CHECK(wrong == 0);
  CHECK(flags.done(kItems - 1, kRounds));
}
