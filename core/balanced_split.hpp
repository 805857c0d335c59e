#pragma once
/// Splits of items 0 .. n - 1 into consecutive ranges: by cost (each range about the same total cost)
/// and by length (pieces of about the same length, none much longer than a limit). Inner borders are
/// multiples of `align`, so that ranges handed to different threads share no cache line of arrays of
/// `align` or more items per line.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pressdem {

/// Borders of `parts` (>= 1) ranges of items 0 .. n - 1 with costs cost(i) >= 0: borders[0] = 0,
/// borders[parts] = n, and inner border k is the first multiple of align (>= 1) at or after the first
/// item whose cost, added to those before it, reaches k / parts of the total (n when none does). So a
/// range's cost misses total / parts by at most the cost of one item plus align - 1 items. Empty
/// ranges are possible (few items or one dominant item). Two passes over the costs.
template <class Cost>
void balanced_borders(std::size_t n, std::size_t parts, std::size_t align, Cost cost, std::vector<std::uint32_t>& borders) {
  borders.assign(parts + 1, static_cast<std::uint32_t>(n));
  borders[0] = 0;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < n; ++i) total += cost(i);
  std::uint64_t before = 0;  // cost of the items before i
  std::size_t k = 1;          // the next inner border to place
  for (std::size_t i = 0; i < n && k < parts; ++i) {
    before += cost(i);
    // Border k goes after item i once the items up to i reach k / parts of the total.
    for (; k < parts && before * parts >= total * k; ++k) {
      const std::size_t at = (i + 1 + align - 1) / align * align;
      borders[k] = static_cast<std::uint32_t>(at < n ? at : n);
    }
  }
}

/// Borders of the pieces of items begin .. end - 1 cut into ceil((end - begin) / limit) pieces of
/// about equal length (limit >= align >= 1), appended to `borders` (every border but `begin`, which
/// the caller holds): inner borders at multiples of align (from begin, itself a multiple of align or
/// 0), so a piece is at most limit + align - 1 long. Nothing is appended for an empty range.
inline void even_pieces(std::size_t begin, std::size_t end, std::size_t limit, std::size_t align,
                        std::vector<std::uint32_t>& borders) {
  const std::size_t length = end - begin, pieces = (length + limit - 1) / limit;
  for (std::size_t k = 1; k < pieces; ++k)
    borders.push_back(static_cast<std::uint32_t>(begin + k * length / pieces / align * align));
  if (pieces > 0) borders.push_back(static_cast<std::uint32_t>(end));
}

}  // namespace pressdem
