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
namespace pressdem {

struct EngineState;

/// The step's forces and its finish: the wall contacts block by block, each pair region once the
/// wall contacts of its blocks are done (wall_done), and each block's gather and finish once the
/// pair regions that write to its balls are done (block_regions, region_done). Then the
/// reductions, in the order of the phases. Kick: the second half kick (not at the start). Sets
/// walls_done_at and pairs_done_at.
void compute_forces_and_finish(EngineState& engine, bool kick);

}  // namespace pressdem
