#pragma once
/// Storage of the engine's per-ball and per-list-entry arrays: large ones on transparent huge pages.
///
/// Every step streams these arrays from memory once a scene outgrows the caches (about 620 MB at
/// 10^6 balls). On 4 KiB pages the translations of that footprint outgrow the TLBs: the 1e6 bed runs
/// 5 to 6 % faster on huge pages (ARCHITECTURE.md §10; the machine has no counters to show the TLB
/// misses themselves). An allocation of at least
/// kLargePageBytes starts on a large-page boundary and its whole large pages are marked
/// MADV_HUGEPAGE before anything touches them, so that the kernel backs them with 2 MiB pages where
/// transparent huge pages are enabled (`always` or `madvise` in
/// /sys/kernel/mm/transparent_hugepage/enabled; with `never` the advice is ignored). The tail
/// beyond the last whole large page stays on small pages, so nothing more is resident than the
/// array's own bytes. Smaller allocations are only cache-line aligned.
#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace pressdem {

/// Bytes of one transparent huge page on x86-64 and the threshold of the advice.
inline constexpr std::size_t kLargePageBytes = std::size_t{2} << 20;
/// Bytes: the alignment of every allocation below the threshold (one cache line).
inline constexpr std::size_t kSmallArrayAlignment = 64;

template <class T>
struct LargePageAllocator {
  using value_type = T;

  LargePageAllocator() noexcept = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargePageBytes)
      return static_cast<T*>(::operator new(bytes, std::align_val_t{kAlignment}));
    // aligned_alloc wants a multiple of the alignment; the bytes past the array are never touched.
    void* p = std::aligned_alloc(kLargePageBytes, (bytes + kLargePageBytes - 1) / kLargePageBytes * kLargePageBytes);
    if (!p) throw std::bad_alloc();
    madvise(p, bytes / kLargePageBytes * kLargePageBytes, MADV_HUGEPAGE);  // advice only: a refusal changes nothing
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargePageBytes)
      ::operator delete(p, std::align_val_t{kAlignment});
    else
      std::free(p);
  }

  template <class U>
  bool operator==(const LargePageAllocator<U>&) const noexcept {
    return true;
  }

 private:
  static constexpr std::size_t kAlignment = alignof(T) > kSmallArrayAlignment ? alignof(T) : kSmallArrayAlignment;
};

/// A per-ball or per-list-entry array of the engine (see LargePageAllocator).
template <class T>
using LargeArray = std::vector<T, LargePageAllocator<T>>;

/// Bytes of a small page: the unit in which the kernel backs memory at its first write.
inline constexpr std::size_t kSmallPageBytes = 4096;

/// Makes sure that v has room for `count` elements. Where it has not, it makes room for 1/16 more, or
/// for twice its old room where that is more (an array that grows a little from one list build to
/// the next then stays in its allocation, and one that keeps growing is not moved often), and
/// writes a byte into every page of the room; v's size and elements are unchanged. v then grows up
/// to that room without allocating or faulting a page in. A first write to a page costs about 10 us
/// on the development machine: a list rebuild of the 20 x 20 x 50 bed that faults its 622 pages in
/// takes 10.2 ms against 4.9 ms without (ARCHITECTURE.md §2). Resizing would not touch the room:
/// Eigen's vectors leave their coefficients unwritten.
template <class Vector>
void reserve_touched(Vector& v, std::size_t count) {
  if (v.capacity() >= count) return;
  count = std::max({count + count / 16, 2 * v.capacity(), kSmallPageBytes / sizeof(typename Vector::value_type)});
  v.reserve(count);
  using T = typename Vector::value_type;
  volatile unsigned char* room = reinterpret_cast<unsigned char*>(v.data());
  const std::size_t begin = v.size() * sizeof(T), end = count * sizeof(T);
  for (std::size_t b = begin; b < end; b += kSmallPageBytes) room[b] = 0;
  room[end - 1] = 0;  // the last page, when the room does not start at a page's start
}

/// reserve_touched(v, count), then v.resize(count).
template <class Vector>
void resize_touched(Vector& v, std::size_t count) {
  reserve_touched(v, count);
  v.resize(count);
}

}  // namespace pressdem
