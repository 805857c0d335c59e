#include "physics/simulation.hpp"

#include "core/balanced_split.hpp"
#include "physics/flat_components.hpp"
#include "physics/four_lanes.hpp"
#include "physics/onset_error.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include <omp.h>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace pressdem {

namespace {

/// Reductions are done over blocks of particles combined in block order, so every sum is the same
/// whatever the number of threads. Each pair region is cut into blocks of about this many particles
/// (at most kBlock + kAlign - 1, Simulation::cut_blocks()).
constexpr std::size_t kBlock = 512;

/// Region and block borders are multiples of this many particles: eight doubles (one cache line) of
/// a per-particle scalar, eight Vec3 (three lines) of a vector, so threads working on neighbouring
/// blocks share no line of the per-particle arrays; also the AVX-512 loops' lane count.
constexpr std::size_t kAlign = 8;

/// What a particle costs a step, for splitting it into pair regions of equal cost (the threads take
/// whole regions): per particle (drift and finish), per entry of its list row (filter, and the law
/// when touching) and per wall that may touch it (the wall contact). Nanoseconds on one thread of the
/// 20 x 20 x 50 bed of bench/bed_throughput (docs/performance.md, "2026-12-22, third stop").
constexpr std::uint64_t kParticleCost = 5, kEntryCost = 11, kWallCost = 27;

// The SIMD loops read a std::vector<Vec3> as plain x, y, z components, ball after ball.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

/// The particle store as plain arrays for the per-ball SIMD loops: component c of ball i of a
/// vector quantity is at [3 i + c]. Only for a non-empty store.
struct PlainBalls {
  double* position;
  double* velocity;
  double* omega;
  double* force;
  double* torque;
  const double* mass;
  const double* inv_mass;
  const double* inv_inertia;
};

PlainBalls plain_balls(ParticleStore& p) {
  return {p.position.front().data(), p.velocity.front().data(), p.omega.front().data(),
          p.force.front().data(),    p.torque.front().data(),   p.mass.data(),
          p.inv_mass.data(),         p.inv_inertia.data()};
}

/// The pair loop splits the particles into this many regions of consecutive storage slots, the same
/// for every thread count (so sums keep their order), and hands whole regions to the threads. A pair
/// whose two particles lie in one region is booked onto both at once; only a pair across regions
/// leaves a record for the gather. Cell-sorted storage keeps most pairs inside a region.
constexpr std::size_t kPairRegions = 16;

/// How many blocks a thread's finish may put off while their pair regions are in another thread's
/// hands: the blocks of about three regions of the 20 x 20 x 50 bed (48 blocks).
constexpr std::size_t kDeferredBlocks = 8;

/// How far ahead of the pair filter the list entries' lines are prefetched (entries): about two
/// batches of touching pairs.
constexpr std::uint32_t kPrefetchEntries = 128;

/// Local damping's term -magnitude sign(rate) (magnitude >= 0) as two selects instead of an integer
/// sign, which g++ vectorises with fewer instructions: -magnitude for rate > 0, +magnitude for
/// rate < 0, 0 at rest.
double opposing(double magnitude, double rate) { return rate > 0.0 ? -magnitude : (rate < 0.0 ? magnitude : 0.0); }

std::string format_vec(const Vec3& x) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", x.x(), x.y(), x.z());
  return buf;
}


}  // namespace

double scene_critical_dt(const SimulationConfig& config, const ParticleStore& particles, std::size_t wall_count) {
  if (particles.size() == 0) return INFINITY;
  double min_mass = std::numeric_limits<double>::infinity();
  for (double m : particles.mass) min_mass = std::min(min_mass, m);
  const bool walls = wall_count > 0;
  const ContactModes modes{particles.size() >= 2, walls};
  const double kn = std::max(config.particle_contact.kn, walls ? config.wall_contact.kn : 0.0);
  const double ks = std::max(config.particle_contact.ks, walls ? config.wall_contact.ks : 0.0);
  const double ratio = config.damping == DampingModel::viscous
                           ? std::max(config.particle_contact.viscous_ratio, config.wall_contact.viscous_ratio)
                           : 0.0;
  return critical_time_step(min_mass, kn, ks, modes, ratio);
}

Simulation::Simulation(SimulationConfig config, ParticleStore particles, std::vector<Wall> walls)
    : config_(std::move(config)), particles_(std::move(particles)), walls_(std::move(walls)) {
  if (walls_.size() > kMaxWalls)
    throw std::invalid_argument("at most " + std::to_string(kMaxWalls) + " walls are supported");
  min_radius_ = std::numeric_limits<double>::infinity();
  for (double r : particles_.radius) min_radius_ = std::min(min_radius_, r);
  if (!std::isfinite(min_radius_)) min_radius_ = 0.0;
  if (config_.skin <= 0.0) config_.skin = min_radius_ > 0.0 ? 0.2 * min_radius_ : 1e-3;
  neighbours_.set_skin(config_.skin);
  critical_dt_ = scene_critical_dt(config_, particles_, walls_.size());
  if (config_.damping != DampingModel::viscous) {
    config_.particle_contact.viscous_ratio = 0.0;
    config_.wall_contact.viscous_ratio = 0.0;
  }
  wall_loads_.resize(walls_.size());
}

void Simulation::initialise() {
  // Start in cell order (as after every re-sort), not in the order the scene listed the balls.
  if (config_.resort_every_steps > 0) particles_.permute(neighbours_.cell_order(particles_));
  neighbours_.build(particles_);
  after_list_build(INFINITY, true);
  kick_drift_and_measure<false>();
  compute_forces_and_finish(false);
  ledger_.spring = pair_spring_energy_ + wall_spring_energy_;
  ledger_.initial_mechanical = ledger_.mechanical();
  ledger_.update_scale();
  previous_wall_power_.clear();
  for (const WallLoad& l : wall_loads_) previous_wall_power_.push_back(l.power);
  initialised_ = true;
}

void Simulation::run(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step();
}

void Simulation::step() {
  if (!initialised_) initialise();
  const double dt = config_.dt;
  double t0 = omp_get_wtime();
  auto lap = [&](double& phase) {
    const double t1 = omp_get_wtime();
    phase += t1 - t0;
    t0 = t1;
  };
  if (const auto excess = travel_guard_.before_step(particles_, walls_, dt, config_.guards.max_overlap_fraction, min_radius_))
    trip(excess->what, excess->suggested_dt);
  kick_drift_and_measure<true>();
  for (Wall& w : walls_) w.motion.advance(dt);
  lap(phase_times_.integration);
  maintain_neighbours();
  lap(phase_times_.neighbours);
  compute_forces_and_finish(true);
  // The pair contacts until the last region is done (the finish of blocks alongside them included).
  phase_times_.wall_contacts += walls_done_at_ - t0;
  phase_times_.pair_contacts += pairs_done_at_ - walls_done_at_;
  t0 = pairs_done_at_;

  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const double work = 0.5 * dt * (previous_wall_power_[k] + wall_loads_[k].power);
    wall_loads_[k].work += work;
    ledger_.wall_work += work;
    previous_wall_power_[k] = wall_loads_[k].power;
  }
  ledger_.spring = pair_spring_energy_ + wall_spring_energy_;
  ledger_.slip += step_slip_;
  ledger_.damping += step_damping_;
  ledger_.update_scale();
  ++step_;
  time_ += dt;
  lap(phase_times_.integration);
  if (observer_) observer_->end_step(dt);
  lap(phase_times_.measurements);
  check_guards();
  if (controller_) controller_->update(walls_, wall_loads_, dt);
}

template <bool Move>
void Simulation::kick_drift_and_measure() {
  const std::size_t n = particles_.size();
  const std::size_t blocks = block_count();
  const bool built = neighbours_.reference_position.size() == n;
  position_sums_.assign(blocks, PositionSums{});
  // The step's forces are summed from zero: wall contacts (of the balls with candidates only), pairs, gather.
  const bool viscous = config_.wall_contact.viscous_ratio > 0.0 || config_.particle_contact.viscous_ratio > 0.0;
  if (viscous) {
    dashpot_force_.resize(n);
    dashpot_torque_.resize(n);
  }
  // Thread t drifts the blocks of its share, whose wall contacts it takes and which it finishes
  // (compute_forces_and_finish): their lines stay in its core's caches.
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    const std::size_t last = share_first_block(t + 1, team);
    for (std::size_t b = share_first_block(t, team); b < last; ++b) {
      const std::size_t begin = block_start_[b], end = block_start_[b + 1];
      if (built) drift_balls<Move, true>(begin, end, position_sums_[b]);
      else drift_balls<Move, false>(begin, end, position_sums_[b]);
      if (viscous) {
        std::fill(dashpot_force_.begin() + begin, dashpot_force_.begin() + end, Vec3::Zero());
        std::fill(dashpot_torque_.begin() + begin, dashpot_torque_.begin() + end, Vec3::Zero());
      }
    }
  }
  // Summed here, in block order: a list build before the forces may cut the particles into other blocks.
  largest_move2_ = built ? 0.0 : INFINITY;
  drift_potential_ = 0.0;
  double probe = 0.0;
  for (const PositionSums& s : position_sums_) {
    largest_move2_ = std::max(largest_move2_, s.moved2);
    drift_potential_ += s.potential;
    probe += s.probe;
  }
  positions_finite_ = std::isfinite(probe);
}

