#include "physics/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "core/time_step.hpp"
#include "physics/engine_state.hpp"
#include "physics/integrator.hpp"
#include "physics/ledger_terms.hpp"
#include "physics/neighbour_upkeep.hpp"
#include "physics/skin_rule.hpp"
#include "physics/stability_guards.hpp"
#include "physics/step_schedule.hpp"

namespace pressdem {

namespace {

/// The inputs of core/time_step.hpp's limits for a scene: the lightest ball, the stiffest springs,
/// which contact kinds can form and the largest viscous ratio.
struct StepLimitInputs {
  double min_mass = std::numeric_limits<double>::infinity();
  double kn = 0.0, ks = 0.0, ratio = 0.0;
  ContactModes modes;
  int partners = 12;  ///< most bodies one ball can touch at once (max_touching_partners)
};

StepLimitInputs step_limit_inputs(const SimulationConfig& config, const ParticleStore& particles, std::size_t wall_count) {
  StepLimitInputs in;
  for (double m : particles.mass) in.min_mass = std::min(in.min_mass, m);
  double r_min = std::numeric_limits<double>::infinity(), r_max = 0.0;
  for (double r : particles.radius) {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  in.partners = max_touching_partners(r_min, r_max);
  const bool walls = wall_count > 0;
  in.modes = ContactModes{particles.size() >= 2, walls};
  in.kn = std::max(loaded_stiffness(config.particle_contact), walls ? loaded_stiffness(config.wall_contact) : 0.0);
  in.ks = std::max(config.particle_contact.ks, walls ? config.wall_contact.ks : 0.0);
  in.ratio = config.damping == DampingModel::viscous
                 ? std::max(config.particle_contact.viscous_ratio, config.wall_contact.viscous_ratio)
                 : 0.0;
  return in;
}

/// The Rayleigh step of the scene's balls (the smallest over the balls: r sqrt(rho) = sqrt(3 m / (4 pi r))).
double scene_rayleigh_dt(const SimulationConfig& config, const ParticleStore& particles) {
  double dt = INFINITY;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double r = particles.radius[i];
    const double density = particles.mass[i] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    const bool own = config.materials.used() && particles.holds(OptionalField::material);
    const HertzMaterial& e = own ? config.materials.elastic[particles.material[i]] : config.ball_material;
    dt = std::min(dt, rayleigh_time_step(r, density, e.young_modulus, e.poisson_ratio));
  }
  return dt;
}

/// A table of several materials: every ball holds a material of it (the field enabled, 0 where
/// a ball came without one) and the table has a column per wall; std::invalid_argument otherwise.
void check_materials(EngineState& engine) {
  const MaterialTable& table = engine.config.materials;
  if (table.used() != engine.config.contact_model.material_pairs)
    throw std::invalid_argument(table.used() ? "a material table needs a contact model with material pairs "
                                               "(find_material_pairs_model)"
                                             : "a contact model with material pairs needs a material table");
  if (!table.used()) return;
  const auto n = static_cast<std::size_t>(table.ball_materials);
  if (table.pair.size() != n * n || table.wall.size() != n * engine.walls.size() ||
      table.walls != static_cast<int>(engine.walls.size()))
    throw std::invalid_argument("the material table has " + std::to_string(table.pair.size()) + " pair and " +
                                std::to_string(table.wall.size()) + " wall entries, expected " +
                                std::to_string(n * n) + " and " + std::to_string(n * engine.walls.size()));
  engine.particles.enable(OptionalField::material);
  for (std::uint32_t m : engine.particles.material)
    if (m >= n)
      throw std::invalid_argument("a ball has material " + std::to_string(m) + ", expected one of the table's " +
                                  std::to_string(n));
}

bool hertz_law(const SimulationConfig& config) { return config.contact_model.name == HertzMindlinLaw::kName; }

}  // namespace

double scene_critical_dt(const SimulationConfig& config, const ParticleStore& particles, std::size_t wall_count) {
  if (particles.size() == 0) return INFINITY;
  if (hertz_law(config)) return wall_count > 0 || particles.size() >= 2 ? scene_rayleigh_dt(config, particles) : INFINITY;
  const StepLimitInputs in = step_limit_inputs(config, particles, wall_count);
  return packed_critical_time_step(in.min_mass, in.kn, in.ks, in.modes, in.partners, in.ratio);
}

double scene_single_contact_dt(const SimulationConfig& config, const ParticleStore& particles, std::size_t wall_count) {
  if (particles.size() == 0) return INFINITY;
  if (hertz_law(config)) return scene_critical_dt(config, particles, wall_count);
  const StepLimitInputs in = step_limit_inputs(config, particles, wall_count);
  return critical_time_step(in.min_mass, in.kn, in.ks, in.modes, in.ratio);
}

Simulation::Simulation(SimulationConfig config, ParticleStore particles, std::vector<Wall> walls)
    : engine_(std::make_unique<EngineState>()) {
  EngineState& engine = *engine_;
  engine.config = std::move(config);
  engine.particles = std::move(particles);
  engine.walls = std::move(walls);
  if (engine.walls.size() > kMaxWalls)
    throw std::invalid_argument("at most " + std::to_string(kMaxWalls) + " walls are supported");
  renew_ball_bounds(engine);
  engine.config.skin = chosen_skin(engine.config.skin, engine.min_radius);
  engine.neighbours.set_skin(engine.config.skin);
  // A law with history beyond the shear: its arrays on the list's entries and beside the wall slots.
  const ContactModel& law = engine.config.contact_model;
  engine.neighbours.set_extra_history(law.extra_history, law.extra_history_odd);
  if (law.extra_history > 0) {
    engine.particles.enable(OptionalField::wall_extra_history);
  } else if (engine.particles.holds(OptionalField::wall_extra_history)) {  // balls taken from such a scene
    engine.particles.optional_fields &= ~OptionalField::wall_extra_history;
    engine.particles.wall_extra_history = {};
  }
  if (engine.config.damping != DampingModel::viscous) {
    engine.config.particle_contact.viscous_ratio = 0.0;
    engine.config.wall_contact.viscous_ratio = 0.0;
    for (auto* table : {&engine.config.materials.pair, &engine.config.materials.wall})
      for (ContactParameters& p : *table) p.viscous_ratio = 0.0;
  }
  check_materials(engine);
  engine.wall_loads.resize(engine.walls.size());
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::initialise() {
  EngineState& engine = *engine_;
  // Start in cell order (as after every re-sort), not in the order the scene listed the balls.
  if (engine.config.resort_every_steps > 0) engine.particles.permute(engine.neighbours.cell_order(engine.particles));
  engine.neighbours.build(engine.particles);
  after_list_build(engine, INFINITY, true);
  kick_drift_and_measure<false>(engine);
  compute_forces_and_finish(engine, false);
  open_ledger(engine);
  engine.initialised = true;
}

void Simulation::run(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step();
}

void Simulation::step() {
  if (!engine_->initialised) initialise();
  EngineState& engine = *engine_;
  const double dt = engine.config.dt;
  double t0 = omp_get_wtime();
  auto lap = [&](double& phase) {
    const double t1 = omp_get_wtime();
    phase += t1 - t0;
    t0 = t1;
  };
  kick_drift_and_measure<true>(engine);
  check_travel(engine);
  for (Wall& w : engine.walls) w.motion.advance(dt);
  lap(engine.phase_times.integration);
  maintain_neighbours(engine);
  lap(engine.phase_times.neighbours);
  compute_forces_and_finish(engine, true);
  // The pair contacts until the last region is done (the finish of blocks alongside them included).
  engine.phase_times.wall_contacts += engine.hand_over.walls_done_at - t0;
  engine.phase_times.pair_contacts += engine.hand_over.pairs_done_at - engine.hand_over.walls_done_at;
  t0 = engine.hand_over.pairs_done_at;

  close_step_ledger(engine);
  ++engine.step;
  engine.time += dt;
  lap(engine.phase_times.integration);
  if (engine.observer) engine.observer->end_step(dt);
  lap(engine.phase_times.measurements);
  check_guards(engine);
  if (engine.controller) engine.controller->update(engine.walls, engine.wall_loads, dt, engine.time);
}

const SimulationConfig& Simulation::config() const noexcept { return engine_->config; }
const ParticleStore& Simulation::particles() const noexcept { return engine_->particles; }
ParticleStore& Simulation::particles() noexcept { return engine_->particles; }
const std::vector<Wall>& Simulation::walls() const noexcept { return engine_->walls; }
std::vector<Wall>& Simulation::walls() noexcept { return engine_->walls; }
const std::vector<WallLoad>& Simulation::wall_loads() const noexcept { return engine_->wall_loads; }
const NeighbourList& Simulation::neighbours() const noexcept { return engine_->neighbours; }
const LargeArray<std::uint32_t>& Simulation::wall_candidates() const noexcept { return engine_->broad_phase.candidates; }
const EnergyLedger& Simulation::ledger() const noexcept { return engine_->ledger; }
std::uint64_t Simulation::step_count() const noexcept { return engine_->step; }
double Simulation::time() const noexcept { return engine_->time; }
double Simulation::critical_dt() const noexcept { return engine_->critical_dt; }
const PhaseTimes& Simulation::phase_times() const noexcept { return engine_->phase_times; }
double Simulation::max_overlap_fraction() const noexcept { return engine_->max_overlap.fraction; }
void Simulation::set_observer(ContactObserver* observer) noexcept { engine_->observer = observer; }
void Simulation::set_controller(WallController* controller) noexcept { engine_->controller = controller; }

std::size_t Simulation::memory_bytes() const noexcept {
  const EngineState& engine = *engine_;
  auto held = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return engine.particles.memory_bytes() + engine.neighbours.memory_bytes() + held(engine.records.terms) +
         held(engine.pair_contacts.batches) + held(engine.wall_contacts.batches) + held(engine.records.dashpot_force) +
         held(engine.records.dashpot_torque) + held(engine.dashpot_force) + held(engine.dashpot_torque) +
         held(engine.broad_phase.candidates) + held(engine.broad_phase.clearance) + held(engine.wall_contacts.balls) +
         held(engine.wall_contacts.ball_start) + held(engine.records.offset) + held(engine.records.of_entry) +
         held(engine.records.balls) + held(engine.records.ball_start) + held(engine.records.block_regions) +
         held(engine.split.block_start) + held(engine.wall_contacts.sums) + held(engine.pair_contacts.sums) + held(engine.finish_sums) +
         held(engine.wall_contacts.block_loads);
}

std::vector<std::uint32_t> Simulation::insert_balls(std::span<const NewBall> balls) {
  return pressdem::insert_balls(*engine_, balls);
}

void Simulation::remove_balls(std::span<const std::uint32_t> ids) { pressdem::remove_balls(*engine_, ids); }

std::vector<std::uint32_t> Simulation::replace_balls(std::span<const std::uint32_t> leaving,
                                                     std::span<const NewBall> arriving) {
  return pressdem::replace_balls(*engine_, leaving, arriving);
}

SimulationState Simulation::save_state() const { return pressdem::save_state(*engine_); }

void Simulation::restore_state(const SimulationState& state) { pressdem::restore_state(*engine_, state); }

}  // namespace pressdem
