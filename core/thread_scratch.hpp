#pragma once
/// Alignment of per-thread scratch that lies side by side in one array (one element per thread).
#include <cstddef>

namespace pressdem {

/// Bytes: one page. A core's hardware prefetchers follow a stream of loads to the end of a 4 KiB
/// page, so with cache-line alignment alone a thread working at the end of its own scratch pulls the
/// start of the next thread's (its lane count and indices) into its own caches, and that thread's
/// next writes must fetch the lines back from the other core. On the 2-core AMD EPYC of
/// 2026-12-21 (a cache line between the cores: 176 ns) this cost the second thread's pair regions
/// 1.5x to 2x their time (docs/performance.md, "Night of 2026-12-21, later").
inline constexpr std::size_t kThreadScratchAlignment = 4096;

}  // namespace pressdem