template <bool Move, bool Built>
void Simulation::drift_balls(std::size_t begin, std::size_t end, PositionSums& sums) {
  const double dt = config_.dt;
  const double half_dt = 0.5 * dt;
  const double g[3] = {config_.gravity.x(), config_.gravity.y(), config_.gravity.z()};
  const auto [position, velocity, omega, force, torque, mass, inv_mass, inv_inertia] = plain_balls(particles_);
  const double* const reference = Built ? neighbours_.reference_position.front().data() : nullptr;
  double potential = 0, probe = 0, moved2 = 0;
  std::size_t first = begin;  // of the balls the plain loop below takes
#if defined(__AVX512F__)
  // Eight balls at a time on their components as they lie (flat_components.hpp): the same per-ball
  // arithmetic as the loop below; the sums are taken lane-wise and so round differently.
  {
    const flat::Triple gravity = flat::repeat(g);
    __m512d height8 = _mm512_setzero_pd(), probe8 = _mm512_setzero_pd(), moved8 = _mm512_setzero_pd();
    for (; first + 8 <= end; first += 8) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      flat::Triple x = flat::load(position + c0);
      if constexpr (Move) {
        const flat::Triple half_dt_inv_mass = flat::spread(_mm512_mul_pd(_mm512_set1_pd(half_dt), _mm512_loadu_pd(inv_mass + i)));
        const flat::Triple half_dt_inv_inertia = flat::spread(_mm512_mul_pd(_mm512_set1_pd(half_dt), _mm512_loadu_pd(inv_inertia + i)));
        const flat::Triple f = flat::load(force + c0), t = flat::load(torque + c0);
        flat::Triple v = flat::load(velocity + c0), w = flat::load(omega + c0);
        for (int p = 0; p < 3; ++p) {
          v.part[p] = _mm512_fmadd_pd(half_dt_inv_mass.part[p], f.part[p], v.part[p]);
          w.part[p] = _mm512_fmadd_pd(half_dt_inv_inertia.part[p], t.part[p], w.part[p]);
          x.part[p] = _mm512_fmadd_pd(_mm512_set1_pd(dt), v.part[p], x.part[p]);
        }
        flat::store(velocity + c0, v);
        flat::store(omega + c0, w);
        flat::store(position + c0, x);
      }
      const flat::Triple zero{{_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()}};
      flat::store(force + c0, zero);
      flat::store(torque + c0, zero);
      const flat::Triple m = flat::spread(_mm512_loadu_pd(mass + i));
      for (int p = 0; p < 3; ++p) {
        height8 = _mm512_fmadd_pd(_mm512_mul_pd(m.part[p], gravity.part[p]), x.part[p], height8);
        probe8 = _mm512_add_pd(probe8, x.part[p]);
      }
      if constexpr (Built) {
        const flat::Triple ref = flat::load(reference + c0);
        flat::Triple d;
        for (int p = 0; p < 3; ++p) d.part[p] = _mm512_sub_pd(x.part[p], ref.part[p]);
        const flat::Triple dc = flat::by_component(d);
        const __m512d d2 = _mm512_fmadd_pd(dc.part[2], dc.part[2],
                                           _mm512_fmadd_pd(dc.part[1], dc.part[1], _mm512_mul_pd(dc.part[0], dc.part[0])));
        moved8 = _mm512_maskz_max_pd(0xff, d2, moved8);  // as std::max: a NaN d2 is passed over
      }
    }
    potential = -flat::sum(height8);
    probe = flat::sum(probe8);
    moved2 = flat::largest(moved8);
  }
#elif defined(__AVX2__) && !defined(__AVX512F__)
  // Four balls at a time on their components as they lie (four_lanes.hpp), as above.
  {
    const four::Flat gravity = four::repeat(g);
    __m256d height4 = _mm256_setzero_pd(), probe4 = _mm256_setzero_pd(), moved4 = _mm256_setzero_pd();
    for (; first + 4 <= end; first += 4) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      four::Flat x = four::load(position + c0);
      if constexpr (Move) {
        const four::Flat half_dt_inv_mass = four::spread(_mm256_mul_pd(_mm256_set1_pd(half_dt), _mm256_loadu_pd(inv_mass + i)));
        const four::Flat half_dt_inv_inertia = four::spread(_mm256_mul_pd(_mm256_set1_pd(half_dt), _mm256_loadu_pd(inv_inertia + i)));
        const four::Flat f = four::load(force + c0), t = four::load(torque + c0);
        four::Flat v = four::load(velocity + c0), w = four::load(omega + c0);
        for (int p = 0; p < 3; ++p) {
          v.part[p] = _mm256_fmadd_pd(half_dt_inv_mass.part[p], f.part[p], v.part[p]);
          w.part[p] = _mm256_fmadd_pd(half_dt_inv_inertia.part[p], t.part[p], w.part[p]);
          x.part[p] = _mm256_fmadd_pd(_mm256_set1_pd(dt), v.part[p], x.part[p]);
        }
        four::store(velocity + c0, v);
        four::store(omega + c0, w);
        four::store(position + c0, x);
      }
      const four::Flat zero{{_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd()}};
      four::store(force + c0, zero);
      four::store(torque + c0, zero);
      const four::Flat m = four::spread(_mm256_loadu_pd(mass + i));
      for (int p = 0; p < 3; ++p) {
        height4 = _mm256_fmadd_pd(_mm256_mul_pd(m.part[p], gravity.part[p]), x.part[p], height4);
        probe4 = _mm256_add_pd(probe4, x.part[p]);
      }
      if constexpr (Built) {
        const four::Flat ref = four::load(reference + c0);
        four::Flat d;
        for (int p = 0; p < 3; ++p) d.part[p] = _mm256_sub_pd(x.part[p], ref.part[p]);
        const four::Xyz dc = four::by_component(d);
        const __m256d d2 = _mm256_fmadd_pd(dc.z, dc.z, _mm256_fmadd_pd(dc.y, dc.y, _mm256_mul_pd(dc.x, dc.x)));
        // As std::max(moved, d2): a NaN d2 is passed over (the comparison is false).
        moved4 = _mm256_blendv_pd(moved4, d2, _mm256_cmp_pd(d2, moved4, _CMP_GT_OQ));
      }
    }
    potential = -four::sum(height4);
    probe = four::sum(probe4);
    moved2 = four::largest(moved4);
  }
#endif
#pragma omp simd reduction(+ : potential, probe) reduction(max : moved2)
  for (std::size_t i = first; i < end; ++i) {
    double x[3], height = 0, sum = 0, d2 = 0;
    for (int c = 0; c < 3; ++c) {
      x[c] = position[3 * i + c];
      if constexpr (Move) {
        const double v = velocity[3 * i + c] + half_dt * inv_mass[i] * force[3 * i + c];
        omega[3 * i + c] += half_dt * inv_inertia[i] * torque[3 * i + c];
        velocity[3 * i + c] = v;
        x[c] += dt * v;
        position[3 * i + c] = x[c];
      }
      force[3 * i + c] = 0.0;
      torque[3 * i + c] = 0.0;
      height += g[c] * x[c];
      sum += x[c];
      if constexpr (Built) d2 += (x[c] - reference[3 * i + c]) * (x[c] - reference[3 * i + c]);
    }
    potential -= mass[i] * height;
    probe += sum;
    moved2 = std::max(moved2, d2);
  }
  sums = {potential, probe, moved2};
}

void Simulation::maintain_neighbours() {
  double wall_moved = 0.0;
  for (std::size_t k = 0; k < walls_.size(); ++k)
    wall_moved = std::max(wall_moved, RigidMotion::displacement_bound(wall_pose_at_build_[k], walls_[k].motion,
                                                                      walls_[k].spin_radius()));
  const bool resort = config_.resort_every_steps > 0 && step_ > 0 && step_ % config_.resort_every_steps == 0;
  if (!neighbours_.moved_too_far(largest_move2_, wall_moved) && !resort) return;
  double ball_moved = std::sqrt(largest_move2_);
  if (resort) {
    particles_.permute(neighbours_.cell_order(particles_));
    ball_moved = INFINITY;  // the clearances belong to the old storage order
  }
  neighbours_.build(particles_);
  after_list_build(ball_moved, resort);
}

void Simulation::after_list_build(double ball_moved, bool split) {
  update_wall_candidates(ball_moved);
  if (split) split_work();
  list_wall_balls();
  index_cross_region_records();
  wall_pose_at_build_.clear();
  for (const Wall& w : walls_) wall_pose_at_build_.push_back(w.motion);
}

void Simulation::index_cross_region_records() {
  const auto& nl = neighbours_;
  const std::size_t n = particles_.size();
  LargeArray<std::uint32_t>& offset = cross_record_offset_;
  offset.assign(n + 1, 0);
  // Per region: one past its farthest partner in a later region (0: none), as a storage slot.
  std::array<std::size_t, kPairRegions> reach{};
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < kPairRegions; ++r) {
    const std::size_t region_end = region_start_[r + 1];
    for (std::size_t i = region_start_[r]; i < region_end; ++i)
      for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e)
        if (const std::uint32_t j = nl.partner[e]; j >= region_end) {
#pragma omp atomic
          ++offset[j + 1];
          reach[r] = std::max<std::size_t>(reach[r], j + 1);
        }
  }
  for (std::size_t j = 0; j < n; ++j) offset[j + 1] += offset[j];
  cross_balls_.clear();
  for (std::size_t j = 0; j < n; ++j)
    if (offset[j] != offset[j + 1]) cross_balls_.push_back(static_cast<std::uint32_t>(j));
  // Per block: its balls with records (the gather visits only those), and the regions that write to
  // its balls (the region it lies in, and every earlier region with a partner at or past the
  // block's start).
  const std::size_t blocks = block_count();
  cross_ball_start_.assign(blocks + 1, 0);
  block_regions_.assign(blocks, RegionSpan{});
  std::size_t c = 0;
  std::uint32_t region = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t begin = block_start_[b], end = block_start_[b + 1];
    while (c < cross_balls_.size() && cross_balls_[c] < end) ++c;
    cross_ball_start_[b + 1] = static_cast<std::uint32_t>(c);
    while (region_first_block_[region + 1] <= b) ++region;
    RegionSpan& span = block_regions_[b];
    span.first = span.last = region;
    for (std::uint32_t r = 0; r < region; ++r)
      if (reach[r] > begin) {
        span.first = r;
        break;
      }
  }
  // A partner's reverse list runs in increasing row order, so the rows of earlier regions come
  // first: the k-th slot of j's reverse list is j's k-th record.
  resize_touched(entry_record_, nl.pair_count());
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < kPairRegions; ++r) {
    const std::size_t region_end = region_start_[r + 1];
    for (std::size_t i = region_start_[r]; i < region_end; ++i)
      for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
        const std::uint32_t j = nl.partner[e];
        entry_record_[e] = j >= region_end ? offset[j] + (nl.reverse_slot[e] - nl.reverse_offset[j]) : kNoRecord;
      }
  }
  resize_touched(pair_terms_, offset[n]);
  if (config_.particle_contact.viscous_ratio > 0.0) {
    resize_touched(pair_dashpot_force_, offset[n]);
    resize_touched(pair_dashpot_torque_, offset[n]);
  }
}

