/// The per-ball arrays' allocator (core/large_page_allocator.hpp): alignment, the huge-page advice
/// the kernel records for the range, and a vector's contents across growth.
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
