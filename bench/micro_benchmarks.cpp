/// Google Benchmark micro-benchmarks: neighbour-list build and one full time step on the bed, and the
/// contact law alone on 64 bed-like contacts, as a vectorised batch (the pair loop's kernel) and one
/// contact at a time (the wall loop's call); the worm's contact query on points where the press's
/// balls meet it; and the machine's own gain from a second thread, on a
/// streaming loop and on the batch kernel, and the price of one cache line moving between the two
/// cores, to read the engine's 1-to-2-thread speed-up against.
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "bench/bed_scene.hpp"
#include "geometry/worm.hpp"
#include "physics/pair_batch.hpp"

namespace {

void neighbour_build(benchmark::State& state) {
  using namespace pressdem;
  bench::Bed bed = bench::make_bed(20, 20, static_cast<int>(state.range(0)));
  NeighbourList list(bed.config.skin);
  for (auto _ : state) {
    list.build(bed.particles);
    benchmark::DoNotOptimize(list.pair_count());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(bed.particles.size()));
}
BENCHMARK(neighbour_build)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

void time_step(benchmark::State& state) {
  using namespace pressdem;
  bench::Bed bed = bench::make_bed(20, 20, static_cast<int>(state.range(0)));
  Simulation sim(bed.config, std::move(bed.particles), std::move(bed.walls));
  sim.initialise();
  sim.run(50);
  for (auto _ : state) sim.step();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(sim.particles().size()));
}
BENCHMARK(time_step)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

/// 64 contacts like the bed's: 7 mm balls at 6.99 mm, random normals, slow relative motion, a
/// small shear history (some lanes sticking, some sliding); fixed seed.
pressdem::PairBatch bed_like_batch() {
  using namespace pressdem;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PairBatch b;
  for (int k = 0; k < PairBatch::kSize; ++k) {
    const Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Vec3 d = 0.00699 * n, v = 1e-3 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 wi = 0.1 * Vec3(u(rng), u(rng), u(rng)), wj = 0.1 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 shear = (k % 4 == 0 ? 1e-4 : 1e-7) * Vec3(u(rng), u(rng), u(rng));
    b.dx[k] = d.x(), b.dy[k] = d.y(), b.dz[k] = d.z();
    b.ri[k] = b.rj[k] = 0.0035;
    b.vx[k] = v.x(), b.vy[k] = v.y(), b.vz[k] = v.z();
    b.wix[k] = wi.x(), b.wiy[k] = wi.y(), b.wiz[k] = wi.z();
    b.wjx[k] = wj.x(), b.wjy[k] = wj.y(), b.wjz[k] = wj.z();
    b.meff[k] = 4.5e-5;
    b.sx[k] = shear.x(), b.sy[k] = shear.y(), b.sz[k] = shear.z();
  }
  b.count = PairBatch::kSize;
  return b;
}

const pressdem::LinearContactLaw bed_law{2000.0, 2000.0, 0.1, 0.0, false};

/// The batch kernel; the shear history is reset every iteration (3 x 64 copies included).
void pair_batch_law(benchmark::State& state) {
  using namespace pressdem;
  const PairBatch start = bed_like_batch();
  PairBatch b = start;
  for (auto _ : state) {
    b.sx = start.sx, b.sy = start.sy, b.sz = start.sz;
    b.evaluate<false>(bed_law, 1e-5);
    benchmark::DoNotOptimize(b.fx.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * PairBatch::kSize);
}
/// On 1 thread, and on 2 at once, each on its own batch (L1-resident): the compute ceiling of the
/// speed-up from 1 to 2 threads. Items per second are summed over the threads.
BENCHMARK(pair_batch_law)->Threads(1)->Threads(2)->UseRealTime();

/// Streaming triad a = b + 0.5 c + 1e-9 a over three arrays of range(0) MiB in all, split evenly
/// between the threads (each streams its own share): 32 bytes per element, three read and one
/// written. 6 MiB is about the 20x20x50 bed's per-step data, 300 MiB the 1e6 bed's. Bytes per
/// second are summed over the threads: the bandwidth ceiling of the speed-up from 1 to 2 threads.
void stream_triad(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0)) * 1024 * 1024 / (3 * sizeof(double)) /
                        static_cast<std::size_t>(state.threads());
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 3.0);
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i] + 1e-9 * a[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(n * 4 * sizeof(double)));
}
BENCHMARK(stream_triad)->Arg(6)->Arg(300)->Threads(1)->Threads(2)->UseRealTime();