void Simulation::freeze_wall_poses() {
  poses_.clear();
  for (const Wall& w : walls_) poses_.push_back(w.motion.frozen());
}

void Simulation::update_wall_candidates(double ball_moved) {
  const std::size_t n = particles_.size();
  const std::size_t nw = walls_.size();
  wall_candidates_.assign(n, 0u);
  // Until the next build no ball moves more than skin/2 - W and no wall surface more than W (W: the
  // walls' largest displacement since this build, NeighbourList::needs_rebuild), so a ball's distance
  // to a wall changes by less than skin/2: a wall further than radius + skin/2 cannot touch it.
  const double reach = 0.5 * neighbours_.skin();
  freeze_wall_poses();
  // How far each wall's surface moved since the previous build (m); signed distances change by at
  // most the ball's plus the surface's displacement.
  std::array<double, kMaxWalls> wall_moved;
  wall_moved.fill(INFINITY);
  const bool bounds = std::isfinite(ball_moved) && wall_pose_at_build_.size() == nw && wall_clearance_.size() == n * nw;
  if (bounds)
    for (std::size_t w = 0; w < nw; ++w)
      wall_moved[w] = RigidMotion::displacement_bound(wall_pose_at_build_[w], walls_[w].motion, walls_[w].spin_radius());
  else
    wall_clearance_.assign(n * nw, -INFINITY);
  const double far = reach * (1.0 + 1e-6);  // a clearance above this is certainly no candidate
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t mask = 0;
    for (std::size_t w = 0; w < nw; ++w) {
      float& clearance = wall_clearance_[i * nw + w];
      const double bound = static_cast<double>(clearance) - ball_moved - wall_moved[w];
      double gap = bound;
      if (!(bound > far)) {
        const double distance = walls_[w].signed_distance(poses_[w], particles_.position[i]);
        if (distance < particles_.radius[i] + reach) mask |= 1u << w;
        gap = distance - particles_.radius[i];
      }
      clearance = std::nextafter(static_cast<float>(gap), -INFINITY);
    }
    wall_candidates_[i] = mask;
    // No wall within reach until the next rebuild: its contacts (if any) ended.
    if (mask == 0)
      for (WallHistorySlot& slot : particles_.wall_history[i]) slot = WallHistorySlot{};
  }
}

std::size_t Simulation::share_first_block(int s, int team) const noexcept {
  return region_first_block_[AffineQueue::share_begin(kPairRegions, s, team)];
}

void Simulation::split_work() {
  const std::size_t n = particles_.size();
  const NeighbourList& nl = neighbours_;
  balanced_borders(n, kPairRegions, kAlign, [&](std::size_t i) {
    return kParticleCost + kEntryCost * (nl.row_offset[i + 1] - nl.row_offset[i]) +
           kWallCost * static_cast<std::uint64_t>(std::popcount(wall_candidates_[i]));
  }, region_start_);
  cut_blocks();
}

void Simulation::cut_blocks() {
  // At most one block per kBlock particles and one more per region: reserved, so that a re-sort with
  // more blocks than before allocates nothing in the step loop.
  const std::size_t most = particles_.size() / kBlock + kPairRegions + 1;
  for (auto* v : {&block_start_, &wall_ball_start_, &cross_ball_start_}) v->reserve(most);
  for (auto* v : {&wall_sums_, &finish_sums_}) v->reserve(most);
  position_sums_.reserve(most);
  block_regions_.reserve(most);
  block_loads_.reserve(most * walls_.size());
  block_start_.assign(1, 0);
  region_first_block_.assign(kPairRegions + 1, 0);
  for (std::size_t r = 0; r < kPairRegions; ++r) {
    even_pieces(region_start_[r], region_start_[r + 1], kBlock, kAlign, block_start_);
    region_first_block_[r + 1] = static_cast<std::uint32_t>(block_start_.size() - 1);
  }
}

void Simulation::list_wall_balls() {
  const std::size_t blocks = block_count();
  wall_balls_.clear();
  wall_ball_start_.assign(blocks + 1, 0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t i = block_start_[b]; i < block_start_[b + 1]; ++i)
      if (wall_candidates_[i]) wall_balls_.push_back(static_cast<std::uint32_t>(i));
    wall_ball_start_[b + 1] = static_cast<std::uint32_t>(wall_balls_.size());
  }
}

