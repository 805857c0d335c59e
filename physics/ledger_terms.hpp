#pragma once
/// The energy ledger's terms of a step (physics/energy_ledger.hpp, ARCHITECTURE.md §8): kinetic
/// energies, gravity's work, damping by the trapezoid of the back and forward damping powers, the
/// walls' work, the springs' energy and the slip.
namespace pressdem {

struct EngineState;

/// From the finish's block sums, in block order: the kinetic and gravity terms, the step's
/// damping, and the guards' inputs (guard_kinetic, nonfinite_id).
void reduce_finish(EngineState& engine);
/// At the start: the spring energy, the initial mechanical energy, the scale and the walls' power.
void open_ledger(EngineState& engine);
/// At the end of a step: the walls' work (trapezoid of the powers), spring, slip and damping.
void close_step_ledger(EngineState& engine);

}  // namespace pressdem
