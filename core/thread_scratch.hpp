#pragma once
/// Alignment of per-thread scratch that lies side by side in one array (one element per thread).
#include <cstddef>

namespace pressdem {

/// Bytes: one page. On the 2-core development machine with its cores far apart (a cache line
/// handed between them in 176 ns), under 64-byte alignment the second thread's pair regions take
/// 1.5x to 2x their time alone, and page alignment takes the bed's step on 2 threads from 33.6 to
/// 27.8 ns per particle-step (ARCHITECTURE.md §5).
/// The reading: a core's hardware prefetchers follow a stream of loads up to the end of its 4 KiB
/// page, so a thread working at the end of its own scratch pulls the start of the next thread's
/// (its lane count and indices) into its caches, and that thread's next writes fetch the lines
/// back from the other core.
inline constexpr std::size_t kThreadScratchAlignment = 4096;

}  // namespace pressdem