void Simulation::compute_forces_and_finish(bool kick) {
  const std::size_t blocks = block_count();
  const int threads = omp_get_max_threads();
  // Scratch reused from step to step: no allocation in the step loop once sizes are reached.
  prepare_wall_contacts();
  pair_sums_.assign(kPairRegions, BlockSums{});
  finish_sums_.assign(blocks, BlockSums{});
  if (pair_batches_.size() < static_cast<std::size_t>(threads)) pair_batches_.resize(threads);
  wall_done_.resize(blocks);
  region_done_.resize(kPairRegions);
  const std::uint64_t round = ++force_round_;
  const Damping model = damping_model();
  // Thread t owns the pair regions of its share and their blocks (share_first_block): it takes the
  // wall contacts of its blocks (the drift's), then the pair regions of its share from the back
  // (those over its freshest blocks first) and the others' from their back (the next their owner
  // would take), then the finish of its blocks. A region waits for the wall contacts of its blocks, a
  // block's finish for the regions that write to its balls (block_regions_). So a thread through with
  // one phase goes on with the next without a barrier, and one whose core runs slower in this step
  // (another tenant on a shared host) takes fewer regions. The regions are of equal cost
  // (split_work), so the shares end together; a block finished by another thread would cost both
  // threads more in moved cache lines, then and at the next drift, than it saves. No result depends
  // on the thread (docs/performance.md, "2026-12-22, second and third stops").
  pair_queue_.reset(kPairRegions, threads);
  std::atomic<std::size_t> wall_blocks_left{blocks}, regions_left{kPairRegions};
  walls_done_at_ = pairs_done_at_ = omp_get_wtime();
  auto finish = [&](std::size_t b) {
    region_done_.wait_all_done(block_regions_[b].first, block_regions_[b].last, round);
    if (model == Damping::local) finish_block<Damping::local>(b, kick);
    else if (model == Damping::viscous) finish_block<Damping::viscous>(b, kick);
    else finish_block<Damping::none>(b, kick);
  };
#pragma omp parallel
  {
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    const std::size_t own_first = share_first_block(t, team), own_end = share_first_block(t + 1, team);
    for (std::size_t b = own_first; b < own_end; ++b) {
      wall_contacts_of_block(b);
      wall_done_.mark_done(b, round);
      if (wall_blocks_left.fetch_sub(1, std::memory_order_relaxed) == 1) walls_done_at_ = omp_get_wtime();
    }
    // Each wait below ends: every wall block and region is in a running thread's hands.
    for (std::int64_t r; (r = pair_queue_.next(t, AffineQueue::End::back, AffineQueue::End::back)) >= 0;) {
      const std::size_t first = region_first_block_[r], end = region_first_block_[r + 1];
      if (first < end) wall_done_.wait_all_done(first, end - 1, round);
      pair_contacts_of_region(static_cast<std::size_t>(r));
      region_done_.mark_done(static_cast<std::size_t>(r), round);
      if (regions_left.fetch_sub(1, std::memory_order_relaxed) == 1) pairs_done_at_ = omp_get_wtime();
    }
    // Blocks whose regions are not done yet (a region another thread took) wait, up to
    // kDeferredBlocks of them in the order taken, while the thread finishes the next ones.
    std::array<std::size_t, kDeferredBlocks> deferred;
    std::size_t first_deferred = 0, deferred_count = 0;
    for (std::size_t b = own_first; b < own_end; ++b) {
      if (region_done_.all_done(block_regions_[b].first, block_regions_[b].last, round)) {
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
  reduce_wall_contacts();
  reduce_pair_contacts();
  reduce_finish();
}

void Simulation::prepare_wall_contacts() {
  const std::size_t blocks = block_count();
  wall_sums_.assign(blocks, BlockSums{});
  block_loads_.assign(blocks * walls_.size(), WallLoad{});
  // Lanes: the wall blocks', then the pair regions' (both may report at once).
  if (initialised_ && observer_) observer_->begin_step(static_cast<int>(blocks + kPairRegions));
  freeze_wall_poses();
  if (wall_batches_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    wall_batches_.resize(omp_get_max_threads());
}

void Simulation::wall_contacts_of_block(std::size_t b) {
  auto& p = particles_;
  const std::size_t nw = walls_.size();
  const double dt = initialised_ ? config_.dt : 0.0;
  const LinearContactLaw& law = config_.wall_contact;
  const bool viscous = !dashpot_force_.empty();
  const bool viscous_law = law.viscous_ratio > 0.0;
  ContactObserver* const observer = initialised_ ? observer_ : nullptr;
  const int lane = static_cast<int>(b);
  BlockSums s;
  WallLoad* block_loads = block_loads_.data() + b * nw;
  WallBatch& batch = wall_batches_[omp_get_thread_num()];
  // Books the batch's contacts in the order they were found: onto the balls (whose force the kick
  // left at zero), the walls' loads and the block's sums.
  auto book = [&] {
    if (viscous_law) batch.evaluate<true>(law, dt);
    else batch.evaluate<false>(law, dt);
    for (int k = 0; k < batch.count; ++k) {
      const std::uint32_t i = batch.ball[k];
      const int w = batch.wall[k];
      if (batch.slot[k] >= 0) p.wall_history[i][batch.slot[k]].shear = Vec3(batch.sx[k], batch.sy[k], batch.sz[k]);
      const Vec3 force(batch.fx[k], batch.fy[k], batch.fz[k]);
      const Vec3 nrm(batch.nx[k], batch.ny[k], batch.nz[k]);
      const Vec3 point(batch.px[k], batch.py[k], batch.pz[k]);
      const Vec3 wall_velocity(batch.wvx[k], batch.wvy[k], batch.wvz[k]);
      const double arm = batch.arm[k], fraction = batch.overlap[k] / p.radius[i];
      p.force[i] += force;
      p.torque[i] += (-arm * nrm).cross(force);
      WallLoad& load = block_loads[w];
      load.force -= force;
      load.torque += (point - poses_[w].offset).cross(-force);
      load.normal_force += batch.normal_force[k];
      load.power += force.dot(wall_velocity);
      ++load.contacts;
      s.spring += batch.stored[k];
      s.slip += batch.slip[k];
      if (viscous) {
        const Vec3 fd = viscous_law ? Vec3(batch.dfx[k], batch.dfy[k], batch.dfz[k]) : Vec3(Vec3::Zero());
        dashpot_force_[i] += fd;
        dashpot_torque_[i] += (-arm * nrm).cross(fd);
        s.wall_dashpot_power += fd.dot(wall_velocity);
      }
      if (fraction > s.overlap) {
        s.overlap = fraction;
        s.overlap_a = p.id[i];
        s.overlap_b = UINT32_MAX;
        s.overlap_wall = w;
      }
      if (observer)
        observer->on_wall(lane, {i, w, batch.feature[k], point, nrm, batch.normal_force[k], batch.slip[k]});
    }
    batch.count = 0;
  };
  // Only balls with wall candidates: the others keep the zero force that the kick left them.
  // A few balls ahead, their wall histories (three cache lines each) and motion are requested:
  // the balls near walls lie scattered through the storage order.
  constexpr std::uint32_t kAhead = 8;
  for (std::uint32_t c = wall_ball_start_[b]; c < wall_ball_start_[b + 1]; ++c) {
    if (c + kAhead < wall_ball_start_[b + 1]) {
      const std::uint32_t next = wall_balls_[c + kAhead];
      const char* const slots = reinterpret_cast<const char*>(p.wall_history[next].data());
      for (std::size_t line = 0; line < sizeof(WallHistory); line += 64) __builtin_prefetch(slots + line);
      __builtin_prefetch(p.position[next].data());
      __builtin_prefetch(p.velocity[next].data());
      __builtin_prefetch(p.omega[next].data());
    }
    const std::uint32_t i = wall_balls_[c];
    std::uint32_t mask = wall_candidates_[i];
    WallHistory& history = p.wall_history[i];
    unsigned touched = 0;
    const double r = p.radius[i];
    while (mask) {
      const int w = std::countr_zero(mask);
      mask &= mask - 1;
      const FrozenPose& pose = poses_[w];
      walls_[w].query(pose, p.position[i], r, [&](const SurfacePoint& sp) {
        const double overlap = r - sp.distance;
        const std::int32_t key = w * 8 + sp.feature;
        int slot = -1, free_slot = -1;
        for (int k = 0; k < kWallSlots; ++k) {
          if (history[k].key == key) slot = k;
          else if (history[k].key < 0 && free_slot < 0 && !(touched & (1u << k))) free_slot = k;
        }
        if (slot < 0 && free_slot >= 0) {
          slot = free_slot;
          history[slot].key = key;
          history[slot].shear.setZero();
        }
        // Every wall gives at most one point per face (Worm::query, ThreadSolid::query), so no
        // slot serves two contacts of a step, and a contact may wait in the batch for its booking.
        if (slot >= 0) touched |= 1u << slot;
        const Vec3& nrm = sp.normal;
        const double arm = r - 0.5 * overlap;
        const Vec3 wall_velocity = pose.velocity_at(sp.point);
        const Vec3 vrel = p.velocity[i] - arm * p.omega[i].cross(nrm) - wall_velocity;
        batch.append(i, w, slot, sp.feature, nrm, overlap, vrel, p.mass[i],
                     slot >= 0 ? history[slot].shear : Vec3(Vec3::Zero()), arm, sp.point, wall_velocity);
        if (batch.count == WallBatch::kSize) book();
      });
    }
    // A ball without candidates had its histories cleared when its mask emptied.
    for (int k = 0; k < kWallSlots; ++k)
      if (!(touched & (1u << k)) && history[k].key >= 0) {
        history[k].key = -1;
        history[k].shear.setZero();
      }
  }
  book();
  wall_sums_[b] = s;
}

void Simulation::reduce_wall_contacts() {
  const std::size_t blocks = block_count();
  const std::size_t nw = walls_.size();
  const std::vector<BlockSums>& sums = wall_sums_;
  const std::vector<WallLoad>& loads = block_loads_;
  for (WallLoad& l : wall_loads_) {
    const double work = l.work;
    l = WallLoad{};
    l.work = work;
  }
  wall_spring_energy_ = 0.0;
  step_slip_ = 0.0;
  step_damping_ = 0.0;
  wall_dashpot_power_ = 0.0;
  max_overlap_ = OverlapRecord{};
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t w = 0; w < nw; ++w) {
      const WallLoad& src = loads[b * nw + w];
      WallLoad& dst = wall_loads_[w];
      dst.force += src.force;
      dst.torque += src.torque;
      dst.normal_force += src.normal_force;
      dst.power += src.power;
      dst.contacts += src.contacts;
    }
    wall_spring_energy_ += sums[b].spring;
    step_slip_ += sums[b].slip;
    wall_dashpot_power_ += sums[b].wall_dashpot_power;
    if (sums[b].overlap > max_overlap_.fraction)
      max_overlap_ = {sums[b].overlap, sums[b].overlap_a, sums[b].overlap_b, sums[b].overlap_wall};
  }
}

void Simulation::pair_contacts_of_region(std::size_t r) {
  const bool observed = initialised_ && observer_ != nullptr;
  PairBatch& batch = pair_batches_[omp_get_thread_num()];
  BlockSums& s = pair_sums_[r];
  if (config_.particle_contact.viscous_ratio > 0.0) {
    if (observed) compute_pair_region<true, true>(r, batch, s);
    else compute_pair_region<true, false>(r, batch, s);
  } else {
    if (observed) compute_pair_region<false, true>(r, batch, s);
    else compute_pair_region<false, false>(r, batch, s);
  }
}

void Simulation::reduce_pair_contacts() {
  const std::vector<BlockSums>& sums = pair_sums_;
  pair_spring_energy_ = 0.0;
  for (std::size_t b = 0; b < kPairRegions; ++b) {
    pair_spring_energy_ += sums[b].spring;
    step_slip_ += sums[b].slip;
    if (sums[b].overlap > max_overlap_.fraction)
      max_overlap_ = {sums[b].overlap, sums[b].overlap_a, sums[b].overlap_b, -1};
  }
}

Simulation::PairArrays Simulation::pair_arrays() noexcept {
  auto& p = particles_;
  auto& nl = neighbours_;
  return {p.position.data(), p.velocity.data(), p.omega.data(), p.radius.data(), p.mass.data(), p.id.data(),
          p.force.data(),    p.torque.data(),   nl.row.data(),   nl.partner.data(), nl.shear.data(),
          nl.touching.data(), entry_record_.data(), pair_terms_.data(), dashpot_force_.data(),
          dashpot_torque_.data(), pair_dashpot_force_.data(), pair_dashpot_torque_.data()};
}

template <bool Viscous>
std::uint32_t Simulation::take_touching(std::uint32_t first, std::uint32_t end, [[maybe_unused]] bool small, PairBatch& batch) {
  const auto [x, v, w, radius, mass, id, force, torque, row, partner, shear, touching, record_of, terms,
              dashpot_force, dashpot_torque, record_dashpot_force, record_dashpot_torque] = pair_arrays();
  // A pair found apart that touched before has its history and record cleared.
  auto end_contact = [&](std::uint32_t e) {
    touching[e] = 0;
    shear[e].setZero();
    if (const std::uint32_t record = record_of[e]; record != kNoRecord) {
      terms[record] = PairTerm{};
      if constexpr (Viscous) {
        record_dashpot_force[record].setZero();
        record_dashpot_torque[record].setZero();
      }
    }
  };
  std::uint32_t e = first;
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
  // Eight entries at a time (the last group masked): the row balls from a window where they lie
  // close together (NearBalls), the other balls' positions by xyz_of and radii by gathers, the
  // squared distance rounded as the scalar loop below rounds it ((dx^2 + dy^2) + dz^2, the last term
  // fused), a compress of the touching ones into the batch (eight lanes stored, the ones past the
  // count overwritten later).
  if (small) {
    const double* const xs = x->data();  // the caller has entries, so balls
    for (; e < end && batch.count <= PairBatch::kSize - 8; e += 8) {
      const __mmask8 lanes = end - e >= 8 ? 0xff : static_cast<__mmask8>((1u << (end - e)) - 1u);
      const __m256i ek = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(e)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
      const __m256i ik = _mm256_maskz_loadu_epi32(lanes, row + e), jk = _mm256_maskz_loadu_epi32(lanes, partner + e);
      auto at = [lanes](const double* base, __m256i index) { return gather8(base, index, lanes); };
      NearBalls near;
      const bool rows_near = lanes == 0xff && NearBalls::of(ik, particles_.size(), near);
      constexpr int kNearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;  // explicit rounding: never fused
      const flat::Triple xi = rows_near ? near.xyz(xs) : xyz_of(xs, ik), xj = xyz_of(xs, jk);  // masked lanes: ball 0
      const __m512d dx = _mm512_sub_pd(xi.part[0], xj.part[0]);
      const __m512d dy = _mm512_sub_pd(xi.part[1], xj.part[1]);
      const __m512d dz = _mm512_sub_pd(xi.part[2], xj.part[2]);
      const __m512d dxy = _mm512_maskz_add_round_pd(0xff, _mm512_maskz_mul_round_pd(0xff, dx, dx, kNearest),
                                                     _mm512_maskz_mul_round_pd(0xff, dy, dy, kNearest), kNearest);
      const __m512d d2 = _mm512_fmadd_pd(dz, dz, dxy);
      const __m512d ri = rows_near ? near.value(radius) : at(radius, ik), rj = at(radius, jk);
      const __m512d reach = _mm512_add_pd(ri, rj);
      const __mmask8 touches = _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
      const int k = batch.count;
      auto keep32 = [touches, k](std::array<std::uint32_t, PairBatch::kSize>& lane, __m256i value) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(lane.data() + k), _mm256_maskz_compress_epi32(touches, value));
      };
      auto keep64 = [touches, k](PairBatch::Lanes& lane, __m512d value) {
        _mm512_storeu_pd(lane.data() + k, _mm512_maskz_compress_pd(touches, value));
      };
      keep32(batch.entry, ek);
      keep32(batch.row, ik);
      keep32(batch.partner, jk);
      keep64(batch.dx, dx);
      keep64(batch.dy, dy);
      keep64(batch.dz, dz);
      keep64(batch.ri, ri);
      keep64(batch.rj, rj);
      batch.count += std::popcount(static_cast<unsigned>(touches));
      const __m128i was = _mm_maskz_loadu_epi8(lanes, touching + e);
      for (unsigned ended = _mm_cmpneq_epi8_mask(was, _mm_setzero_si128()) & ~touches & lanes; ended; ended &= ended - 1)
        end_contact(e + static_cast<std::uint32_t>(std::countr_zero(ended)));
    }
    return std::min(e, end);
  }
#elif defined(__AVX2__) && !defined(__AVX512F__)
  // Four entries at a time (the last group's missing lanes read ball 0 and are masked off): the
  // balls' positions by four_lanes.hpp's xyz_of, the squared distance rounded as the plain loop below
  // rounds it ((dx^2 + dy^2) + dz^2, the last term fused), the touching ones compressed into the
  // batch (four lanes stored, the ones past the count overwritten later). The partners' position
  // and radius lines are requested 64 entries ahead (the 2 mm press's pair contacts, alternating
  // runs with and without: docs/performance.md).
  if (small) {
    constexpr std::uint32_t kPrefetchAhead = 64;
    const double* const xs = x->data();  // the caller has entries, so balls
    int count = batch.count;  // a local: the lane stores (std::uint32_t) may alias the member (int)
    for (; e < end && count <= PairBatch::kSize - 4; e += 4) {
      const std::uint32_t lanes = std::min<std::uint32_t>(4, end - e);
      const __m128i lane_mask = _mm_cmpgt_epi32(_mm_set1_epi32(static_cast<int>(lanes)), _mm_setr_epi32(0, 1, 2, 3));
      const __m128i ek = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(e)), _mm_setr_epi32(0, 1, 2, 3));
      auto indices = [&](const std::uint32_t* from) {  // masked lanes: ball 0
        return _mm_maskload_epi32(reinterpret_cast<const int*>(from + e), lane_mask);
      };
      const __m128i i4 = indices(row), j4 = indices(partner);
      if (e + kPrefetchAhead + 4 <= end)  // the partners' lines, ahead of their loads
        for (std::uint32_t a = 0; a < 4; ++a) {
          const std::uint32_t j = partner[e + kPrefetchAhead + a];
          __builtin_prefetch(xs + 3 * std::size_t{j});
          __builtin_prefetch(radius + j);
        }
      alignas(16) std::uint32_t ik[4], jk[4];  // whole-vector stores, so the lane loads below forward
      _mm_store_si128(reinterpret_cast<__m128i*>(ik), i4);
      _mm_store_si128(reinterpret_cast<__m128i*>(jk), j4);
      const four::Xyz xi = four::xyz_of(xs, ik), xj = four::xyz_of(xs, jk);
      const __m256d dx = _mm256_sub_pd(xi.x, xj.x), dy = _mm256_sub_pd(xi.y, xj.y), dz = _mm256_sub_pd(xi.z, xj.z);
      const __m256d d2 = four::squared_norm(dx, dy, dz);
      const __m256d ri = four::value_of(radius, ik), rj = four::value_of(radius, jk);
      const __m256d reach = _mm256_add_pd(ri, rj);
      const unsigned touches = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ))) &
                               ((1u << lanes) - 1u);
      if (touches != 0) {  // none touch: most groups of a loose packing (the 2 mm press) store nothing
        const int k = count;
        four::compress_store(batch.entry.data() + k, touches, ek);
        four::compress_store(batch.row.data() + k, touches, i4);
        four::compress_store(batch.partner.data() + k, touches, j4);
        four::compress_store(batch.dx.data() + k, touches, dx);
        four::compress_store(batch.dy.data() + k, touches, dy);
        four::compress_store(batch.dz.data() + k, touches, dz);
        four::compress_store(batch.ri.data() + k, touches, ri);
        four::compress_store(batch.rj.data() + k, touches, rj);
        count += std::popcount(touches);
      }
      unsigned was = 0;  // bit per lane: the entry touched in the previous step
      if (lanes == 4) {
        std::uint32_t bytes;
        std::memcpy(&bytes, touching + e, sizeof bytes);
        const __m128i apart = _mm_cmpeq_epi8(_mm_cvtsi32_si128(static_cast<int>(bytes)), _mm_setzero_si128());
        was = ~static_cast<unsigned>(_mm_movemask_epi8(apart)) & 0xfu;
      } else {
        for (std::uint32_t lane = 0; lane < lanes; ++lane) was |= static_cast<unsigned>(touching[e + lane] != 0) << lane;
      }
      for (unsigned ended = was & ~touches; ended; ended &= ended - 1)
        end_contact(e + static_cast<std::uint32_t>(std::countr_zero(ended)));
    }
    batch.count = count;
    return std::min(e, end);
  }
