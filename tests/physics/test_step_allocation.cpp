/// The step loop allocates no memory once its buffers have reached their sizes (issue 6: "no
/// allocation in the step loop"), list rebuilds and re-sorts by cell included. Every operator new of
/// this executable is counted; a gas of balls bouncing in a box with a small skin rebuilds its list
/// every few steps and is re-sorted every 100. Before the list build kept its scratch buffers and
/// the re-sort permuted in place, the 1000 counted steps allocated 1857 times (without re-sorts).
#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "ball_scene.hpp"

namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};

void* allocate(std::size_t size, std::size_t alignment) {
  if (counting) ++allocations;
  const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
  if (void* p = alignment <= alignof(std::max_align_t) ? std::malloc(size ? size : 1)
                                                       : std::aligned_alloc(alignment, rounded ? rounded : alignment))
    return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return allocate(size, alignof(std::max_align_t)); }
void* operator new(std::size_t size, std::align_val_t a) { return allocate(size, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace pressdem;
using namespace pressdem::test;

namespace {

/// 8 x 8 x 8 reference balls at 1.3 diameters, random speeds up to 0.5 m/s, in a 72.8 mm box of six
/// planes, no gravity, no damping (a steady state: the list's sizes stop growing); skin 0.2 mm,
/// so the list is rebuilt every few steps; re-sorted by cell every 100 steps.
Simulation gas() {
  SimulationConfig config = base_config(0.3);
  config.dt = 2e-5;
  config.skin = 0.0002;
  config.resort_every_steps = 100;
  const int n = 8;
  const double spacing = 1.3 * 2 * kRadius, box = spacing * n;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.29, 0.29);
  ParticleStore p;
  for (int iz = 0; iz < n; ++iz)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix)
        p.add(spacing * Vec3(ix + 0.5, iy + 0.5, iz + 0.5), Vec3(u(rng), u(rng), u(rng)), kRadius, kDensity);
  return Simulation(config, p, box_walls(box, box, box));
}

}  // namespace

TEST_CASE("the step loop allocates nothing once warm, list rebuilds and re-sorts included", "[physics][speed]") {
  omp_set_num_threads(2);
  Simulation sim = gas();
  sim.initialise();
  sim.run(2000);  // the buffers reach their sizes
  const std::size_t rebuilds = sim.neighbours().rebuild_count();
  allocations = 0;
  counting = true;
  sim.run(1000);
  counting = false;
  INFO("list rebuilds in the counted steps: " << sim.neighbours().rebuild_count() - rebuilds);
  CHECK(sim.neighbours().rebuild_count() - rebuilds >= 20);
  CHECK(allocations == 0);
}
