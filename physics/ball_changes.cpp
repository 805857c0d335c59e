#include "physics/ball_changes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "physics/engine_state.hpp"
#include "physics/neighbour_upkeep.hpp"
#include "physics/simulation.hpp"
#include "physics/work_split.hpp"

namespace pressdem {

namespace {

/// The ledger's energy of ball i as the finish counts it: time-centred kinetic energy
/// (physics/energy_ledger.hpp) with a = F/m, and the gravity potential - m g.x (J).
struct BallEnergy {
  double kinetic = 0.0, potential = 0.0;
};
BallEnergy ball_energy(const EngineState& engine, std::size_t i) {
  const ParticleStore& p = engine.particles;
  const double quarter_dt2 = 0.25 * engine.config.dt * engine.config.dt;
  const Vec3 a = p.force[i] * p.inv_mass[i], alpha = p.torque[i] * p.inv_inertia[i];
  const double kinetic = 0.5 * p.mass[i] * (p.velocity[i].squaredNorm() - quarter_dt2 * a.squaredNorm()) +
                         0.5 / p.inv_inertia[i] * (p.omega[i].squaredNorm() - quarter_dt2 * alpha.squaredNorm());
  return {kinetic, -p.mass[i] * engine.config.gravity.dot(p.position[i])};
}

/// The wall clearances of the balls before a change, by id, so that the broad phase after it
/// queries exactly only the new balls and those whose bound no longer clears a wall.
struct ClearanceCarry {
  std::vector<std::uint32_t> ids;  ///< per old slot
  LargeArray<float> clearance;     ///< per old slot and wall
  std::uint32_t next_id = 0;       ///< ids from here on are new balls
};

ClearanceCarry carry_clearance(EngineState& engine) {
  ClearanceCarry c;
  const std::size_t nw = engine.walls.size();
  if (!engine.initialised || engine.broad_phase.clearance.size() != engine.particles.size() * nw) return c;
  c.ids.assign(engine.particles.id.begin(), engine.particles.id.end());
  c.clearance = std::move(engine.broad_phase.clearance);
  c.next_id = engine.particles.next_id;
  return c;
}

/// The clearances by new slot: a removal keeps the others' order and an insertion appends, so the
/// old slots are found walking along; a new ball gets -inf (an exact query). False when there was
/// nothing to carry.
bool restore_clearance(EngineState& engine, ClearanceCarry& c) {
  if (c.ids.empty()) return false;
  const ParticleStore& p = engine.particles;
  const std::size_t nw = engine.walls.size();
  LargeArray<float> out(p.size() * nw, -INFINITY);
  std::size_t old = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::uint32_t id = p.id[i];
    if (id >= c.next_id) continue;
    while (old < c.ids.size() && c.ids[old] != id) ++old;
    if (old == c.ids.size()) return false;  // not the order a removal and an insertion leave
    std::copy_n(c.clearance.begin() + static_cast<std::ptrdiff_t>(old * nw), nw, out.begin() + static_cast<std::ptrdiff_t>(i * nw));
  }
  engine.broad_phase.clearance = std::move(out);
  return true;
}

/// Renews what derives from the set of balls: renew_ball_bounds() and, once the engine runs, the list
/// (histories carried by ids), the wall candidates (the others' clearances carried over), the pair
/// regions (new ones when `split`, else the last region extended to the end) and the records.
void after_ball_change(EngineState& engine, bool split, ClearanceCarry& carried) {
  renew_ball_bounds(engine);
  if (!engine.initialised) return;
  engine.neighbours.build(engine.particles);
  if (!split) {
    engine.split.region_start.back() = static_cast<std::uint32_t>(engine.particles.size());
    cut_blocks(engine);
  }
  const double ball_moved = restore_clearance(engine, carried) ? std::sqrt(engine.largest_move2) : INFINITY;
  after_list_build(engine, ball_moved, split);
}

}  // namespace

