#pragma once
/// Where the wall-clock time of the steps goes (the cost split of a run's summary).

namespace pressdem {

/// Wall-clock seconds spent in each phase of the step since the start. On more than one thread the
/// force phases overlap: the wall contacts count until the last block's are done, the pair contacts
/// from then until the last pair region is done (ARCHITECTURE.md §5).
struct PhaseTimes {
  double neighbours = 0.0;     ///< list upkeep and rebuilds, wall candidates, re-sorting
  double wall_contacts = 0.0;
  double pair_contacts = 0.0;  ///< incl. the finish of blocks alongside the last regions
  double integration = 0.0;    ///< kick, drift, gather, damping, ledger terms
  double measurements = 0.0;   ///< the observer's end of step
};

}  // namespace pressdem
