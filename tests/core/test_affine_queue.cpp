// AffineQueue: every item handed out exactly once, own share first from the front, the others'
// from their back (or from the ends asked for), whatever the team size.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "core/affine_queue.hpp"

using pressdem::AffineQueue;

namespace {
using Items = std::vector<std::size_t>;
/// The items that thread t takes when it runs alone, in the order it takes them.
Items drain(AffineQueue& q, int t, AffineQueue::End own = AffineQueue::End::front,
            AffineQueue::End others = AffineQueue::End::back) {
  Items taken;
  for (std::int64_t item; (item = q.next(t, own, others)) >= 0;) taken.push_back(static_cast<std::size_t>(item));
  return taken;
}
}  // namespace

TEST_CASE("a lone thread takes its own share from the front, then the next shares' from their back") {
  AffineQueue q;
  q.reset(10, 3);  // shares [0, 3), [3, 6), [6, 10)
  CHECK(drain(q, 1) == Items{3, 4, 5, 9, 8, 7, 6, 2, 1, 0});
  CHECK(q.next(0) == -1);
  q.reset(10, 3);  // a reset hands everything out again
  CHECK(drain(q, 0) == Items{0, 1, 2, 5, 4, 3, 9, 8, 7, 6});
}

using End = AffineQueue::End;

TEST_CASE("a lone thread takes each share from the end asked for") {
  AffineQueue q;
  q.reset(10, 3);  // shares [0, 3), [3, 6), [6, 10)
  CHECK(drain(q, 1, End::back, End::front) == Items{5, 4, 3, 6, 7, 8, 9, 0, 1, 2});
  CHECK(q.next(2, End::back, End::back) == -1);
  q.reset(10, 3);
  CHECK(drain(q, 0, End::back, End::back) == Items{2, 1, 0, 5, 4, 3, 9, 8, 7, 6});
}

TEST_CASE("claims from both ends of one share meet without a gap or a repeat") {
  AffineQueue q;
  q.reset(5, 1);
  CHECK(q.next(0) == 0);
  CHECK(q.next(0, End::back) == 4);
  CHECK(q.next(1) == 3);                          // thread 1 has no share: share 0 from its back
  CHECK(q.next(1, End::front, End::front) == 1);  // or from its front
  CHECK(q.next(0) == 2);
  CHECK(q.next(0, End::back) == -1);
}

TEST_CASE("a thread beyond the shares (a larger team) takes the shares from their back") {
  AffineQueue q;
  q.reset(4, 2);  // shares [0, 2), [2, 4); thread 5 looks at share (5 + 1) % 2 = 0 first
  CHECK(drain(q, 5) == Items{1, 0, 3, 2});
}

TEST_CASE("more shares than items: the empty shares are passed over") {
  AffineQueue q;
  q.reset(2, 5);  // shares [0, 0), [0, 0), [0, 1), [1, 1), [1, 2)
  CHECK(drain(q, 0) == Items{0, 1});
}

TEST_CASE("two threads taking at once get every item once") {
  constexpr std::uint32_t kItems = 100000;
  for (int shares : {1, 2, 3, 7}) {
    for (bool mixed : {false, true}) {  // mixed: thread 1 takes from the other ends
      AffineQueue q;
      q.reset(kItems, shares);
      std::vector<int> taken_by(kItems, -1);
      std::vector<std::int64_t> count(2, 0);
#pragma omp parallel num_threads(2)
      {
        const int t = omp_get_thread_num();
        auto body = [&](std::size_t item) {
          taken_by[item] = t;  // each item written by one thread only
          ++count[static_cast<std::size_t>(t)];
        };
        const End own = mixed && t == 1 ? End::back : End::front, others = mixed && t == 1 ? End::front : End::back;
        for (std::int64_t item; (item = q.next(t, own, others)) >= 0;) body(static_cast<std::size_t>(item));
      }
      INFO("shares " << shares << (mixed ? ", thread 1 from the other ends" : ""));
      CHECK(count[0] + count[1] == kItems);
      std::uint32_t missing = 0;
      for (int t : taken_by) missing += t < 0;
      CHECK(missing == 0);
    }
  }
}