#endif
  // One entry at a time, each written to the next lane and counted only if it touches (no branch:
  // rows of a few entries and scattered apart pairs would mispredict one).
  for (; e < end && batch.count < PairBatch::kSize; ++e) {
    const std::uint32_t i = row[e], j = partner[e];
    const double reach = radius[i] + radius[j];
    const Vec3 d = x[i] - x[j];
    const bool touches = d.squaredNorm() < reach * reach;
    const int k = batch.count;
    batch.entry[k] = e;
    batch.row[k] = i;
    batch.partner[k] = j;
    batch.dx[k] = d.x();
    batch.dy[k] = d.y();
    batch.dz[k] = d.z();
    batch.ri[k] = radius[i];
    batch.rj[k] = radius[j];
    batch.count += touches;
    if (!touches & (touching[e] != 0)) end_contact(e);
  }
  return e;
}

template <bool Viscous, bool Observed>
void Simulation::compute_pair_region(std::size_t r, PairBatch& batch, BlockSums& s) {
  const std::size_t n = particles_.size();
  const double dt = initialised_ ? config_.dt : 0.0;
  const LinearContactLaw& law = config_.particle_contact;
  const auto [x, v, w, radius, mass, id, force, torque, row, partner, shear, touching, record_of, terms,
              dashpot_force, dashpot_torque, record_dashpot_force, record_dashpot_torque] = pair_arrays();
  ContactObserver* const observer = observer_;

  // Batch after batch of the region's touching entries, in list order.
  const std::uint32_t first = neighbours_.row_offset[region_start_[r]];
  const std::size_t region_end = region_start_[r + 1];
  const std::uint32_t end = neighbours_.row_offset[region_end];
  if (first == end) return;  // no entries (and maybe no balls): nothing to clear or to book
  const bool small = n <= static_cast<std::size_t>(INT32_MAX);
  const PairBatch::Sources sources{v->data(), w->data(), mass, shear->data(), small, n};
  // The observer's lane of this region: after the wall blocks' lanes (prepare_wall_contacts).
  [[maybe_unused]] const int lane = static_cast<int>(block_count() + r);
  // The list entries stream from memory once a scene outgrows the caches: their lines are asked
  // for kPrefetchEntries entries ahead of the pair filter, which the hardware's prefetchers alone
  // do not reach in time (docs/performance.md, "2026-12-22"). Sixteen entries at a time: one line
  // of partners and of rows, six of shears, and a quarter of a line of touching flags.
  std::uint32_t fetched = first;  // the entries before it were asked for
  for (std::uint32_t e = first; e < end;) {
    batch.count = 0;
    for (const std::uint32_t ahead = std::min<std::uint32_t>(e + kPrefetchEntries, end); fetched < ahead; fetched += 16) {
      __builtin_prefetch(partner + fetched);
      __builtin_prefetch(row + fetched);
      if ((fetched & 63) < 16) __builtin_prefetch(touching + fetched, 1);  // once per 64 entries' line
      for (int line = 0; line < 6; ++line) __builtin_prefetch(shear[fetched].data() + 8 * line, 1);  // 16 entries' 384 bytes
    }
    e = take_touching<Viscous>(e, end, small, batch);
    const int lanes = batch.count;
    if (lanes == 0) continue;
    batch.complete<Viscous>(sources);
    batch.evaluate<Viscous>(law, dt);
    s.spring += batch.stored_sum;
    s.slip += batch.slip_sum;
    if (batch.largest_overlap_fraction > s.overlap) {  // the first lane with the largest overlap
      int k = 0;
      while (k + 1 < lanes && batch.overlap_fraction(k) != batch.largest_overlap_fraction) ++k;
      s.overlap = batch.largest_overlap_fraction;
      s.overlap_a = id[batch.row[k]];
      s.overlap_b = id[batch.partner[k]];
      s.overlap_wall = -1;
    }
    // Books the lanes in list order: the row's share onto its own force and torque, the partner's
    // share onto the partner when it lies in this region, else into the entry's record (summed in
    // the gather).
    for (int k = 0; k < lanes; ++k) {
      const std::uint32_t i = batch.row[k], e = batch.entry[k], j = batch.partner[k];
      shear[e] = Vec3(batch.sx[k], batch.sy[k], batch.sz[k]);
      touching[e] = 1;
      const Vec3 fk(batch.fx[k], batch.fy[k], batch.fz[k]);
      const Vec3 tj(batch.tjx[k], batch.tjy[k], batch.tjz[k]);
      // Only an entry whose partner lies past the region has a record: its index is read only
      // then, so the loop does not stream the record indices of the entries inside the region.
      const bool inside = j < region_end;
      const std::uint32_t record = inside ? kNoRecord : record_of[e];
      if (inside) {
        force[j] -= fk;
        torque[j] += tj;
      } else {
        terms[record] = {fk, tj};
      }
      force[i] += fk;
      torque[i] += Vec3(batch.tix[k], batch.tiy[k], batch.tiz[k]);
      if constexpr (Viscous) {
        const Vec3 dfk(batch.dfx[k], batch.dfy[k], batch.dfz[k]);
        const Vec3 dtj(batch.dtjx[k], batch.dtjy[k], batch.dtjz[k]);
        if (inside) {
          dashpot_force[j] -= dfk;
          dashpot_torque[j] += dtj;
        } else {
          record_dashpot_force[record] = dfk;
          record_dashpot_torque[record] = dtj;
        }
        dashpot_force[i] += dfk;
        dashpot_torque[i] += Vec3(batch.dtix[k], batch.dtiy[k], batch.dtiz[k]);
      }
      if constexpr (Observed)
        observer->on_pair(lane, {i, j, x[i] - batch.arm_i[k] * Vec3(batch.nx[k], batch.ny[k], batch.nz[k]),
                                                batch.normal_force[k], batch.slip[k]});
    }
  }
}

