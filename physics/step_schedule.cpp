#include "physics/step_schedule.hpp"

#include <array>
#include <atomic>

#include <omp.h>

#include "physics/engine_state.hpp"
#include "physics/integrator.hpp"
#include "physics/ledger_terms.hpp"
#include "physics/pair_contacts.hpp"
#include "physics/wall_contacts.hpp"

namespace pressdem {

namespace {

/// How many blocks a thread's finish may put off while their pair regions are in another thread's
/// hands: the blocks of about three regions of the 20 x 20 x 50 bed (48 blocks).
constexpr std::size_t kDeferredBlocks = 8;

}  // namespace

void compute_forces_and_finish(EngineState& engine, bool kick) {
  const std::size_t blocks = engine.split.block_count();
  const int threads = omp_get_max_threads();
  // Scratch reused from step to step: no allocation in the step loop once sizes are reached.
  prepare_wall_contacts(engine);
  engine.pair_contacts.sums.assign(kPairRegions, BlockSums{});
  engine.finish_sums.assign(blocks, BlockSums{});
  if (engine.pair_contacts.batches.size() < static_cast<std::size_t>(threads)) engine.pair_contacts.batches.resize(threads);
  engine.hand_over.wall_done.resize(blocks);
  engine.hand_over.region_done.resize(kPairRegions);
  const std::uint64_t round = ++engine.hand_over.round;
  // Thread t owns the pair regions of its share and their blocks (share_first_block): it takes the
  // wall contacts of its blocks (the drift's), then the pair regions of its share from the back
  // (those over its freshest blocks first) and the others' from their back (the next their owner
  // would take), then the finish of its blocks. A region waits for the wall contacts of its blocks, a
  // block's finish for the regions that write to its balls (block_regions). So a thread through with
  // one phase goes on with the next without a barrier, and one whose core runs slower in this step
  // (another tenant on a shared host) takes fewer regions. The regions are of equal cost
  // (split_work), so the shares end together; a block finished by another thread would cost both
  // threads more in moved cache lines, then and at the next drift, than it saves. No result depends
  // on the thread (ARCHITECTURE.md §5).
  engine.hand_over.queue.reset(kPairRegions, threads);
  std::atomic<std::size_t> wall_blocks_left{blocks}, regions_left{kPairRegions};
  engine.hand_over.walls_done_at = engine.hand_over.pairs_done_at = omp_get_wtime();
  auto finish = [&](std::size_t b) {
    engine.hand_over.region_done.wait_all_done(engine.records.block_regions[b].first, engine.records.block_regions[b].last, round);
    finish_block(engine, b, kick);
  };
#pragma omp parallel
  {
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    const std::size_t own_first = engine.split.share_first_block(t, team);
    const std::size_t own_end = engine.split.share_first_block(t + 1, team);
    for (std::size_t b = own_first; b < own_end; ++b) {
      wall_contacts_of_block(engine, b);
      engine.hand_over.wall_done.mark_done(b, round);
      if (wall_blocks_left.fetch_sub(1, std::memory_order_relaxed) == 1) engine.hand_over.walls_done_at = omp_get_wtime();
    }
    // Each wait below ends: every wall block and region is in a running thread's hands.
    for (std::int64_t r; (r = engine.hand_over.queue.next(t, AffineQueue::End::back, AffineQueue::End::back)) >= 0;) {
      const std::size_t first = engine.split.region_first_block[r], end = engine.split.region_first_block[r + 1];
      if (first < end) engine.hand_over.wall_done.wait_all_done(first, end - 1, round);
      pair_contacts_of_region(engine, static_cast<std::size_t>(r));
      engine.hand_over.region_done.mark_done(static_cast<std::size_t>(r), round);
      if (regions_left.fetch_sub(1, std::memory_order_relaxed) == 1) engine.hand_over.pairs_done_at = omp_get_wtime();
    }
    // Blocks whose regions are not done yet (a region another thread took) wait, up to
    // kDeferredBlocks of them in the order taken, while the thread finishes the next ones.
    std::array<std::size_t, kDeferredBlocks> deferred;
    std::size_t first_deferred = 0, deferred_count = 0;
    for (std::size_t b = own_first; b < own_end; ++b) {
      if (engine.hand_over.region_done.all_done(engine.records.block_regions[b].first, engine.records.block_regions[b].last, round)) {
        finish(b);
        continue;
      }
      if (deferred_count == kDeferredBlocks) {
        finish(deferred[first_deferred]);
        first_deferred = (first_deferred + 1) % kDeferredBlocks;
        --deferred_count;
      }
      deferred[(first_deferred + deferred_count++) % kDeferredBlocks] = b;
    }
    for (; deferred_count > 0; --deferred_count, first_deferred = (first_deferred + 1) % kDeferredBlocks)
      finish(deferred[first_deferred]);
  }
  reduce_wall_contacts(engine);
  reduce_pair_contacts(engine);
  reduce_finish(engine);
}

}  // namespace pressdem
