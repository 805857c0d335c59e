#pragma once
/// Velocity Verlet (central differences) for translation and rotation of the balls, in two halves
/// around the force phase (ARCHITECTURE.md §3): kick_drift_and_measure() gives the first half kick
/// and the drift and zeroes the forces; finish_block() completes a block's forces (gravity, the
/// gathered records, damping), gives the second half kick and sums the kinetic and damping terms.
/// Each per-ball loop is one Highway loop over N balls at a time (ARCHITECTURE.md §10); the finish
/// is a template on the scene's damping model (physics/damping.hpp, physics/finish_loop.hpp).
#include <cstddef>

namespace pressdem {

struct EngineState;

/// With Move: half kick and drift of every ball. Always: the forces and torques set to zero, the
/// largest squared displacement since the list build (largest_move2), the gravity potential
/// (drift_potential) and whether every position is finite (positions_finite), summed over the
/// blocks in block order. Thread t takes the blocks of its share (ARCHITECTURE.md §5).
template <bool Move>
void kick_drift_and_measure(EngineState& engine);

/// Block b's gather of records (gather_records()), gravity, damping of the scene's model
/// (config.damping), with kick the second half kick; its kinetic and damping sums into
/// finish_sums[b], and the id of its first ball with a non-finite state when the sums or the
/// positions are not finite.
void finish_block(EngineState& engine, std::size_t b, bool kick);

}  // namespace pressdem
