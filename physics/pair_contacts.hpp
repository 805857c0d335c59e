#pragma once
/// Contacts between balls (ARCHITECTURE.md §5, §6): each pair region's list entries pass the pair
/// filter into batches of touching pairs, a batch evaluates the contact law
/// (physics/pair_batch.hpp), and each pair is booked once: onto both balls when the partner lies in
/// the region, else the partner's share into the entry's record (physics/pair_records.hpp).
#include <cstddef>
#include <vector>

#include "physics/block_sums.hpp"
#include "physics/pair_batch.hpp"

namespace pressdem {

struct EngineState;

/// The pair contacts' scratch.
struct PairContactData {
  std::vector<BlockSums> sums;       ///< per pair region
  std::vector<PairBatch> batches;    ///< one batch of touching pairs per thread
};

/// The pairs of pair region r by the calling thread; dispatches on the law and the observer.
void pair_contacts_of_region(EngineState& engine, std::size_t r);
/// Pair spring energy, slip and overlap from the regions, in region order.
void reduce_pair_contacts(EngineState& engine);

}  // namespace pressdem
