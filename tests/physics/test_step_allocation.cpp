/// The step loop allocates no memory once its buffers have reached their sizes (issue 6: "no
/// allocation in the step loop"), list rebuilds and re-sorts by cell included. Every operator new of
/// this executable is counted; a gas of balls bouncing in a box with a small skin rebuilds its list
/// every few steps and is re-sorted every 100. Before the list build kept its scratch buffers and
/// the re-sort permuted in place, the 1000 counted steps allocated 1857 times (without re-sorts).
#include <sys/resource.h>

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

// Every replaceable form of the global operator new and delete, so that no allocation of this
// executable is made by one allocator and freed by another (a sanitizer's allocator supplies the
// forms left out, and would see its blocks freed here with std::free).
void* operator new(std::size_t size) { return allocate(size, alignof(std::max_align_t)); }
void* operator new[](std::size_t size) { return allocate(size, alignof(std::max_align_t)); }
void* operator new(std::size_t size, std::align_val_t a) { return allocate(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocate(size, static_cast<std::size_t>(a)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size, alignof(std::max_align_t));
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocate(size, static_cast<std::size_t>(a));
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t& tag) noexcept {
  return operator new(size, a, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

using namespace pressdem;
using namespace pressdem::test;

namespace {

/// n x n x n reference balls on a cubic lattice of `spacing` diameters in a box of six planes that
/// holds the lattice exactly, each velocity component uniform in +-`speed` m/s (seed `seed`); no
/// gravity, no damping, friction 0.3; skin 0.2 mm, so the list is rebuilt every few steps or tens of
/// steps; re-sorted by cell every 100 steps.
Simulation lattice_in_box(int n, double spacing, double speed, unsigned seed) {
  SimulationConfig config = base_config(0.3);
  config.dt = 2e-5;
  config.skin = 0.0002;
  config.resort_every_steps = 100;
  const double pitch = spacing * 2 * kRadius, box = pitch * n;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-speed, speed);
  ParticleStore p;
  for (int iz = 0; iz < n; ++iz)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix)
        p.add(pitch * Vec3(ix + 0.5, iy + 0.5, iz + 0.5), Vec3(u(rng), u(rng), u(rng)), kRadius, kDensity);
  return Simulation(config, p, box_walls(box, box, box));
}

/// 8 x 8 x 8 balls at 1.3 diameters, speeds up to 0.5 m/s, in a 72.8 mm box (a steady state: the
/// list's sizes stop growing).
Simulation gas() { return lattice_in_box(8, 1.3, 0.29, 3); }

/// 10 x 10 x 10 balls overlapping by 0.1 % of the diameter, speeds up to 0.05 m/s: the pairs slip
/// and keep a shear history, and the list keeps its length within a few per cent (the lattice's next
/// neighbours, at 2.8 radii, stay out of reach).
Simulation dense_pack() { return lattice_in_box(10, 0.999, 0.029, 5); }

/// Pages this process faulted in so far (minor and major faults).
long page_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt + usage.ru_majflt;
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

TEST_CASE("a dense pack's step loop allocates nothing and faults no page of its own in after its first step", "[physics][speed]") {
  // The first list build makes room, its pages touched, for a list 1/16 longer and for the next
  // build's scratch, sized by the pairs that overlap (reserve_touched): before, the first rebuild in
  // the step loop allocated its scratch and faulted 622 pages in (the bed of bench/bed_throughput).
  omp_set_num_threads(2);
  Simulation sim = dense_pack();
  sim.initialise();
  sim.run(1);  // the first step's OpenMP teams and thread stacks
  const std::size_t rebuilds = sim.neighbours().rebuild_count(), entries = sim.neighbours().pair_count();
  allocations = 0;
  const long faults = page_faults();
  counting = true;
  sim.run(600);
  counting = false;
  const long faulted = page_faults() - faults;
  INFO("list rebuilds in the counted steps: " << sim.neighbours().rebuild_count() - rebuilds << ", entries "
                                              << entries << " -> " << sim.neighbours().pair_count());
  CHECK(sim.neighbours().rebuild_count() - rebuilds >= 5);
  CHECK(allocations == 0);
  // A stray fault now and then, at a step without a list build (1 run in about 10 here): the
  // kernel's own work on the process's pages, which no step's code can avoid. Under a sanitizer its
  // shadow memory is faulted in as the step first touches each page of ours: those faults are the
  // runtime's (TSan: 111 here), so only the allocation count is checked there.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  CHECK(faulted <= 3);
#else
  WARN("pages faulted in under the sanitizer (not checked): " << faulted);
#endif
}
