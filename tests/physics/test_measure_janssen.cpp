/// Janssen's wall-friction decay of the axial stress in a column of balls (Janssen 1895; Nedderman,
/// "Statics and kinematics of granular materials", 1992, ch. 3), measured with the press
/// measurements (casing pressure per axial bin, cover pressures) and checked against the decay rate
/// 4 mu_w K / D with K measured in the same run.
///
/// Set-up: casing of diameter D = 2R = 40 mm, no gravity, a bottom cover (facing +z) and a servo
/// piston (facing -z) holding p_top = 4 kPa on top of about 480 reference balls. After compaction the
/// bottom cover retreats slowly (v = 10 mm/s), the servo follows, and the whole column creeps down the
/// casing as a plug: every ball touching the casing slides on it, so the wall friction is mobilised
/// in one direction (+z on the balls) along the whole column. The mobilisation is measured, not assumed:
/// the casing's axial load |F_z| against mu_w times its normal load.
///
/// What is measured, per step, over the creeping interval:
///  - sigma(z): axial stress across the plane z, from the contact forces. Splitting the balls by their
///    centres into those below and above the plane, the axial force the upper set puts on the lower is
///    F(z) = sum over touching pairs (i below, j above) of the z component of the contact force on i
///    (normal and tangential parts, recomputed from the positions and the stored shear history:
///    f = kn overlap n - ks shear, the contact law without dashpots). Then sigma(z) = -F(z) / (pi R^2).
///    The lower set is also loaded by the bottom cover and the casing, and feels local damping and
///    inertia; both vanish for a quasi-static creep, so sigma(z) is the mean axial stress of the section.
///  - p_w(z): casing pressure per bin (PressMeasurements: normal force on the casing in the bin / 2 pi R dz).
///  - K = p_w / sigma at the bin centres, averaged over the interior bins (Janssen's ratio of radial to
///    axial stress at the wall).
/// Janssen's slice balance with fully mobilised wall friction tau = mu_w p_w = mu_w K sigma:
///    pi R^2 d sigma / dz = 2 pi R tau   =>   sigma(z) = sigma_top exp(-4 mu_w K (z_top - z) / D),
/// so ln sigma is linear in z with slope lambda = 4 mu_w K / D. The test fits lambda to the measured
/// ln sigma(z) and compares it with 4 mu_w K / D. Tolerance 15 %: in a column only 5.7 balls wide the
/// balls layer against the casing, so K of single 10 mm bins scatters by about +-20 % around its mean,
/// and the fit carries the noise of 0.3 s of creep (measured on this build: ratio 1.027, K = 0.73).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "core/time_step.hpp"
#include "physics/fill.hpp"
#include "physics/press_measurements.hpp"
#include "physics/servo_controller.hpp"
#include "physics/simulation.hpp"

using namespace pressdem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 0.0035;     ///< m (Table 1 of the paper)
constexpr double kDensity = 500.0;     ///< kg/m^3
constexpr double kStiffness = 2000.0;  ///< N/m
constexpr double kWallFriction = 0.1;  ///< mu_w, Table 1
constexpr double kCasingRadius = 0.020;
constexpr double kFillHeight = 0.230;
constexpr int kBalls = 480;
enum WallIndex { kCasing = 0, kBottom = 1, kTop = 2 };

/// Axial stress (Pa, compressive > 0) across each plane z: see the file comment.
void add_plane_stress(const Simulation& sim, const std::vector<double>& planes, std::vector<double>& sum) {
  const ParticleStore& p = sim.particles();
  const NeighbourList& nl = sim.neighbours();
  const LinearContactLaw law{sim.config().particle_contact};
  const double area = kPi * kCasingRadius * kCasingRadius;
  for (std::size_t i = 0; i + 1 < nl.row_offset.size(); ++i) {
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
      const std::uint32_t j = nl.partner[e];
      const Vec3 d = p.position[i] - p.position[j];
      const double dist = d.norm();
      const double overlap = p.radius[i] + p.radius[j] - dist;
      if (overlap <= 0.0) continue;
      const Vec3 n = d / dist;
      const double fz = (law.kn * overlap * n - law.ks * nl.shear[e]).z();  // on i, from j
      const double zi = p.position[i].z(), zj = p.position[j].z();
      for (std::size_t k = 0; k < planes.size(); ++k) {
        if (zi < planes[k] && zj >= planes[k]) sum[k] -= fz / area;       // i below, j above
        else if (zj < planes[k] && zi >= planes[k]) sum[k] += fz / area;  // j below: it gets -f
      }
    }
  }
}

}  // namespace

