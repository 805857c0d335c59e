// balanced_borders and even_pieces: borders cover the items in order, sit on multiples of align,
// and give each range the cost or length promised (checked against a brute-force sum).
#include <catch2/catch.hpp>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "core/balanced_split.hpp"

using pressdem::balanced_borders;
using pressdem::even_pieces;
using Borders = std::vector<std::uint32_t>;

TEST_CASE("equal costs split into equal ranges on aligned borders") {
  Borders b;
  balanced_borders(100, 4, 1, [](std::size_t) { return 1; }, b);
  CHECK(b == Borders{0, 25, 50, 75, 100});
  balanced_borders(100, 4, 8, [](std::size_t) { return 1; }, b);
  CHECK(b == Borders{0, 32, 56, 80, 100});  // the first multiple of 8 at or after 25, 50, 75
}

TEST_CASE("a costly stretch gets narrower ranges") {
  // Items 0 .. 9 cost 10 each, items 10 .. 99 cost 1: total 190, a half is 95.
  Borders b;
  balanced_borders(100, 2, 1, [](std::size_t i) { return i < 10 ? 10 : 1; }, b);
  CHECK(b == Borders{0, 10, 100});  // items 0 .. 9 cost 100 >= 95, items 0 .. 8 only 90
}

TEST_CASE("each range misses its share of the cost by at most one item and the alignment") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cost_of(0, 60);
  for (const std::size_t align : {1u, 8u}) {
    std::vector<std::uint64_t> cost(5000);
    for (auto& c : cost) c = static_cast<std::uint64_t>(cost_of(rng));
    Borders b;
    balanced_borders(cost.size(), 16, align, [&](std::size_t i) { return cost[i]; }, b);
    REQUIRE(b.size() == 17);
    CHECK(b.front() == 0);
    CHECK(b.back() == cost.size());
    const double total = static_cast<double>(std::accumulate(cost.begin(), cost.end(), std::uint64_t{0}));
    std::uint64_t before = 0;
    for (std::size_t k = 1; k < 16; ++k) {
      INFO("align " << align << ", border " << k << " at " << b[k]);
      CHECK(b[k] % align == 0);
      CHECK(b[k] >= b[k - 1]);
      before = std::accumulate(cost.begin(), cost.begin() + b[k], std::uint64_t{0});
      // The items before border k reach k / 16 of the total; without the last item and the
      // alignment's extra items, they would not.
      CHECK(static_cast<double>(before) >= total * static_cast<double>(k) / 16.0);
      CHECK(static_cast<double>(before) < total * static_cast<double>(k) / 16.0 + 60.0 * align);
    }
  }
}

TEST_CASE("fewer items than ranges leave empty ranges at the end") {
  Borders b;
  balanced_borders(3, 4, 8, [](std::size_t) { return 1; }, b);
  CHECK(b == Borders{0, 3, 3, 3, 3});
  balanced_borders(0, 2, 8, [](std::size_t) { return 1; }, b);
  CHECK(b == Borders{0, 0, 0});
}

TEST_CASE("even pieces: no piece longer than the limit plus the alignment, borders aligned") {
  Borders b{0};
  even_pieces(0, 1250, 512, 8, b);  // three pieces of about 417
  CHECK(b == Borders{0, 416, 832, 1250});
  Borders c{1000};
  even_pieces(1000, 1000, 512, 8, c);  // an empty range adds nothing
  CHECK(c == Borders{1000});
  even_pieces(1000, 1512, 512, 8, c);  // exactly the limit: one piece
  CHECK(c == Borders{1000, 1512});
  for (std::size_t length = 1; length < 3000; length += 37) {
    Borders d{64};
    even_pieces(64, 64 + length, 512, 8, d);
    INFO("length " << length);
    CHECK(d.size() == 1 + (length + 511) / 512);
    CHECK(d.back() == 64 + length);
    for (std::size_t k = 1; k < d.size(); ++k) {
      CHECK(d[k] > d[k - 1]);
      CHECK(d[k] - d[k - 1] <= 512 + 7);
      if (k + 1 < d.size()) CHECK(d[k] % 8 == 0);
    }
  }
}