/// One cache line handed back and forth between two threads (an atomic counter each thread bumps in
/// turn): what a ball's data cost when they change core between two phases of the step. Both threads
/// run the same fixed iteration count; the real time reported per iteration (wall time over both
/// threads' iterations) is one hand-over, half a round trip.
/// Each thread is bound to a core of its own (cores 0 and 1): a process started with OMP_PROC_BIND
/// set is bound to one core, which the two spinning threads would share, every hand-over waiting for
/// the scheduler. Where a core is not allowed the thread stays where it was (both threads must run
/// the loop: the other one waits for each turn).
void cache_line_round_trip(benchmark::State& state) {
  alignas(64) static std::atomic<std::int64_t> turn{0};
  const std::int64_t me = state.thread_index();
  cpu_set_t own;
  CPU_ZERO(&own);
  CPU_SET(static_cast<int>(me), &own);
  pthread_setaffinity_np(pthread_self(), sizeof own, &own);
  if (me == 0) turn.store(0);  // before the threads' common start; thread 1 waits for 1 at first, which no finished run leaves
  std::int64_t k = 0;
  for (auto _ : state) {
    while (turn.load(std::memory_order_acquire) != 2 * k + me) {
    }
    turn.store(2 * k + me + 1, std::memory_order_release);
    ++k;
  }
}
BENCHMARK(cache_line_round_trip)->Threads(2)->Iterations(200000)->UseRealTime();

/// The same contacts through LinearContactLaw::evaluate one at a time (kinematics as the batch
/// derives them): against pair_batch_law, what batching gains (the wall loop batches its contacts
/// too, physics/wall_batch.hpp).
void scalar_contact_law(benchmark::State& state) {
  using namespace pressdem;
  const PairBatch b = bed_like_batch();
  std::vector<ContactKinematics> contacts;
  std::vector<Vec3> start;
  for (int k = 0; k < b.count; ++k) {
    const Vec3 d(b.dx[k], b.dy[k], b.dz[k]);
    const double dist = d.norm(), overlap = b.ri[k] + b.rj[k] - dist;
    const Vec3 n = d / dist;
    const double ai = b.ri[k] - 0.5 * overlap, aj = b.rj[k] - 0.5 * overlap;
    const Vec3 w = ai * Vec3(b.wix[k], b.wiy[k], b.wiz[k]) + aj * Vec3(b.wjx[k], b.wjy[k], b.wjz[k]);
    contacts.push_back({n, overlap, Vec3(b.vx[k], b.vy[k], b.vz[k]) - w.cross(n), b.meff[k]});
    start.emplace_back(b.sx[k], b.sy[k], b.sz[k]);
  }
  std::vector<Vec3> shear = start;
  for (auto _ : state) {
    shear = start;
    Vec3 total = Vec3::Zero();
    for (std::size_t k = 0; k < contacts.size(); ++k) total += bed_law.evaluate(contacts[k], shear[k], 1e-5).force;
    benchmark::DoNotOptimize(total);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(contacts.size()));
}
BENCHMARK(scalar_contact_law);

/// Worm::contacts of the 2 mm press's worm (configs/press_2mm.yaml: one section, pitch 50 mm, 90 deg
/// thick, left-handed) for ball centres as the wall loop asks it: 4096 points of the channel between
/// 0 and 1.5 mm from the surface (a ball's radius and the skin), reach 1 mm (the radius): most
/// touch one face, some none. Items: queries.
void worm_query(benchmark::State& state) {
  using namespace pressdem;
  WormSpec spec;
  spec.tip_radius = 0.030;
  WormSection section;
  section.length = 0.300;
  section.pitch = 0.050;
  section.thickness_angle = std::numbers::pi / 2.0;
  section.root_radius = 0.015;
  section.hand = -1;
  spec.sections.push_back(section);
  const Worm worm(spec);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> radius(0.016, 0.029), angle(-std::numbers::pi, std::numbers::pi),
      height(0.002, 0.298);
  std::vector<Vec3> points;
  while (points.size() < 4096) {
    const double r = radius(rng), a = angle(rng);
    const Vec3 p(r * std::cos(a), r * std::sin(a), height(rng));
    const double d = worm.closest(p).distance;
    if (d > 0.0 && d < 0.0015) points.push_back(p);
  }
  SurfacePoint found[4];
  for (auto _ : state) {
    int contacts = 0;
    for (const Vec3& p : points) contacts += worm.contacts(p, 0.001, found);
    benchmark::DoNotOptimize(contacts);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
}
BENCHMARK(worm_query);

}  // namespace

BENCHMARK_MAIN();