void renew_ball_bounds(EngineState& engine) {
  engine.min_radius = std::numeric_limits<double>::infinity();
  for (double r : engine.particles.radius) engine.min_radius = std::min(engine.min_radius, r);
  if (!std::isfinite(engine.min_radius)) engine.min_radius = 0.0;
  engine.critical_dt = scene_critical_dt(engine.config, engine.particles, engine.walls.size());
}

namespace {

/// Throws std::invalid_argument for a ball that cannot be inserted, before anything changed.
void check_new_balls(const EngineState& engine, std::span<const NewBall> balls) {
  const auto materials = static_cast<std::uint32_t>(std::max(engine.config.materials.ball_materials, 1));
  for (const NewBall& b : balls)
    if (b.material >= materials)
      throw std::invalid_argument("cannot insert a ball of material " + std::to_string(b.material) + ": the scene has " +
                                  std::to_string(materials));
  for (const NewBall& b : balls)
    if (!(b.radius > 0.0) || !std::isfinite(b.radius) || !(b.density > 0.0) || !std::isfinite(b.density) ||
        !b.position.allFinite() || !b.velocity.allFinite() || !b.omega.allFinite())
      throw std::invalid_argument("cannot insert a ball at (" + std::to_string(b.position.x()) + ", " +
                                  std::to_string(b.position.y()) + ", " + std::to_string(b.position.z()) +
                                  "): radius and density must be positive and finite, the state finite");
}

/// Appends the balls to the store (no list upkeep) and books their energy; returns their ids.
std::vector<std::uint32_t> add_balls(EngineState& engine, std::span<const NewBall> balls) {
  ParticleStore& p = engine.particles;
  p.enable(OptionalField::insertion_time);
  std::vector<std::uint32_t> ids;
  ids.reserve(balls.size());
  for (const NewBall& b : balls) {
    ids.push_back(p.add(b.position, b.velocity, b.radius, b.density, b.omega));
    const std::size_t i = p.size() - 1;
    p.insertion_time[i] = engine.time;
    if (p.holds(OptionalField::material)) p.material[i] = b.material;
    p.force[i] = p.mass[i] * engine.config.gravity;  // free flight until its first contacts
    const BallEnergy e = ball_energy(engine, i);
    engine.ledger.initial_mechanical += e.kinetic;
    engine.gravity_potential0 += e.potential;
  }
  return ids;
}

/// Takes the balls out of the store (no list upkeep) and books the energy they carry away.
void take_balls(EngineState& engine, std::span<const std::uint32_t> ids) {
  ParticleStore& p = engine.particles;
  std::vector<BallEnergy> leaving;
  for (std::uint32_t id : ids)
    if (id < p.next_id && p.index_of_id[id] != kNoSlot) leaving.push_back(ball_energy(engine, p.index_of_id[id]));
  p.remove(ids);  // throws for an absent or repeated id before anything changed
  for (const BallEnergy& e : leaving) {
    engine.ledger.initial_mechanical -= e.kinetic;
    engine.gravity_potential0 -= e.potential;
  }
}

}  // namespace

std::vector<std::uint32_t> insert_balls(EngineState& engine, std::span<const NewBall> balls) {
  check_new_balls(engine, balls);
  ClearanceCarry carried = carry_clearance(engine);
  std::vector<std::uint32_t> ids = add_balls(engine, balls);
  after_ball_change(engine, false, carried);
  return ids;
}

void remove_balls(EngineState& engine, std::span<const std::uint32_t> ids) {
  ClearanceCarry carried = carry_clearance(engine);
  take_balls(engine, ids);
  after_ball_change(engine, true, carried);
}

std::vector<std::uint32_t> replace_balls(EngineState& engine, std::span<const std::uint32_t> leaving,
                                         std::span<const NewBall> arriving) {
  check_new_balls(engine, arriving);
  if (leaving.empty() && arriving.empty()) return {};
  ClearanceCarry carried = carry_clearance(engine);
  take_balls(engine, leaving);
  std::vector<std::uint32_t> ids = add_balls(engine, arriving);
  after_ball_change(engine, !leaving.empty(), carried);
  return ids;
}

}  // namespace pressdem