Simulation::Damping Simulation::damping_model() const noexcept {
  if (config_.damping == DampingModel::local && config_.local_damping > 0.0) return Damping::local;
  if (!dashpot_force_.empty()) return Damping::viscous;
  return Damping::none;
}

template <Simulation::Damping Model, bool Kick>
void Simulation::finish_balls(std::size_t begin, std::size_t end, BlockSums& sums) {
  const double dt = config_.dt;
  const double half_dt = 0.5 * dt;
  const double alpha = config_.local_damping;
  const double g[3] = {config_.gravity.x(), config_.gravity.y(), config_.gravity.z()};
  const double quarter_dt2 = 0.25 * dt * dt;
  const double g2 = config_.gravity.squaredNorm();
  const auto [position, velocity, omega, force, torque, mass, inv_mass, inv_inertia] = plain_balls(particles_);
  const std::uint32_t* const record = cross_record_offset_.data();
  const double* const dashpot_f = Model == Damping::viscous ? dashpot_force_.front().data() : nullptr;
  const double* const dashpot_t = Model == Damping::viscous ? dashpot_torque_.front().data() : nullptr;
  double kinetic_t = 0, kinetic_r = 0, damp_back = 0, damp_forward = 0, gravity_correction = 0;
  std::size_t first = begin;  // of the balls the plain loop below takes
#if defined(__AVX512F__) && defined(__AVX512VL__)  // the record comparison is a 256-bit mask compare
  // Eight balls at a time on their components as they lie (flat_components.hpp): the same per-ball
  // arithmetic as the loop below; the sums are taken lane-wise and so round differently.
  {
    const flat::Triple gravity = flat::repeat(g);
    const __m512d zero = _mm512_setzero_pd();
    __m512d kt = zero, kr = zero, back = zero, forward = zero, correction = zero;
    // Local damping: -magnitude for rate > 0, +magnitude for rate < 0, 0 otherwise (also for a NaN rate).
    auto opposing8 = [zero](__m512d magnitude, __m512d rate) {
      const __m512d negative = _mm512_sub_pd(zero, magnitude);
      return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(rate, zero, _CMP_GT_OQ),
                                  _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(rate, zero, _CMP_LT_OQ), magnitude), negative);
    };
    for (; first + 8 <= end; first += 8) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      const __m512d m8 = _mm512_loadu_pd(mass + i), im8 = _mm512_loadu_pd(inv_mass + i), ii8 = _mm512_loadu_pd(inv_inertia + i);
      const __mmask8 alone = _mm256_cmpeq_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(record + i)),
                                                     _mm256_loadu_si256(reinterpret_cast<const __m256i*>(record + i + 1)));
      const flat::Triple weight = flat::spread(_mm512_maskz_mov_pd(alone, m8));
      const flat::Triple m = flat::spread(m8), im = flat::spread(im8), ii = flat::spread(ii8);
      const flat::Triple half_inertia = flat::spread(_mm512_div_pd(_mm512_set1_pd(0.5), ii8));
      flat::Triple f = flat::load(force + c0), tq = flat::load(torque + c0);
      flat::Triple v = flat::load(velocity + c0), w = flat::load(omega + c0);
      for (int p = 0; p < 3; ++p) {
        f.part[p] = _mm512_fmadd_pd(weight.part[p], gravity.part[p], f.part[p]);
        if constexpr (Model != Damping::none) {
          __m512d fd, md;
          if constexpr (Model == Damping::local) {
            const __m512d a8 = _mm512_set1_pd(alpha);
            fd = opposing8(_mm512_mul_pd(a8, _mm512_abs_pd(f.part[p])), v.part[p]);
            md = opposing8(_mm512_mul_pd(a8, _mm512_abs_pd(tq.part[p])), w.part[p]);
            f.part[p] = _mm512_add_pd(f.part[p], fd);
            tq.part[p] = _mm512_add_pd(tq.part[p], md);
          } else {
            fd = _mm512_loadu_pd(dashpot_f + c0 + 8 * p);
            md = _mm512_loadu_pd(dashpot_t + c0 + 8 * p);
          }
          back = _mm512_fmadd_pd(fd, v.part[p], _mm512_fmadd_pd(md, w.part[p], back));
          const __m512d v_next = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(dt), im.part[p]), f.part[p], v.part[p]);
          const __m512d w_next = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(dt), ii.part[p]), tq.part[p], w.part[p]);
          forward = _mm512_fmadd_pd(fd, v_next, _mm512_fmadd_pd(md, w_next, forward));
        }
        if constexpr (Kick) {
          v.part[p] = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(half_dt), im.part[p]), f.part[p], v.part[p]);
          w.part[p] = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(half_dt), ii.part[p]), tq.part[p], w.part[p]);
        }
        const __m512d a = _mm512_mul_pd(im.part[p], f.part[p]), alpha_rot = _mm512_mul_pd(ii.part[p], tq.part[p]);
        const __m512d q = _mm512_set1_pd(quarter_dt2);
        kt = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), m.part[p]),
                             _mm512_fnmadd_pd(_mm512_mul_pd(q, a), a, _mm512_mul_pd(v.part[p], v.part[p])), kt);
        kr = _mm512_fmadd_pd(half_inertia.part[p],
                             _mm512_fnmadd_pd(_mm512_mul_pd(q, alpha_rot), alpha_rot, _mm512_mul_pd(w.part[p], w.part[p])), kr);
        correction = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), m.part[p]), _mm512_mul_pd(a, gravity.part[p]), correction);
      }
      correction = _mm512_fnmadd_pd(_mm512_set1_pd(g2), m8, correction);
      flat::store(force + c0, f);
      flat::store(torque + c0, tq);
      if constexpr (Kick) {
        flat::store(velocity + c0, v);
        flat::store(omega + c0, w);
      }
    }
    kinetic_t = flat::sum(kt);
    kinetic_r = flat::sum(kr);
    damp_back = flat::sum(back);
    damp_forward = flat::sum(forward);
    gravity_correction = flat::sum(correction);
  }
