// The AVX2 four-lane helpers (physics/four_lanes.hpp) against the plain code they stand in for, bit
// for bit. Built only where the target has AVX2 but not AVX-512 (tests/physics/CMakeLists.txt), the
// only targets whose step loops use them.
#include <catch2/catch.hpp>

#include <array>
#include <random>
#include <vector>

#include "core/vec3.hpp"
#include "physics/four_lanes.hpp"

using namespace pressdem;

namespace {
std::array<double, 4> lanes_of(__m256d v) {
  std::array<double, 4> out;
  _mm256_storeu_pd(out.data(), v);
  return out;
}
}  // namespace

TEST_CASE("four-lane squared distance rounds as Vec3::squaredNorm", "[unit][simd]") {
  // 100 000 random differences of positions in a 0.1 m box. A fully fused form
  // (fma(dz, dz, fma(dy, dy, dx dx))) differs from squaredNorm in about one lane in ten, so a
  // change of the rounding would show.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 0.1);
  int differing = 0;
  for (int k = 0; k < 25000; ++k) {
    std::array<Vec3, 4> d;
    for (Vec3& v : d) v = Vec3(u(rng), u(rng), u(rng)) - Vec3(u(rng), u(rng), u(rng));
    const auto got = lanes_of(four::squared_norm(_mm256_setr_pd(d[0].x(), d[1].x(), d[2].x(), d[3].x()),
                                                 _mm256_setr_pd(d[0].y(), d[1].y(), d[2].y(), d[3].y()),
                                                 _mm256_setr_pd(d[0].z(), d[1].z(), d[2].z(), d[3].z())));
    for (int lane = 0; lane < 4; ++lane) differing += got[lane] != d[lane].squaredNorm();
  }
  CHECK(differing == 0);
}

TEST_CASE("four-lane compress moves the selected lanes to the front in order", "[unit][simd]") {
  const __m256d values = _mm256_setr_pd(10.0, 11.0, 12.0, 13.0);
  const __m128i ids = _mm_setr_epi32(20, 21, 22, 23);
  for (unsigned mask = 0; mask < 16; ++mask) {
    CAPTURE(mask);
    std::array<double, 4> moved{};
    std::array<std::uint32_t, 4> moved_ids{};
    four::compress_store(moved.data(), mask, values);
    four::compress_store(moved_ids.data(), mask, ids);
    int to = 0;
    for (int lane = 0; lane < 4; ++lane)
      if (mask >> lane & 1u) {
        CHECK(moved[to] == 10.0 + lane);
        CHECK(moved_ids[to] == 20u + static_cast<unsigned>(lane));
        ++to;
      }
  }
}

TEST_CASE("four-lane loads give the stored components", "[unit][simd]") {
  // Seven balls' x, y, z (21 doubles); ball 6 is the last, so its load reads the array's last three.
  std::vector<double> xyz(21);
  for (std::size_t k = 0; k < xyz.size(); ++k) xyz[k] = 0.5 + static_cast<double>(k);
  const std::uint32_t balls[4] = {6, 0, 3, 6};
  const four::Xyz got = four::xyz_of(xyz.data(), balls);
  const auto x = lanes_of(got.x), y = lanes_of(got.y), z = lanes_of(got.z);
  for (int lane = 0; lane < 4; ++lane) {
    CAPTURE(lane);
    CHECK(x[lane] == xyz[3 * balls[lane]]);
    CHECK(y[lane] == xyz[3 * balls[lane] + 1]);
    CHECK(z[lane] == xyz[3 * balls[lane] + 2]);
  }
  // Four balls as they lie (x0 y0 z0 x1 | ...), sorted by component, and a per-ball value spread.
  const four::Flat flat = four::load(xyz.data() + 3);  // balls 1 .. 4
  const four::Xyz sorted = four::by_component(flat);
  const auto sx = lanes_of(sorted.x), sy = lanes_of(sorted.y), sz = lanes_of(sorted.z);
  for (int ball = 0; ball < 4; ++ball) {
    CAPTURE(ball);
    CHECK(sx[ball] == xyz[3 * (ball + 1)]);
    CHECK(sy[ball] == xyz[3 * (ball + 1) + 1]);
    CHECK(sz[ball] == xyz[3 * (ball + 1) + 2]);
  }
  const four::Flat spread = four::spread(_mm256_setr_pd(1.0, 2.0, 3.0, 4.0));
  for (int component = 0; component < 12; ++component) {
    CAPTURE(component);
    CHECK(lanes_of(spread.part[component / 4])[component % 4] == 1.0 + component / 3);
  }
}
