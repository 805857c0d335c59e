/// The per-ball arrays' allocator (core/large_page_allocator.hpp): alignment, the huge-page advice
/// the kernel records for the range, a vector's contents across growth, and the room that
/// reserve_touched makes and writes into.
#include <sys/resource.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "core/large_page_allocator.hpp"

using namespace pressdem;

namespace {

/// The VmFlags line of the mapping in /proc/self/smaps that holds address p ("" when none does).
std::string vm_flags_of(const void* p) {
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= at && at < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

/// True when the kernel offers transparent huge pages on request ("always" or "madvise" chosen).
bool huge_pages_on_request() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(f, modes);
  return modes.find("[always]") != std::string::npos || modes.find("[madvise]") != std::string::npos;
}

/// Pages this process faulted in so far (minor and major faults).
long page_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt + usage.ru_majflt;
}

/// Page faults while v grows by push_back to n elements.
long faults_filling(LargeArray<std::uint32_t>& v, std::size_t n) {
  const long before = page_faults();
  for (std::size_t i = v.size(); i < n; ++i) v.push_back(static_cast<std::uint32_t>(i));
  return page_faults() - before;
}

}  // namespace

TEST_CASE("large arrays start on a large page, small ones on a cache line", "[unit][memory]") {
  LargePageAllocator<double> alloc;
  const std::size_t large = 3 * kLargePageBytes / sizeof(double) + 5, small = 1000;
  double* a = alloc.allocate(large);
  double* b = alloc.allocate(small);
  CHECK(reinterpret_cast<std::uintptr_t>(a) % kLargePageBytes == 0);
  CHECK(reinterpret_cast<std::uintptr_t>(b) % kSmallArrayAlignment == 0);
  alloc.deallocate(a, large);
  alloc.deallocate(b, small);
}

TEST_CASE("the kernel records the huge-page advice on a large array", "[unit][memory]") {
  if (!huge_pages_on_request()) {
    WARN("transparent huge pages are off on this machine: the advice is not checked");
    return;
  }
  // Two whole large pages and a tail: the advice covers the whole pages, the last one included.
  LargeArray<double> v(2 * kLargePageBytes / sizeof(double) + 100);
  const char* last_page = reinterpret_cast<const char*>(v.data()) + kLargePageBytes;
  // "hg": the mapping's pages may be huge pages on request (MADV_HUGEPAGE, proc(5)).
  CHECK_THAT(vm_flags_of(v.data()), Catch::Matchers::Contains(" hg"));
  CHECK_THAT(vm_flags_of(last_page + kLargePageBytes - 1), Catch::Matchers::Contains(" hg"));
}

TEST_CASE("a large array keeps its values while it grows past the threshold", "[unit][memory]") {
  LargeArray<std::uint32_t> v;
  const std::size_t n = kLargePageBytes / sizeof(std::uint32_t) * 2 + 77;  // from small to large storage
  for (std::size_t i = 0; i < n; ++i) v.push_back(static_cast<std::uint32_t>(3 * i + 1));
  bool same = true;
  for (std::size_t i = 0; i < n; ++i) same = same && v[i] == 3 * i + 1;
  CHECK(same);
  CHECK(reinterpret_cast<std::uintptr_t>(v.data()) % kLargePageBytes == 0);
}

TEST_CASE("reserve_touched makes room for 1/16 more, twice the old room or a page, and keeps the elements", "[unit][memory]") {
  LargeArray<std::uint32_t> v;
  for (std::uint32_t i = 0; i < 1000; ++i) v.push_back(7 * i);
  reserve_touched(v, 5000);
  CHECK(v.capacity() == 5000 + 5000 / 16);
  REQUIRE(v.size() == 1000);
  bool same = true;
  for (std::uint32_t i = 0; i < 1000; ++i) same = same && v[i] == 7 * i;
  CHECK(same);
  const auto* data = v.data();
  reserve_touched(v, v.capacity());  // room enough: nothing moves
  CHECK(v.data() == data);
  CHECK(v.capacity() == 5312);
  reserve_touched(v, 5313);  // 1/16 more would be 5645: twice the old room is more
  CHECK(v.capacity() == 2 * 5312);
  LargeArray<std::uint32_t> small;
  reserve_touched(small, 1);
  CHECK(small.capacity() == kSmallPageBytes / sizeof(std::uint32_t));
  LargeArray<std::uint32_t> none;
  reserve_touched(none, 0);
  CHECK(none.capacity() == 0);
}

TEST_CASE("an array grows into reserve_touched's room without faulting a page in", "[unit][memory]") {
  // 48 MiB, above glibc's largest mmap threshold, so each array gets fresh pages from the kernel.
  const std::size_t n = (std::size_t{48} << 20) / sizeof(std::uint32_t);
  LargeArray<std::uint32_t> plain;
  plain.reserve(n);
  const long plain_faults = faults_filling(plain, n);
  LargeArray<std::uint32_t> touched;
  reserve_touched(touched, n);
  const long touched_faults = faults_filling(touched, n);
  INFO("faults filling 48 MiB: reserve " << plain_faults << ", reserve_touched " << touched_faults);
  CHECK(plain_faults >= 12);  // one per 2 MiB huge page at the least (12 288 on small pages)
  CHECK(touched_faults <= 3);
}
