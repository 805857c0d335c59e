#pragma once
/// The time loop: velocity Verlet (central differences) for translation and rotation of spheres,
/// neighbour list upkeep, particle and wall contacts, damping, energy ledger and guards.
///
/// OpenMP strategy (race-free by construction, and the trajectory does not depend on the thread
/// count): every write goes to memory owned by the loop index. Wall contacts loop over particles
/// and write only that particle's force and wall history. Particle pairs are evaluated once per
/// pair over the half list, in fixed regions of consecutive particles, each region owned by one
/// thread: a pair inside a region is added to both particles at once, a pair across regions writes
/// the partner's share into the entry's record; each block of particles then gathers its records in
/// a fixed order once the regions that write to it are done (compute_forces_and_finish). Only scalar
/// energy sums and wall loads are reduced across threads (the per-ball loops are SIMD loops whose
/// reductions, `omp simd`, touch only the ledger's sums).
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/affine_queue.hpp"
#include "core/neighbour_list.hpp"
#include "core/particle_store.hpp"
#include "core/round_flags.hpp"
#include "core/time_step.hpp"
#include "geometry/wall.hpp"
#include "physics/contact_observer.hpp"
#include "physics/energy_ledger.hpp"
#include "physics/pair_batch.hpp"
#include "physics/wall_batch.hpp"
#include "physics/simulation_config.hpp"
#include "physics/travel_guard.hpp"

namespace pressdem {

/// Most walls a simulation takes: the wall candidates of a ball are one bit per wall in a std::uint32_t.
inline constexpr std::size_t kMaxWalls = 32;

/// Load the particles put on one wall in the current step.
struct WallLoad {
  Vec3 force = Vec3::Zero();    ///< total force on the wall (N)
  Vec3 torque = Vec3::Zero();   ///< about the wall's body origin (N m); torque.z() is the axial (shaft) torque
  double normal_force = 0.0;    ///< sum of compressive normal contact forces (N)
  double power = 0.0;           ///< rate of work of the wall on the particles (W)
  double work = 0.0;            ///< cumulative work on the particles (J)
  int contacts = 0;
};

/// Wall-clock seconds spent in each phase of the step since the start (for the cost split). On more
/// than one thread the force phases overlap: the wall contacts count until the last block's are
/// done, the pair contacts from then until the last pair region is done.
struct PhaseTimes {
  double neighbours = 0.0;     ///< list upkeep and rebuilds, wall candidates, re-sorting
  double wall_contacts = 0.0;
  double pair_contacts = 0.0;  ///< incl. the finish of blocks alongside the last regions
  double integration = 0.0;    ///< kick, drift, gather, damping, ledger terms
  double measurements = 0.0;   ///< the observer's end of step
};

/// Tangential history of one particle pair, by ids: shear of a relative to b (m).
struct PairHistoryRecord {
  std::uint32_t id_a = 0, id_b = 0;
  Vec3 shear = Vec3::Zero();
};

/// Everything a continued run needs to be bit-identical to an uninterrupted one.
struct SimulationState {
  ParticleStore particles;                 ///< incl. forces of the last step and wall histories
  std::vector<PairHistoryRecord> pair_history;
  std::vector<RigidMotion> wall_motion;
  std::vector<double> wall_work;           ///< J, per wall
  std::vector<double> previous_wall_power; ///< W, per wall
  EnergyLedger ledger;
  double previous_damping_power_forward = 0.0;
  double previous_wall_dashpot_power = 0.0;
  double gravity_potential0 = 0.0;
  std::uint64_t step = 0;
  double time = 0.0;
  /// First particle of each pair region and the end (Simulation::split_work()): the regions decide
  /// the summation order of the forces, so a restart carries them on until the next re-sort.
  std::vector<std::uint32_t> region_start;
};

/// Receives control over wall velocities once per step, after the forces of the step are known.
class WallController {
 public:
  virtual ~WallController() = default;
  /// May change walls[k].motion.velocity / angular_velocity for the next step. dt in s.
  virtual void update(std::vector<Wall>& walls, const std::vector<WallLoad>& loads, double dt) = 0;
};

/// Critical time step (s) of a scene: the stiffest contact mode its particles and walls can form.
double scene_critical_dt(const SimulationConfig& config, const ParticleStore& particles, std::size_t wall_count);

class Simulation {
 public:
  Simulation(SimulationConfig config, ParticleStore particles, std::vector<Wall> walls);

