#pragma once
/// The step's force phase and finish as one OpenMP parallel region without a barrier
/// (ARCHITECTURE.md §5).
///
/// Race-free by construction, and the trajectory does not depend on the thread count: every write
/// goes to memory owned by the loop index. Wall contacts loop over particles and write only that
/// particle's force and wall history. Particle pairs are evaluated once per pair over the half
/// list, in fixed regions of consecutive particles (physics/work_split.hpp), each region taken by
/// one thread: a pair inside a region is added to both particles at once, a pair across regions
/// writes the partner's share into the entry's record; each block of particles then gathers its
/// records in a fixed order once the regions that write to it are done. Only scalar energy sums and
/// wall loads are reduced across threads, over blocks in block order (the per-ball loops are SIMD
/// loops whose reductions, `omp simd`, touch only the ledger's sums).
///
/// The hand-over: thread t owns the pair regions of its share and their blocks. It takes the wall
/// contacts of its blocks, then pair regions from an AffineQueue (its own share first), each once
/// the wall contacts of the region's blocks are done, then the finish of its blocks, each once the
/// regions that write to the block are done (RoundFlags: core/round_flags.hpp).
#include <cstdint>

#include "core/affine_queue.hpp"
#include "core/round_flags.hpp"

namespace pressdem {

struct EngineState;

/// The hand-over state of compute_forces_and_finish(): each call is one round.
struct HandOver {
  RoundFlags wall_done;                     ///< per reduction block: its wall contacts done in round `round`
  RoundFlags region_done;                   ///< per pair region: done in round `round`
  std::uint64_t round = 0;                  ///< calls of compute_forces_and_finish()
  double walls_done_at = 0.0, pairs_done_at = 0.0;  ///< omp_get_wtime() of the last call (s)
  AffineQueue queue;                        ///< hands the pair regions out to the threads
};

/// The step's forces and its finish: the wall contacts block by block, each pair region once the
/// wall contacts of its blocks are done (HandOver::wall_done), and each block's gather and finish
/// once the pair regions that write to its balls are done (PairRecords::block_regions,
/// HandOver::region_done). Then the reductions, in the order of the phases. Kick: the second half
/// kick (not at the start). Sets HandOver::walls_done_at and pairs_done_at.
void compute_forces_and_finish(EngineState& engine, bool kick);

}  // namespace pressdem
