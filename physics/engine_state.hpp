#pragma once
/// The engine's data, private to physics/: one struct that the units of the step take by reference
/// (physics/integrator.hpp, physics/neighbour_upkeep.hpp, physics/wall_contacts.hpp,
/// physics/pair_contacts.hpp, physics/pair_records.hpp, physics/step_schedule.hpp,
/// physics/ledger_terms.hpp, physics/stability_guards.hpp, physics/simulation_state.hpp). The
/// fields are grouped by the unit that writes them; Simulation (physics/simulation.hpp) owns one.
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/affine_queue.hpp"
#include "core/large_page_allocator.hpp"
#include "core/neighbour_list.hpp"
#include "core/particle_store.hpp"
#include "core/round_flags.hpp"
#include "geometry/rigid_motion.hpp"
#include "geometry/wall.hpp"
#include "geometry/wall_broad_phase.hpp"
#include "physics/contact_observer.hpp"
#include "physics/energy_ledger.hpp"
#include "physics/pair_batch.hpp"
#include "physics/phase_times.hpp"
#include "physics/simulation_config.hpp"
#include "physics/wall_batch.hpp"
#include "physics/wall_load.hpp"
#include "physics/work_split.hpp"

namespace pressdem {

/// Partial sums of one block of particles (reductions combine blocks in order).
struct BlockSums {
  double spring = 0, slip = 0;
  double kinetic_t = 0, kinetic_r = 0, damp_back = 0, damp_forward = 0;
  double gravity_correction = 0; ///< sum of m (2 a.g - g^2): corrects the time-centred kinetic energy to
                                 ///< leave gravity's acceleration out (kg m^2/s^4), for the guard
  double wall_dashpot_power = 0; ///< power of the walls' dashpot forces on the particles (W)
  double overlap = 0;
  std::uint32_t overlap_a = 0, overlap_b = UINT32_MAX;
  int overlap_wall = -1;
  std::uint32_t nonfinite = UINT32_MAX;
};

/// Sums over one block of particles of what depends on the positions only.
struct PositionSums {
  double potential = 0;  ///< - sum m g.x (J)
  double probe = 0;      ///< sum of the coordinates: not finite as soon as one is not (m)
  double moved2 = 0;     ///< largest squared displacement since the list build (m^2)
};

/// The largest overlap of a step, for the guard.
struct OverlapRecord {
  double fraction = 0.0;
  std::uint32_t a = 0, b = 0;  ///< ids; b = UINT32_MAX for a wall contact
  int wall = -1;
};

/// What one neighbour-list entry across pair regions contributes to its partner in the current
/// step (the row particle's share is added to its force and torque in the pair loop itself).
/// Records are stored grouped by partner in reverse-list order, so the gather reads them contiguously.
struct PairTerm {
  Vec3 force = Vec3::Zero();           ///< on the row particle (N); the partner gets -force
  Vec3 partner_torque = Vec3::Zero();  ///< on the partner (N m), about its centre
};

/// The pair regions first .. last write to the balls of a block: their own rows and partners, and
/// the records of earlier regions' rows. Its finish waits for them (compute_forces_and_finish).
struct RegionSpan {
  std::uint32_t first = 0, last = 0;
};

/// A list entry whose partner lies in its own pair region has no record.
inline constexpr std::uint32_t kNoRecord = UINT32_MAX;

struct EngineState {
  SimulationConfig config;
  ParticleStore particles;
  std::vector<Wall> walls;
  std::vector<WallLoad> wall_loads;
  std::vector<RigidMotion> wall_pose_at_build;
  std::vector<FrozenPose> poses;               ///< wall poses of the current step
  std::vector<BlockSums> wall_sums;            ///< scratch of the reductions: per block
  std::vector<BlockSums> pair_sums;            ///< per pair region
  std::vector<BlockSums> finish_sums;          ///< per block
  std::vector<PositionSums> position_sums;     ///< scratch of the drift: per block, of the current positions
  double largest_move2 = INFINITY;             ///< m^2, see kick_drift_and_measure()
  double drift_potential = 0.0;                ///< - sum m g.x of the current positions (J)
  bool positions_finite = true;                ///< every coordinate of the current positions is finite
  std::vector<WallLoad> block_loads;           ///< scratch: wall loads per block
  NeighbourList neighbours;
  EnergyLedger ledger;
  ContactObserver* observer = nullptr;
  WallController* controller = nullptr;

  WallBroadPhase broad_phase;                  ///< wall candidates per particle (geometry/wall_broad_phase.hpp)
  WorkSplit split;                             ///< pair regions and reduction blocks (physics/work_split.hpp)
  LargeArray<std::uint32_t> wall_balls;        ///< the particles with wall candidates, ascending
  std::vector<std::uint32_t> wall_ball_start;  ///< per reduction block: its first entry in wall_balls
  LargeArray<PairTerm> pair_terms;             ///< per record
  /// Per particle j: the records of its pairs with rows of earlier pair regions are
  /// cross_record_offset[j] .. cross_record_offset[j+1] (size n + 1).
  LargeArray<std::uint32_t> cross_record_offset;
  /// Per neighbour-list entry: its record when the partner lies in another pair region, else kNoRecord.
  LargeArray<std::uint32_t> entry_record;
  LargeArray<std::uint32_t> cross_balls;        ///< the particles with records, ascending
  std::vector<std::uint32_t> cross_ball_start;  ///< per reduction block: its first entry in cross_balls
  std::vector<RegionSpan> block_regions;        ///< per reduction block, from the list build
  RoundFlags wall_done;                         ///< per reduction block: its wall contacts done in round force_round
  RoundFlags region_done;                       ///< per pair region: done in round force_round
  std::uint64_t force_round = 0;                ///< calls of compute_forces_and_finish()
  double walls_done_at = 0.0, pairs_done_at = 0.0;  ///< omp_get_wtime() of the last call (s)
  std::vector<PairBatch> pair_batches;          ///< scratch: one batch of touching pairs per thread
  AffineQueue pair_queue;                       ///< hands the pair regions out to the threads
  std::vector<WallBatch> wall_batches;          ///< scratch: one batch of wall contacts per thread
  LargeArray<Vec3> pair_dashpot_force;          ///< per record, viscous ball-ball law only: dashpot part of the force (N)
  LargeArray<Vec3> pair_dashpot_torque;         ///< per record, viscous ball-ball law only: its torque on the partner
  LargeArray<Vec3> dashpot_force;               ///< per particle, viscous model only: dashpot force of its walls
                                                ///< and of its own list row (N)
  LargeArray<Vec3> dashpot_torque;              ///< per particle, viscous model only: their torque (N m)

  double critical_dt = 0.0;
  double min_radius = 0.0;                      ///< smallest ball radius (m)
  double pair_spring_energy = 0.0, wall_spring_energy = 0.0;
  double step_slip = 0.0, step_damping = 0.0;
  std::vector<double> previous_wall_power;      ///< per wall, of the previous step (W)
  double previous_damping_power_forward = 0.0;
  double wall_dashpot_power = 0.0, previous_wall_dashpot_power = 0.0;
  double guard_kinetic = 0.0;
  double gravity_potential0 = 0.0;
  OverlapRecord max_overlap;
  PhaseTimes phase_times;
  std::uint32_t nonfinite_id = UINT32_MAX;
  bool initialised = false;
  std::uint64_t step = 0;
  double time = 0.0;
  bool warned = false;
};

}  // namespace pressdem