#elif defined(__AVX2__) && !defined(__AVX512F__)
  // Four balls at a time on their components as they lie (four_lanes.hpp), as above.
  {
    const four::Flat gravity = four::repeat(g);
    const __m256d zero = _mm256_setzero_pd();
    __m256d kt = zero, kr = zero, back = zero, forward = zero, correction = zero;
    auto opposing4 = [zero](__m256d magnitude, __m256d rate) {
      const __m256d negative = _mm256_sub_pd(zero, magnitude);
      return _mm256_blendv_pd(_mm256_and_pd(_mm256_cmp_pd(rate, zero, _CMP_LT_OQ), magnitude), negative,
                              _mm256_cmp_pd(rate, zero, _CMP_GT_OQ));
    };
    auto set = [](double value) { return _mm256_set1_pd(value); };
    for (; first + 4 <= end; first += 4) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      const __m256d m4 = _mm256_loadu_pd(mass + i), im4 = _mm256_loadu_pd(inv_mass + i), ii4 = _mm256_loadu_pd(inv_inertia + i);
      const __m128i here = _mm_loadu_si128(reinterpret_cast<const __m128i*>(record + i));
      const __m128i next = _mm_loadu_si128(reinterpret_cast<const __m128i*>(record + i + 1));
      const __m256d alone = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(here, next)));
      const __m256d weight4 = _mm256_and_pd(alone, m4), half_inertia4 = _mm256_div_pd(set(0.5), ii4);
      // One third of the balls' components at a time (part p: components 4 p .. 4 p + 3 of the
      // four balls), loaded and stored within the part, so that few values stay live across parts.
      for (int p = 0; p < 3; ++p) {
        auto spread = [p](__m256d per_ball) { return four::spread(per_ball).part[p]; };
        const __m256d m = spread(m4), im = spread(im4), ii = spread(ii4);
        const std::size_t c = c0 + 4 * static_cast<std::size_t>(p);
        __m256d f = _mm256_loadu_pd(force + c), tq = _mm256_loadu_pd(torque + c);
        __m256d v = _mm256_loadu_pd(velocity + c), w = _mm256_loadu_pd(omega + c);
        f = _mm256_fmadd_pd(spread(weight4), gravity.part[p], f);
        if constexpr (Model != Damping::none) {
          __m256d fd, md;
          if constexpr (Model == Damping::local) {
            const __m256d magnitude_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffff));
            fd = opposing4(_mm256_mul_pd(set(alpha), _mm256_and_pd(magnitude_mask, f)), v);
            md = opposing4(_mm256_mul_pd(set(alpha), _mm256_and_pd(magnitude_mask, tq)), w);
            f = _mm256_add_pd(f, fd);
            tq = _mm256_add_pd(tq, md);
          } else {
            fd = _mm256_loadu_pd(dashpot_f + c);
            md = _mm256_loadu_pd(dashpot_t + c);
          }
          back = _mm256_fmadd_pd(fd, v, _mm256_fmadd_pd(md, w, back));
          const __m256d v_next = _mm256_fmadd_pd(_mm256_mul_pd(set(dt), im), f, v);
          const __m256d w_next = _mm256_fmadd_pd(_mm256_mul_pd(set(dt), ii), tq, w);
          forward = _mm256_fmadd_pd(fd, v_next, _mm256_fmadd_pd(md, w_next, forward));
        }
        if constexpr (Kick) {
          v = _mm256_fmadd_pd(_mm256_mul_pd(set(half_dt), im), f, v);
          w = _mm256_fmadd_pd(_mm256_mul_pd(set(half_dt), ii), tq, w);
        }
        const __m256d a = _mm256_mul_pd(im, f), alpha_rot = _mm256_mul_pd(ii, tq);
        const __m256d q = set(quarter_dt2);
        kt = _mm256_fmadd_pd(_mm256_mul_pd(set(0.5), m), _mm256_fnmadd_pd(_mm256_mul_pd(q, a), a, _mm256_mul_pd(v, v)), kt);
        kr = _mm256_fmadd_pd(spread(half_inertia4),
                             _mm256_fnmadd_pd(_mm256_mul_pd(q, alpha_rot), alpha_rot, _mm256_mul_pd(w, w)), kr);
        correction = _mm256_fmadd_pd(_mm256_mul_pd(set(2.0), m), _mm256_mul_pd(a, gravity.part[p]), correction);
        _mm256_storeu_pd(force + c, f);
        _mm256_storeu_pd(torque + c, tq);
        if constexpr (Kick) {
          _mm256_storeu_pd(velocity + c, v);
          _mm256_storeu_pd(omega + c, w);
        }
      }
      correction = _mm256_fnmadd_pd(set(g2), m4, correction);
    }
    kinetic_t = four::sum(kt);
    kinetic_r = four::sum(kr);
    damp_back = four::sum(back);
    damp_forward = four::sum(forward);
    gravity_correction = four::sum(correction);
  }
#endif
#pragma omp simd reduction(+ : kinetic_t, kinetic_r, damp_back, damp_forward, gravity_correction)
  for (std::size_t i = first; i < end; ++i) {
    // A ball with records has its gravity already (finish_block); x + 0 * y = x.
    const double weight = (record[i] == record[i + 1]) * mass[i];
    double f[3], tq[3], v[3], w[3];
    for (int c = 0; c < 3; ++c) {
      f[c] = force[3 * i + c] + weight * g[c];
      tq[c] = torque[3 * i + c];
      v[c] = velocity[3 * i + c];
      w[c] = omega[3 * i + c];
    }
    // Damping forces (local, or the contacts' dashpots) do work 1/2 (F_n + F_n+1).dx over a step:
    // the back half with v(n+1/2) now, the forward half with v(n+3/2) = v(n+1/2) + dt a_n.
    if constexpr (Model != Damping::none) {
      double fd[3], md[3];
      for (int c = 0; c < 3; ++c) {
        if constexpr (Model == Damping::local) {
          fd[c] = opposing(alpha * std::abs(f[c]), v[c]);
          md[c] = opposing(alpha * std::abs(tq[c]), w[c]);
          f[c] += fd[c];
          tq[c] += md[c];
        } else {
          fd[c] = dashpot_f[3 * i + c];
          md[c] = dashpot_t[3 * i + c];
        }
      }
      for (int c = 0; c < 3; ++c) {
        damp_back += fd[c] * v[c] + md[c] * w[c];
        damp_forward += fd[c] * (v[c] + dt * inv_mass[i] * f[c]) + md[c] * (w[c] + dt * inv_inertia[i] * tq[c]);
      }
    }
    double v2 = 0, w2 = 0, a2 = 0, alpha2 = 0, ag = 0;
    for (int c = 0; c < 3; ++c) {
      force[3 * i + c] = f[c];
      torque[3 * i + c] = tq[c];
      if constexpr (Kick) {
        v[c] += half_dt * inv_mass[i] * f[c];
        w[c] += half_dt * inv_inertia[i] * tq[c];
        velocity[3 * i + c] = v[c];
        omega[3 * i + c] = w[c];
      }
      const double a = inv_mass[i] * f[c], alpha_rot = inv_inertia[i] * tq[c];
      v2 += v[c] * v[c];
      w2 += w[c] * w[c];
      a2 += a * a;
      alpha2 += alpha_rot * alpha_rot;
      ag += a * g[c];
    }
    kinetic_t += 0.5 * mass[i] * (v2 - quarter_dt2 * a2);
    kinetic_r += 0.5 / inv_inertia[i] * (w2 - quarter_dt2 * alpha2);
    // The guard's kinetic energy leaves gravity's uniform acceleration out of the time-centring:
    // |a|^2 - |a - g|^2 = 2 a.g - g^2 (summed here, scaled by m dt^2 / 8 in reduce_finish).
    gravity_correction += mass[i] * (2.0 * ag - g2);
  }
  sums.kinetic_t = kinetic_t;
  sums.kinetic_r = kinetic_r;
  sums.damp_back = damp_back;
  sums.damp_forward = damp_forward;
  sums.gravity_correction = gravity_correction;
}

template <Simulation::Damping Model>
void Simulation::finish_block(std::size_t b, bool kick) {
  auto& p = particles_;
  const std::size_t begin = block_start_[b], end = block_start_[b + 1];
  const Vec3 g = config_.gravity;
  const bool pair_dashpots = config_.particle_contact.viscous_ratio > 0.0;
  // The balls with records from earlier pair regions first: gravity and the records are added in
  // the order of a ball without them (force + m g, then the records), so that finish_balls adds
  // gravity only to the balls without records.
  for (std::uint32_t c = cross_ball_start_[b]; c < cross_ball_start_[b + 1]; ++c) {
    const std::uint32_t i = cross_balls_[c];
    Vec3 f = p.force[i] + p.mass[i] * g;
    Vec3 tq = p.torque[i];
    for (std::uint32_t k = cross_record_offset_[i]; k < cross_record_offset_[i + 1]; ++k) {  // zero when apart
      const PairTerm& t = pair_terms_[k];
      f -= t.force;
      tq += t.partner_torque;
    }
    p.force[i] = f;
    p.torque[i] = tq;
    if (Model == Damping::viscous && pair_dashpots) {  // the ball-ball law is viscous too
      Vec3 fd = dashpot_force_[i], md = dashpot_torque_[i];
      for (std::uint32_t k = cross_record_offset_[i]; k < cross_record_offset_[i + 1]; ++k) {
        fd -= pair_dashpot_force_[k];
        md += pair_dashpot_torque_[k];
      }
      dashpot_force_[i] = fd;
      dashpot_torque_[i] = md;
    }
  }
  BlockSums& s = finish_sums_[b];
  if (kick) finish_balls<Model, true>(begin, end, s);
  else finish_balls<Model, false>(begin, end, s);
  // Velocities, spins, forces and torques all enter the kinetic sums, positions the probe.
  if (!positions_finite_ || !std::isfinite(s.kinetic_t + s.kinetic_r + s.gravity_correction))
    for (std::size_t i = begin; i < end && s.nonfinite == UINT32_MAX; ++i)
      if (!(p.position[i].allFinite() && p.velocity[i].allFinite() && p.omega[i].allFinite() &&
            p.force[i].allFinite() && p.torque[i].allFinite()))
        s.nonfinite = p.id[i];
}