  /// Advances one step of config().dt. Throws GuardTripped when a stop guard trips.
  void step();
  void run(std::uint64_t steps);

  const SimulationConfig& config() const noexcept { return config_; }
  const ParticleStore& particles() const noexcept { return particles_; }
  ParticleStore& particles() noexcept { return particles_; }
  const std::vector<Wall>& walls() const noexcept { return walls_; }
  std::vector<Wall>& walls() noexcept { return walls_; }
  const std::vector<WallLoad>& wall_loads() const noexcept { return wall_loads_; }
  const NeighbourList& neighbours() const noexcept { return neighbours_; }
  /// Per particle: bit w set when wall w may touch it before the next list build.
  const LargeArray<std::uint32_t>& wall_candidates() const noexcept { return wall_candidates_; }
  const EnergyLedger& ledger() const noexcept { return ledger_; }
  std::uint64_t step_count() const noexcept { return step_; }
  double time() const noexcept { return time_; }
  /// Critical time step of this scene (s), see critical_time_step().
  double critical_dt() const noexcept { return critical_dt_; }
  const PhaseTimes& phase_times() const noexcept { return phase_times_; }
  /// Bytes held by the particles, the neighbour list, the contact records and the step's scratch
  /// (capacities; the walls and the observer are not counted).
  std::size_t memory_bytes() const noexcept;
  /// Largest overlap / smaller radius of the last step (-).
  double max_overlap_fraction() const noexcept { return max_overlap_.fraction; }

  void set_observer(ContactObserver* observer) noexcept { observer_ = observer; }
  void set_controller(WallController* controller) noexcept { controller_ = controller; }

  SimulationState save_state() const;
  /// Continues from a saved state (instead of initialise()); the scene must have the same walls.
  void restore_state(const SimulationState& state);

  /// Recomputes forces, ledger terms and wall candidates from the current state (used at start).
  void initialise();

 private:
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
  struct OverlapRecord {
    double fraction = 0.0;
    std::uint32_t a = 0, b = 0;  ///< ids; b = UINT32_MAX for a wall contact
    int wall = -1;
  };
  /// With Move: half kick and drift of every ball. Always: the largest squared displacement since
  /// the list build (largest_move2_), the gravity potential (drift_potential_) and whether every
  /// position is finite (positions_finite_), summed over the blocks in block order.
  template <bool Move>
  void kick_drift_and_measure();
  /// kick_drift_and_measure() of balls begin .. end - 1; Built: the list's reference positions exist.
  template <bool Move, bool Built>
  void drift_balls(std::size_t begin, std::size_t end, PositionSums& sums);
  void maintain_neighbours();
  /// Derived state of a new list: wall candidates, (with split) new pair regions, the wall candidates
  /// per block, cross-region records, wall poses at build. ball_moved: the largest ball displacement
  /// since the previous build (m), infinite when the particles were re-ordered or no previous build
  /// exists.
  void after_list_build(double ball_moved, bool split);
  void update_wall_candidates(double ball_moved);
  /// Cuts the particles into pair regions of equal cost (region_start_: balanced_borders() of a cost
  /// per particle from its list row and its wall candidates), then cut_blocks(). Only at the start and
  /// at a re-sort, so the regions (which decide the summation order) are a function of the trajectory
  /// alone: the same for every thread count and for a run restarted from a checkpoint.
  void split_work();
  /// Cuts each pair region into blocks of about kBlock particles (block_start_, region_first_block_).
  void cut_blocks();
  /// wall_balls_ and wall_ball_start_ from the wall candidates and the blocks.
  void list_wall_balls();
  std::size_t block_count() const noexcept { return block_start_.size() - 1; }
  /// First block of the pair regions of share s (0 <= s <= team) of a team of `team` threads: the
  /// blocks whose drift, wall contacts and finish thread s takes.
  std::size_t share_first_block(int s, int team) const noexcept;
  /// Fills poses_ with the walls' current poses.
  void freeze_wall_poses();
  void index_cross_region_records();
  /// The step's forces and its finish in one parallel region without a barrier: the wall contacts
  /// block by block, each pair region once the wall contacts of its blocks are done (wall_done_), and
  /// each block's gather and finish once the pair regions that write to its balls are done
  /// (block_regions_, region_done_). Then the reductions, in the order of the phases. Kick: the second
  /// half kick (not at initialise()). Sets walls_done_at_ and pairs_done_at_.
  void compute_forces_and_finish(bool kick);
  /// Scratch sizes, the sums' zeroes and the wall poses, before the region.
  void prepare_wall_contacts();
  /// The contacts of the balls of block b with the walls (the calling thread's batch).
  void wall_contacts_of_block(std::size_t b);
  /// Wall loads, wall spring energy and the step's slip and overlap from the blocks, in block order.
  void reduce_wall_contacts();
  /// The pairs of pair region r by the calling thread; dispatches on the law and the observer.
  void pair_contacts_of_region(std::size_t r);
  /// Pair spring energy, slip and overlap from the regions, in region order.
  void reduce_pair_contacts();
  /// The pairs of pair region r (batch: the calling thread's scratch, s: the region's sums);
  /// Observed: tell the observer of every touching pair.
  template <bool Viscous, bool Observed>
  void compute_pair_region(std::size_t r, PairBatch& batch, BlockSums& s);
  /// The pair filter: appends the list entries from `first` on that touch to batch (entry, row,
  /// partner, dx .. dz, ri, rj), in list order, until the batch has no room for one more group of
  /// entries (eight with AVX-512, four with AVX2, one otherwise) or the entries end at `end`, and
  /// returns the first entry not looked at; clears the history and record of the entries that
  /// touched and are now apart. Eight entries at a time with AVX-512, four with
  /// AVX2 only, one at a time otherwise or unless small: the particle count fits an int32 (the AVX-512
  /// gathers' ball indices; entry indices travel as 32-bit lanes, any uint32 value).
  template <bool Viscous>
  std::uint32_t take_touching(std::uint32_t first, std::uint32_t end, bool small, PairBatch& batch);
  enum class Damping { none, local, viscous };
  Damping damping_model() const noexcept;
  /// Block b's gather (the records of its balls from earlier pair regions) and finish_balls().
  template <Damping Model>
  void finish_block(std::size_t b, bool kick);
  /// The ledger's kinetic, gravity and damping terms and the guard's inputs from the blocks.
  void reduce_finish();
  /// Finishes the step of balls begin .. end - 1 (gravity unless the ball has records, damping, the
  /// second half kick when Kick, kinetic and damping sums into sums).
  template <Damping Model, bool Kick>
  void finish_balls(std::size_t begin, std::size_t end, BlockSums& sums);
  void check_guards();
  /// Stops (or warns about) the run; suggested_dt (s, when finite): the guard's own suggestion.
  void trip(const std::string& what, double suggested_dt = INFINITY);

