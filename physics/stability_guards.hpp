#pragma once
/// The travel guard after the drift, and the guards at the end of a step (ARCHITECTURE.md §4): a non-finite ball, an overlap above
/// guards.max_overlap_fraction, a negative time-centred mechanical energy (dt above the stability
/// limit) and an energy residual above guards.max_energy_residual. Action stop throws GuardTripped
/// (physics/guards.hpp), action warn writes one warning to stderr.
namespace pressdem {

struct EngineState;

void check_guards(EngineState& engine);

/// The travel guard after the drift (physics/travel_guard.hpp): trips when a ball travels so far in
/// this step that it could pass through a wall.
void check_travel(EngineState& engine);

}  // namespace pressdem
