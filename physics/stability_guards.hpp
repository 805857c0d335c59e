#pragma once
/// The guards at the end of a step (ARCHITECTURE.md §4): a non-finite ball, an overlap above
/// guards.max_overlap_fraction, a negative time-centred mechanical energy (dt above the stability
/// limit) and an energy residual above guards.max_energy_residual. Action stop throws GuardTripped
/// (physics/guards.hpp), action warn writes one warning to stderr.
namespace pressdem {

struct EngineState;

void check_guards(EngineState& engine);

}  // namespace pressdem
