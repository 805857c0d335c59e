#pragma once
/// The dense-bed benchmark scene: a simple-cubic lattice of 7 mm balls at spacing 6.99 mm in a
/// box of six plane walls, as in ../shared/peers/lammps_bed.in (gravity -z, dt = 1e-5 s).
#include <string_view>
#include <vector>

#include "physics/contact_model_registry.hpp"
#include "physics/hertz_mindlin_law.hpp"
#include "physics/hysteretic_linear_law.hpp"
#include "physics/simulation.hpp"

namespace pressdem::bench {

struct Bed {
  SimulationConfig config;
  ParticleStore particles;
  std::vector<Wall> walls;
};

/// The bed's Hertz-Mindlin material: E = 14 MPa, nu = 0.3 gives the tangent stiffness 2 E* sqrt(R* delta)
/// of the lattice's initial overlap (0.01 mm) about the linear bed's 2000 N/m; elastic (restitution 1),
/// so that both laws run under the same local damping and the cost compared is the law's.
inline constexpr HertzMaterial kBedHertzMaterial{1.4e7, 0.3, 1.0};

/// Rolling friction of the bed's rolling resistance models (-), ball-ball and ball-wall.
inline constexpr double kBedRollingFriction = 0.1;

/// The hysteretic law's unloading stiffness k2 (N/m), four times the loading kn = 2000 N/m
/// (restitution sqrt(k1 / k2) = 0.5).
inline constexpr double kBedUnloadingStiffness = 8000.0;

/// law: `linear` (kn = ks = 2000 N/m), `hertz_mindlin` (kBedHertzMaterial) or `hysteretic_linear`
/// (k1 = ks = 2000 N/m, k2 = kBedUnloadingStiffness); friction 0.1 all; rolling: the rolling
/// resistance model (mu_r = kBedRollingFriction where not none; EPSD with its default damping 0.3).
inline Bed make_bed(int nx, int ny, int nz, std::string_view law = "linear",
                    RollingResistance rolling = RollingResistance::none, int materials = 1) {
  Bed b;
  const double d = 0.007, spacing = 0.00699;
  if (law == HertzMindlinLaw::kName) {
    b.config.contact_model = *find_contact_model(HertzMindlinLaw::kName, rolling);
    b.config.ball_material = kBedHertzMaterial;
    b.config.particle_contact = hertz_mindlin_parameters(kBedHertzMaterial, kBedHertzMaterial, 0.1, d / 2, true);
    b.config.wall_contact = hertz_mindlin_parameters(kBedHertzMaterial, kBedHertzMaterial, 0.1, d / 2, false);
  } else {
    b.config.contact_model = *find_contact_model(law, rolling);
    b.config.particle_contact = {2000.0, 2000.0, 0.1, 0.0, false};
    if (law == HystereticLinearLaw::kName) b.config.particle_contact.unloading_stiffness = kBedUnloadingStiffness;
    b.config.wall_contact = b.config.particle_contact;
  }
  if (rolling != RollingResistance::none)
    b.config.particle_contact.rolling_friction = b.config.wall_contact.rolling_friction = kBedRollingFriction;
  if (rolling == RollingResistance::epsd)
    b.config.particle_contact.rolling_damping = b.config.wall_contact.rolling_damping = 0.3;
  b.config.damping = DampingModel::local;
  b.config.local_damping = 0.14;
  b.config.gravity = Vec3(0, 0, -9.81);
  b.config.dt = 1e-5;
  b.config.skin = 0.001;
  b.particles.reserve(static_cast<std::size_t>(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        b.particles.add(Vec3(spacing * (i + 0.5), spacing * (j + 0.5), spacing * (k + 0.5)), Vec3::Zero(), d / 2, 500.0);
  const double lx = nx * d, ly = ny * d, lz = nz * d * 1.2;
  auto plane = [&](const char* name, Vec3 point, Vec3 normal) {
    Wall w;
    w.name = name;
    w.shape = Plane{point, normal};
    b.walls.push_back(w);
  };
  plane("x_low", Vec3::Zero(), Vec3::UnitX());
  plane("x_high", Vec3(lx, 0, 0), -Vec3::UnitX());
  plane("y_low", Vec3::Zero(), Vec3::UnitY());
  plane("y_high", Vec3(0, ly, 0), -Vec3::UnitY());
  plane("floor", Vec3::Zero(), Vec3::UnitZ());
  plane("lid", Vec3(0, 0, lz), -Vec3::UnitZ());
  if (materials > 1) {  // alike materials, ball i of material i mod N: the table's loops at the same physics
    MaterialTable& t = b.config.materials;
    t.ball_materials = materials;
    t.walls = static_cast<int>(b.walls.size());
    t.pair.assign(static_cast<std::size_t>(materials * materials), b.config.particle_contact);
    t.wall.assign(static_cast<std::size_t>(materials) * b.walls.size(), b.config.wall_contact);
    t.elastic.assign(static_cast<std::size_t>(materials), b.config.ball_material);
    b.config.contact_model = *find_material_pairs_model(b.config.contact_model.name, rolling);
    b.particles.enable(OptionalField::material);
    for (std::size_t i = 0; i < b.particles.size(); ++i) b.particles.material[i] = static_cast<std::uint32_t>(i % materials);
  }
  return b;
}

}  // namespace pressdem::bench
