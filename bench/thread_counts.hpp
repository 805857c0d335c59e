#pragma once
/// The benchmarks' thread-count argument: a comma-separated list of single digits ("1,2").
#include <cstdlib>
#include <vector>

namespace pressdem::bench {

inline std::vector<int> thread_counts(const char* list) {
  std::vector<int> counts;
  for (const char* c = list; *c; ++c)
    if (*c >= '1' && *c <= '9') counts.push_back(std::atoi(c));
  return counts;
}

}  // namespace pressdem::bench