  SimulationConfig config_;
  ParticleStore particles_;
  std::vector<Wall> walls_;
  std::vector<WallLoad> wall_loads_;
  std::vector<RigidMotion> wall_pose_at_build_;
  std::vector<FrozenPose> poses_;               ///< wall poses of the current step
  std::vector<BlockSums> wall_sums_;            ///< scratch of the reductions: per block
  std::vector<BlockSums> pair_sums_;            ///< per pair region
  std::vector<BlockSums> finish_sums_;          ///< per block
  std::vector<PositionSums> position_sums_;     ///< scratch of the drift: per block, of the current positions
  double largest_move2_ = INFINITY;             ///< m^2, see kick_drift_and_measure()
  double drift_potential_ = 0.0;                ///< - sum m g.x of the current positions (J)
  bool positions_finite_ = true;                ///< every coordinate of the current positions is finite
  std::vector<WallLoad> block_loads_;           ///< scratch: wall loads per block
  NeighbourList neighbours_;
  EnergyLedger ledger_;
  ContactObserver* observer_ = nullptr;
  WallController* controller_ = nullptr;

  LargeArray<std::uint32_t> wall_candidates_;  ///< bit w set: wall w may touch the particle
  /// Per particle and wall [i * walls + w]: a lower bound of (signed distance - radius) at the last
  /// list build (m), rounded down. A wall that was far away needs no exact query at the next build
  /// while the bound minus the ball's and the wall's motion since then still exceeds half the skin.
  LargeArray<float> wall_clearance_;
  std::vector<std::uint32_t> region_start_;     ///< pair region r: particles region_start_[r] .. region_start_[r + 1] - 1
  std::vector<std::uint32_t> region_first_block_;  ///< pair region r: blocks region_first_block_[r] .. [r + 1] - 1
  std::vector<std::uint32_t> block_start_{0};  ///< reduction block b: particles block_start_[b] .. block_start_[b + 1] - 1
  LargeArray<std::uint32_t> wall_balls_;       ///< the particles with wall candidates, ascending
  std::vector<std::uint32_t> wall_ball_start_;  ///< per reduction block: its first entry in wall_balls_
  /// What one neighbour-list entry across pair regions contributes to its partner in the current
  /// step (the row particle's share is added to its force and torque in the pair loop itself).
  /// Records are stored grouped by partner in reverse-list order, so the gather reads them contiguously.
  struct PairTerm {
    Vec3 force = Vec3::Zero();           ///< on the row particle (N); the partner gets -force
    Vec3 partner_torque = Vec3::Zero();  ///< on the partner (N m), about its centre
  };
  LargeArray<PairTerm> pair_terms_;           ///< per record
  /// Plain pointers to the arrays of the pair loop, so that its loops keep them in registers (no
  /// loop of the pair phase resizes an array).
  struct PairArrays {
    const Vec3 *x, *v, *w;
    const double *radius, *mass;
    const std::uint32_t* id;
    Vec3 *force, *torque;
    const std::uint32_t *row, *partner;   ///< per list entry
    Vec3* shear;                          ///< per list entry
    std::uint8_t* touching;               ///< per list entry
    const std::uint32_t* record_of;       ///< per list entry: its record or kNoRecord
    PairTerm* terms;                      ///< per record
    Vec3 *dashpot_force, *dashpot_torque; ///< per particle, viscous model only
    Vec3 *record_dashpot_force, *record_dashpot_torque;  ///< per record, viscous ball-ball law only
  };
  PairArrays pair_arrays() noexcept;
  /// Per particle j: the records of its pairs with rows of earlier pair regions are
  /// cross_record_offset_[j] .. cross_record_offset_[j+1] (size n + 1).
  LargeArray<std::uint32_t> cross_record_offset_;
  /// Per neighbour-list entry: its record when the partner lies in another pair region, else kNoRecord.
  LargeArray<std::uint32_t> entry_record_;
  LargeArray<std::uint32_t> cross_balls_;       ///< the particles with records, ascending
  std::vector<std::uint32_t> cross_ball_start_;  ///< per reduction block: its first entry in cross_balls_
  /// The pair regions first .. last write to the balls of a block: their own rows and partners, and
  /// the records of earlier regions' rows. Its finish waits for them (compute_forces_and_finish).
  struct RegionSpan {
    std::uint32_t first = 0, last = 0;
  };
  std::vector<RegionSpan> block_regions_;       ///< per reduction block, from the list build
  RoundFlags wall_done_;                        ///< per reduction block: its wall contacts done in round force_round_
  RoundFlags region_done_;                      ///< per pair region: done in round force_round_
  std::uint64_t force_round_ = 0;               ///< calls of compute_forces_and_finish()
  double walls_done_at_ = 0.0, pairs_done_at_ = 0.0;  ///< omp_get_wtime() of the last call (s)
  static constexpr std::uint32_t kNoRecord = UINT32_MAX;
  std::vector<PairBatch> pair_batches_;         ///< scratch: one batch of touching pairs per thread
  AffineQueue pair_queue_;                      ///< hands the pair regions out to the threads
  std::vector<WallBatch> wall_batches_;         ///< scratch: one batch of wall contacts per thread
  LargeArray<Vec3> pair_dashpot_force_;        ///< per record, viscous ball-ball law only: dashpot part of the force (N)
  LargeArray<Vec3> pair_dashpot_torque_;       ///< per record, viscous ball-ball law only: its torque on the partner
  LargeArray<Vec3> dashpot_force_;             ///< per particle, viscous model only: dashpot force of its walls
                                                ///< and of its own list row (N)
  LargeArray<Vec3> dashpot_torque_;            ///< per particle, viscous model only: their torque (N m)

  double critical_dt_ = 0.0;
  double min_radius_ = 0.0;                     ///< smallest ball radius (m)
  double pair_spring_energy_ = 0.0, wall_spring_energy_ = 0.0;
  double step_slip_ = 0.0, step_damping_ = 0.0;
  std::vector<double> previous_wall_power_;    ///< per wall, of the previous step (W)
  double previous_damping_power_forward_ = 0.0;
  double wall_dashpot_power_ = 0.0, previous_wall_dashpot_power_ = 0.0;
  double guard_kinetic_ = 0.0;
  double gravity_potential0_ = 0.0;
  OverlapRecord max_overlap_;
  TravelGuard travel_guard_;
  PhaseTimes phase_times_;
  std::uint32_t nonfinite_id_ = UINT32_MAX;
  bool initialised_ = false;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  bool warned_ = false;
};

}  // namespace pressdem
