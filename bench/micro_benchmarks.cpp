/// Google Benchmark micro-benchmarks: neighbour-list build and one full time step on the bed.
#include <benchmark/benchmark.h>

#include "bench/bed_scene.hpp"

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

}  // namespace

BENCHMARK_MAIN();
