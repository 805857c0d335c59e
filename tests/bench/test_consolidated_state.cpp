/// The benchmarks' consolidated state (bench/consolidated_state.hpp): computed once, then read from
/// its cache bit for bit; a cache of another scene text or a damaged file is computed again.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "bench/consolidated_state.hpp"

using namespace pressdem;
namespace fs = std::filesystem;

namespace {

constexpr double kSeconds = 0.01;  ///< of configs/tiny_press.yaml: 309 steps

bool same_balls(const SimulationState& a, const SimulationState& b) {
  if (a.step != b.step || a.particles.size() != b.particles.size()) return false;
  for (std::size_t i = 0; i < a.particles.size(); ++i)
    if (a.particles.position[i] != b.particles.position[i] || a.particles.velocity[i] != b.particles.velocity[i] ||
        a.particles.omega[i] != b.particles.omega[i])
      return false;
  return a.wall_motion.size() == b.wall_motion.size() && a.wall_motion.back().offset == b.wall_motion.back().offset;
}

}  // namespace

TEST_CASE("the consolidated state is computed once and then read from its cache", "[bench]") {
  const fs::path folder = fs::temp_directory_path() / ("pressdem_states_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  const Scene scene = read_scene("configs/tiny_press.yaml");
  const std::string path = bench::consolidated_state_path(folder.string(), scene, kSeconds);
  CHECK(path == folder.string() + "/tiny_press-consolidated-0.01s.bin");

  const RunState computed = bench::consolidated_state(scene, kSeconds, folder.string());
  REQUIRE(fs::exists(path));
  CHECK(computed.simulation.step == static_cast<std::uint64_t>(std::llround(kSeconds / scene.config.dt)));
  CHECK(computed.servos.size() == scene.servos.size());
  // The servo cover has moved: the state is that of the run, not the scene's start.
  CHECK(computed.simulation.wall_motion[scene.servos.front().wall].offset.z() != 0.0);

  const auto written = fs::last_write_time(path);
  const RunState cached = bench::consolidated_state(scene, kSeconds, folder.string());
  CHECK(same_balls(cached.simulation, computed.simulation));
  CHECK(fs::last_write_time(path) == written);  // read, not rewritten

  SECTION("another scene text: computed again") {
    const Scene other = parse_scene(scene.text + "\n# another text\n", scene.file);
    const RunState again = bench::consolidated_state(other, kSeconds, folder.string());
    CHECK(same_balls(again.simulation, computed.simulation));  // the same physics
    CHECK(read_checkpoint(path, bench::consolidated_shape(other)).simulation.step == computed.simulation.step);
    CHECK_THROWS(read_checkpoint(path, bench::consolidated_shape(scene)));  // now the cache of the other text
  }
  SECTION("a damaged cache: computed again and rewritten") {
    {
      std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(100);
      f.put('\x5a');
    }
    const RunState again = bench::consolidated_state(scene, kSeconds, folder.string());
    CHECK(same_balls(again.simulation, computed.simulation));
    CHECK_NOTHROW(read_checkpoint(path, bench::consolidated_shape(scene)));
  }
  fs::remove_all(folder);
}
