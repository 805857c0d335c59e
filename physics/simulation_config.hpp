#pragma once
/// Numerical and physical settings of a run that are not particles or walls.
#include "core/vec3.hpp"
#include "physics/contact_law.hpp"
#include "physics/contact_model_registry.hpp"
#include "physics/damping.hpp"
#include "physics/guards.hpp"
#include "physics/hertz_mindlin_law.hpp"
#include "physics/material_table.hpp"

namespace pressdem {

struct SimulationConfig {
  ContactModel contact_model = linear_contact_model();  ///< the contact law, for pairs and walls
  ContactParameters particle_contact;          ///< ball-ball parameters of the law
  ContactParameters wall_contact;              ///< ball-wall parameters of the law
  /// Several materials: every pair's parameters, read by the loops (the law wrapped in
  /// MaterialPairs); particle_contact and wall_contact then hold the stiffest pairs' stiffnesses
  /// and largest damping ratios (stiffest_of), which the step limits, guards and servo read.
  MaterialTable materials;
  RollingResistance rolling_resistance = RollingResistance::none;  ///< the model contact_model has (physics/rolling_resistance.hpp)
  HertzMaterial ball_material;                 ///< the balls' elastic constants (hertz_mindlin: its Rayleigh step)
  DampingModel damping = DampingModel::local;  ///< the damping model (physics/damping.hpp)
  double local_damping = 0.14;                 ///< alpha of the local model (-), 0 <= alpha < 1
  Vec3 gravity = Vec3(0.0, -9.81, 0.0);        ///< m/s^2
  double dt = 1e-5;                            ///< time step (s)
  double skin = 0.0;                           ///< neighbour-list skin (m); 0 = 0.1 x smallest diameter
  int resort_every_steps = 1000;               ///< re-sort particles by cell every this many steps (0 = never)
  GuardConfig guards;
};

}  // namespace pressdem