void Simulation::reduce_finish() {
  const std::size_t blocks = block_count();
  const std::vector<BlockSums>& sums = finish_sums_;
  const double dt = config_.dt;
  const double quarter_dt2 = 0.25 * dt * dt;
  BlockSums total;
  const double potential = drift_potential_;  // J, - sum m g.x
  for (std::size_t b = 0; b < blocks; ++b) {
    total.kinetic_t += sums[b].kinetic_t;
    total.kinetic_r += sums[b].kinetic_r;
    total.damp_back += sums[b].damp_back;
    total.damp_forward += sums[b].damp_forward;
    total.gravity_correction += sums[b].gravity_correction;
    if (total.nonfinite == UINT32_MAX) total.nonfinite = sums[b].nonfinite;
  }
  ledger_.kinetic_translation = total.kinetic_t;
  ledger_.kinetic_rotation = total.kinetic_r;
  if (!initialised_) gravity_potential0_ = potential;
  ledger_.gravity_work = gravity_potential0_ - potential;
  if (initialised_) {
    step_damping_ -= 0.5 * dt * (previous_damping_power_forward_ + total.damp_back);
    step_damping_ += 0.5 * dt * (previous_wall_dashpot_power_ + wall_dashpot_power_);
  }
  previous_damping_power_forward_ = total.damp_forward;
  previous_wall_dashpot_power_ = wall_dashpot_power_;
  guard_kinetic_ = total.kinetic_t + total.kinetic_r + 0.5 * quarter_dt2 * total.gravity_correction;
  nonfinite_id_ = total.nonfinite;
}

std::size_t Simulation::memory_bytes() const noexcept {
  auto held = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return particles_.memory_bytes() + neighbours_.memory_bytes() + held(pair_terms_) + held(pair_batches_) + held(wall_batches_) +
         held(pair_dashpot_force_) + held(pair_dashpot_torque_) + held(dashpot_force_) + held(dashpot_torque_) +
         held(wall_candidates_) + held(wall_clearance_) + held(wall_balls_) + held(wall_ball_start_) +
         held(cross_record_offset_) + held(entry_record_) + held(cross_balls_) + held(cross_ball_start_) +
         held(block_regions_) + held(block_start_) + held(wall_sums_) + held(pair_sums_) + held(finish_sums_) +
         held(block_loads_);
}

void Simulation::trip(const std::string& what, double suggested_dt) {
  const double shorter = std::isfinite(suggested_dt) ? suggested_dt : 0.5 * config_.dt;
  std::ostringstream msg;
  msg << "step " << step_ << " (t = " << time_ << " s): " << what << "; dt = " << config_.dt << " s";
  if (std::isfinite(critical_dt_))
    msg << ", dt_crit = " << critical_dt_ << " s, suggested dt <= " << std::min(0.2 * critical_dt_, shorter) << " s";
  else
    msg << ", suggested dt <= " << shorter << " s";
  if (config_.guards.action == GuardAction::stop) throw GuardTripped(msg.str());
  if (!warned_) std::fprintf(stderr, "warning: %s\n", msg.str().c_str());
  warned_ = true;
}

void Simulation::check_guards() {
  const auto& p = particles_;
  if (nonfinite_id_ != UINT32_MAX) {
    const std::uint32_t i = p.index_of_id[nonfinite_id_];
    trip("non-finite state of particle " + std::to_string(nonfinite_id_) + " at " + format_vec(p.position[i]) +
         ", velocity " + format_vec(p.velocity[i]));
  }
  const GuardConfig& g = config_.guards;
  if (max_overlap_.fraction > g.max_overlap_fraction) {
    const Vec3 xa = p.position[p.index_of_id[max_overlap_.a]];
    std::string other = max_overlap_.wall >= 0 ? "wall '" + walls_[max_overlap_.wall].name + "'"
                                               : "particle " + std::to_string(max_overlap_.b) + " at " +
                                                     format_vec(p.position[p.index_of_id[max_overlap_.b]]);
    char frac[64];
    std::snprintf(frac, sizeof frac, "%.3g", max_overlap_.fraction);
    trip("overlap " + std::string(frac) + " of the smaller radius between particle " +
         std::to_string(max_overlap_.a) + " at " + format_vec(xa) + " and " + other +
         " exceeds guards.max_overlap_fraction = " + std::to_string(g.max_overlap_fraction));
  }
  // The time-centred mechanical energy (without gravity's uniform acceleration, which no step
  // size destabilises) is positive definite while every contact mode obeys omega dt < 2; a
  // negative value means the step is above the stability limit.
  if (guard_kinetic_ + ledger_.spring < -1e-9 * ledger_.scale) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4g J", ledger_.mechanical());
    std::snprintf(buf, sizeof buf, "%.4g J", guard_kinetic_ + ledger_.spring);
    trip("time-centred mechanical energy went negative (" + std::string(buf) +
         "): a contact mode oscillates faster than the time step can follow (dt above the stability limit)");
  }
  // The yardstick has a floor, the energy of one contact at 1 % overlap, and the limit allows for the
  // most one contact's onset can add in this step (physics/onset_error.hpp), so that the onset error
  // of a first contact in a scene at rest (energy scale near zero) does not trip the guard.
  const double floor = 0.5 * std::max(config_.particle_contact.kn, config_.wall_contact.kn) *
                       std::pow(0.01 * min_radius_, 2);
  const double onset = contact_onset_error_bound(std::max(config_.particle_contact.kn, config_.wall_contact.kn),
                                                 travel_guard_.approach_travel());
  if (std::abs(ledger_.residual()) > g.max_energy_residual * std::max(ledger_.scale, floor) + onset) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "energy residual %.4g J is %.3g of the energy scale %.4g J", ledger_.residual(),
                  ledger_.relative_residual(), ledger_.scale);
    trip(std::string(buf) + ", above guards.max_energy_residual = " + std::to_string(g.max_energy_residual));
  }
}

}  // namespace pressdem

namespace pressdem {

SimulationState Simulation::save_state() const {
  SimulationState s;
  s.particles = particles_;
  const auto& nl = neighbours_;
  for (std::size_t i = 0; i + 1 < nl.row_offset.size(); ++i)
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e)
      if (nl.shear[e].squaredNorm() > 0.0)
        s.pair_history.push_back({particles_.id[i], particles_.id[nl.partner[e]], nl.shear[e]});
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    s.wall_motion.push_back(walls_[k].motion);
    s.wall_work.push_back(wall_loads_[k].work);
  }
  s.previous_wall_power = previous_wall_power_;
  s.ledger = ledger_;
  s.previous_damping_power_forward = previous_damping_power_forward_;
  s.previous_wall_dashpot_power = previous_wall_dashpot_power_;
  s.gravity_potential0 = gravity_potential0_;
  s.step = step_;
  s.time = time_;
  s.region_start = region_start_;
  return s;
}

void Simulation::restore_state(const SimulationState& s) {
  if (s.wall_motion.size() != walls_.size())
    throw std::invalid_argument("checkpoint has " + std::to_string(s.wall_motion.size()) + " walls, the scene " +
                                std::to_string(walls_.size()));
  const std::size_t n = s.particles.size();
  const std::vector<std::uint32_t>& borders = s.region_start;
  if (borders.size() != kPairRegions + 1 || borders.front() != 0 || borders.back() != n ||
      !std::is_sorted(borders.begin(), borders.end()))
    throw std::invalid_argument("checkpoint's pair regions are not " + std::to_string(kPairRegions) +
                                " ascending ranges over its " + std::to_string(n) + " particles");
  particles_ = s.particles;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    walls_[k].motion = s.wall_motion[k];
    wall_loads_[k] = WallLoad{};
    wall_loads_[k].work = s.wall_work[k];
  }
  neighbours_ = NeighbourList(config_.skin);
  neighbours_.build(particles_);
  // Put each pair's tangential history back on its (new) list entry, by id.
  std::vector<std::vector<std::pair<std::uint32_t, Vec3>>> by_low(particles_.size());
  for (const PairHistoryRecord& r : s.pair_history) {
    const bool a_low = r.id_a < r.id_b;
    by_low[a_low ? r.id_a : r.id_b].push_back({a_low ? r.id_b : r.id_a, a_low ? r.shear : Vec3(-r.shear)});
  }
  auto& nl = neighbours_;
  for (std::size_t i = 0; i + 1 < nl.row_offset.size(); ++i)
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
      const std::uint32_t a = particles_.id[i], b = particles_.id[nl.partner[e]];
      for (const auto& [high, shear] : by_low[std::min(a, b)])
        if (high == std::max(a, b)) nl.shear[e] = a < b ? shear : Vec3(-shear);
    }
  region_start_ = borders;
  cut_blocks();
  after_list_build(INFINITY, false);
  previous_wall_power_ = s.previous_wall_power;
  ledger_ = s.ledger;
  previous_damping_power_forward_ = s.previous_damping_power_forward;
  previous_wall_dashpot_power_ = s.previous_wall_dashpot_power;
  gravity_potential0_ = s.gravity_potential0;
  step_ = s.step;
  time_ = s.time;
  initialised_ = true;
}

}  // namespace pressdem