TEST_CASE("Janssen: the axial stress of a creeping column decays as exp(-4 mu_w K x / D)",
          "[physics][measure][janssen]") {
  omp_set_num_threads(1);
  std::vector<Wall> walls(3);
  walls[kCasing].shape = Casing{kCasingRadius, -0.05, 0.30};
  walls[kBottom].shape = AnnularDisc{0.0, 0.0, kCasingRadius, +1};  // full disc (r_in 0)
  walls[kTop].shape = AnnularDisc{kFillHeight, 0.0, kCasingRadius, -1};
  ParticleStore particles;
  RandomFill fill;
  fill.region = AnnulusRegion{0.0, kCasingRadius, 0.0, kFillHeight};
  fill.radius = kRadius;
  fill.count = kBalls;
  fill.seed = 11;
  REQUIRE(fill_random(fill, walls, kDensity, particles).placed == static_cast<std::size_t>(kBalls));

  SimulationConfig config;
  LinearContactLaw law;
  law.kn = kStiffness;
  law.ks = kStiffness;
  law.friction = kWallFriction;
  config.particle_contact = law;
  config.wall_contact = law;
  config.damping = DampingModel::local;
  config.local_damping = 0.14;
  config.gravity = Vec3::Zero();
  config.dt = kDefaultDtFraction * scene_critical_dt(config, particles, walls.size());
  // Without gravity the balls start at rest and the ledger's energy scale is zero: the onset error of
  // the piston's first contact (of the order of that contact's own energy) would trip the default
  // residual guard (0.05 of the scale) at step 12. The ledger is not what this test checks.
  config.guards.max_energy_residual = 1e3;
  Simulation sim(config, particles, walls);
  const double area = kPi * kCasingRadius * kCasingRadius;
  ServoSettings s;
  s.wall = kTop;
  s.target_pressure = 4000.0;
  s.area = area;
  s.direction = +1.0;
  s.stiffness = kStiffness;
  s.max_speed = 0.3;  // faster compaction of the loose fill (0.3 m/s is 1 % of the ball wave speed)
  ServoController servo(s, sim.config().skin, config.dt);
  sim.set_controller(&servo);
  sim.initialise();
  const double dt = config.dt;

  // 1. Compaction and settling against the fixed bottom.
  sim.run(static_cast<std::uint64_t>(std::llround(0.5 / dt)));
  servo.settings().max_speed = 0.1;
  sim.run(static_cast<std::uint64_t>(std::llround(0.2 / dt)));
  const double column_top = sim.walls()[kTop].motion.offset.z() + kFillHeight;

  // 2. Creep: the bottom retreats at 10 mm/s; 0.05 s to establish sliding, then 0.3 s measured.
  const double creep_speed = 0.010;
  sim.walls()[kBottom].motion.velocity = Vec3(0.0, 0.0, -creep_speed);
  sim.run(static_cast<std::uint64_t>(std::llround(0.05 / dt)));

  // Bins of 10 mm; the interior bins keep 3 ball diameters from both covers over the whole interval
  // (the column moves 3 mm meanwhile): the layering next to a flat cover makes its first layers special.
  const double bin = 0.010;
  MeasurementSettings ms;
  ms.window_steps = static_cast<std::uint64_t>(std::llround(0.3 / dt));
  ms.bins = AxialBins{0.0, std::ceil(column_top / bin) * bin, bin};
  ms.casing_pressure = true;
  ms.casing_wall = kCasing;
  ms.casing_radius = kCasingRadius;
  ms.cover_walls = {kTop, kBottom};
  ms.cover_areas = {area, area};
  PressMeasurements meas(ms);
  sim.set_observer(&meas);
  meas.start(sim);
  const double bottom_start = sim.walls()[kBottom].motion.offset.z();
  const double margin = 6.0 * kRadius;
  std::vector<int> interior;
  std::vector<double> planes;
  const std::vector<double> edges = ms.bins.edges();
  for (int b = 0; b < ms.bins.count(); ++b) {
    const double lo = edges[b], hi = edges[b + 1];
    if (lo >= margin && hi <= column_top - creep_speed * 0.3 - margin) {
      interior.push_back(b);
      planes.push_back(0.5 * (lo + hi));
    }
  }
  REQUIRE(interior.size() >= 6);
  std::vector<double> sigma_sum(planes.size(), 0.0);
  double casing_axial = 0.0, casing_normal = 0.0;
  std::uint64_t steps = 0;
  for (bool closed = false; !closed;) {
    sim.step();
    ++steps;
    add_plane_stress(sim, planes, sigma_sum);
    casing_axial += sim.wall_loads()[kCasing].force.z();
    casing_normal += sim.wall_loads()[kCasing].normal_force;
    closed = meas.after_step(sim);
  }
  REQUIRE(meas.windows().size() == 1);
  const WindowResult& w = meas.windows().front();
  REQUIRE(w.step_end - w.step_begin == steps);

  std::vector<double> sigma(planes.size()), K(planes.size());
  double K_mean = 0.0;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    sigma[k] = sigma_sum[k] / static_cast<double>(steps);
    K[k] = w.casing_pressure[interior[k]] / sigma[k];
    K_mean += K[k] / static_cast<double>(planes.size());
  }
  // Least-squares slope of ln sigma against z.
  double zm = 0.0, lm = 0.0;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    zm += planes[k] / planes.size();
    lm += std::log(sigma[k]) / planes.size();
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    sxy += (planes[k] - zm) * (std::log(sigma[k]) - lm);
    sxx += (planes[k] - zm) * (planes[k] - zm);
  }
  const double lambda_fit = sxy / sxx;
  const double diameter = 2.0 * kCasingRadius;
  const double lambda_janssen = 4.0 * kWallFriction * K_mean / diameter;
  // Mobilised wall friction: the casing's axial load (on the wall: -z when the balls creep down) over
  // mu_w times its normal load; 1 = every casing contact slides axially.
  const double mobilised = -casing_axial / (kWallFriction * casing_normal);
  const double p_top = w.cover_pressure[0], p_bottom = w.cover_pressure[1];

  std::ostringstream table;
  table << std::setprecision(6);
  for (std::size_t k = 0; k < planes.size(); ++k)
    table << "  z " << planes[k] << " m: sigma " << sigma[k] << " Pa, casing " << w.casing_pressure[interior[k]]
          << " Pa, K " << K[k] << "\n";
  INFO(std::setprecision(6) << "column top " << column_top << " m, bottom moved " << bottom_start << " -> "
                            << sim.walls()[kBottom].motion.offset.z() << " m; piston " << p_top << " Pa, bottom "
                            << p_bottom << " Pa; mobilised wall friction " << mobilised << "; K mean " << K_mean
                            << "; lambda fit " << lambda_fit << " 1/m, Janssen 4 mu_w K / D " << lambda_janssen
                            << " 1/m (ratio " << lambda_fit / lambda_janssen << ")\n"
                            << table.str());
  // Preconditions of Janssen's analysis: wall friction fully mobilised (within 10 %), and the column in
  // equilibrium: (p_top - p_bottom) A equals the casing's axial friction within 5 %.
  CHECK(mobilised > 0.9);
  CHECK(std::abs((p_top - p_bottom) * area / (-casing_axial / steps) - 1.0) < 0.05);
  // The stress decays from the piston down: sigma(z) rises with z.
  CHECK(sigma.front() < sigma.back());
  // Expected: lambda = 4 mu_w K / D (Janssen), tolerance 15 %.
  CHECK(std::abs(lambda_fit / lambda_janssen - 1.0) < 0.15);
}
