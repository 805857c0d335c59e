/// Writes a press scene's consolidated state (bench/consolidated_state.hpp, the same cache that
/// press_throughput uses) for LIGGGHTS, so that the peer starts from the same balls:
///   export_liggghts_state SCENE.yaml CONSOLIDATED_S OUT_FOLDER
/// OUT_FOLDER/state.data: a LIGGGHTS data file (atom_style granular: id type diameter density x y z;
/// Velocities: id vx vy vz wx wy wz), SI units, the box of bench/peers/liggghts_press.in.
/// OUT_FOLDER/state.vars: lines "NAME VALUE" for the input's variables: worm_deg (the worm's and
/// shaft's angle about +z, degrees), cover_dz (the servo cover's displacement along z from its scene
/// position, m), diameter (the largest ball's, m: the input's damping uses it), dt (s), skin (m, the one
/// the engine uses for the scene), name (the scene's), balls, step and time (s). Contact histories are not carried over (LIGGGHTS builds
/// its own), so the peer's first steps re-form the shear springs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <string>

#include "bench/consolidated_state.hpp"
#include "physics/skin_rule.hpp"

using namespace pressdem;

namespace {

/// The first wall whose shape is Kind, or -1.
template <class Kind>
int wall_of_kind(const Scene& scene) {
  for (std::size_t w = 0; w < scene.walls.size(); ++w)
    if (std::holds_alternative<Kind>(scene.walls[w].shape)) return static_cast<int>(w);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: export_liggghts_state SCENE.yaml CONSOLIDATED_S OUT_FOLDER\n");
    return 2;
  }
  const Scene scene = read_scene(argv[1]);
  const double seconds = std::atof(argv[2]);
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "export_liggghts_state: CONSOLIDATED_S must be > 0, got '%s'\n", argv[2]);
    return 2;
  }
  const std::string out = argv[3];
  const RunState state = bench::consolidated_state(scene, seconds, bench::states_folder());
  const SimulationState& s = state.simulation;
  std::filesystem::create_directories(out);

  std::ofstream data(out + "/state.data");
  data << std::setprecision(17);
  data << "LIGGGHTS data file: " << scene.name << " after " << s.time << " s (pressdem step " << s.step << ")\n\n"
       << s.particles.size() << " atoms\n2 atom types\n\n"
       << "-0.032 0.032 xlo xhi\n-0.032 0.032 ylo yhi\n-0.002 0.352 zlo zhi\n\nAtoms\n\n";
  const ParticleStore& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
    data << i + 1 << " 1 " << 2.0 * p.radius[i] << ' ' << p.mass[i] / volume << ' ' << p.position[i].x() << ' '
         << p.position[i].y() << ' ' << p.position[i].z() << '\n';
  }
  data << "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    data << i + 1 << ' ' << p.velocity[i].x() << ' ' << p.velocity[i].y() << ' ' << p.velocity[i].z() << ' '
         << p.omega[i].x() << ' ' << p.omega[i].y() << ' ' << p.omega[i].z() << '\n';
  if (!data.flush()) {
    std::fprintf(stderr, "export_liggghts_state: cannot write %s/state.data\n", out.c_str());
    return 1;
  }

  const int worm = wall_of_kind<Worm>(scene);
  const int cover = scene.servos.empty() ? -1 : static_cast<int>(scene.servos.front().wall);
  std::ofstream vars(out + "/state.vars");
  vars << std::setprecision(17);
  vars << "worm_deg " << (worm >= 0 ? s.wall_motion[worm].angle * 180.0 / std::numbers::pi : 0.0) << '\n'
       << "cover_dz " << (cover >= 0 ? s.wall_motion[cover].offset.z() : 0.0) << '\n'
       << "diameter " << 2.0 * *std::max_element(p.radius.begin(), p.radius.end()) << '\n'
       << "dt " << scene.config.dt << "\nskin "
       << chosen_skin(scene.config.skin, *std::min_element(p.radius.begin(), p.radius.end())) << "\nname "
       << scene.name << '\n'
       << "balls " << p.size() << "\nstep " << s.step << "\ntime " << s.time << '\n';
  if (!vars.flush()) {
    std::fprintf(stderr, "export_liggghts_state: cannot write %s/state.vars\n", out.c_str());
    return 1;
  }
  std::printf("wrote %s/state.data (%zu balls, t = %.6g s) and %s/state.vars\n", out.c_str(), p.size(), s.time,
              out.c_str());
  return 0;
}
