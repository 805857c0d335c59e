#pragma once
/// Stable counting sort by small integer keys, done in the group offsets themselves (no cursor array,
/// so a caller that keeps `start` between calls allocates nothing once its size is reached).
#include <cstddef>
#include <cstdint>

namespace pressdem {

/// Groups the items 0 .. count-1 by key(item), each key < keys: start gets keys + 1 entries, group g
/// owning the slots start[g] .. start[g+1]; place(item, slot) is called once per item, and within a
/// group the slots follow the items' order. key is called twice per item.
/// Offsets: a std::vector-like container of std::uint32_t.
template <class Offsets, class Key, class Place>
void counting_sort(std::size_t count, std::size_t keys, Offsets& start, Key&& key, Place&& place) {
  start.assign(keys + 1, 0);
  for (std::size_t i = 0; i < count; ++i) ++start[key(i)];
  for (std::size_t g = 1; g <= keys; ++g) start[g] += start[g - 1];  // start[g]: the end of group g
  // Each group filled from its end by the items in descending order, which leaves start[g] at the
  // group's first slot.
  for (std::size_t i = count; i-- > 0;) place(i, --start[key(i)]);
}

}  // namespace pressdem
