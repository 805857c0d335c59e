#pragma once
/// Neighbour-list upkeep (ARCHITECTURE.md §6): the list is rebuilt when a ball or a wall moved too
/// far for the skin, and the particles are re-sorted into cell order every resort_every_steps
/// steps; each build renews what derives from the list.
namespace pressdem {

struct EngineState;

/// Rebuilds the list (and re-sorts first when due) after the drift; else does nothing.
void maintain_neighbours(EngineState& engine);
/// Derived state of a new list: wall candidates, (with split) new pair regions, the wall candidates
/// per block, cross-region records, wall poses at build. ball_moved: the largest ball displacement
/// since the previous build (m), infinite when the particles were re-ordered or no previous build
/// exists.
void after_list_build(EngineState& engine, double ball_moved, bool split);

}  // namespace pressdem
