/// The Highway lane helpers of the SIMD kernels (physics/flat_lanes.hpp, physics/gather_lanes.hpp)
/// against plain loops, for every lane position of the build's vector width N: the spread of
/// per-ball values over the flat components and its transpose, the repeat of a constant vector, the
/// gathers and the near-ball window of x, y, z, the compress of selected lanes, the lane sums and
/// maxima (NaN passed over) and the squared distance's rounding.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "core/vec3.hpp"
#include "physics/gather_lanes.hpp"

using namespace pressdem;
using namespace pressdem::lanes;

namespace {

const std::size_t N = hn::Lanes(Doubles());

std::vector<double> lanes_of(DoubleVec v) {
  std::vector<double> out(N);
  hn::StoreU(v, Doubles(), out.data());
  return out;
}

/// 3 N distinct values, item after item: component c of item i is 100 i + c + 0.5.
std::vector<double> numbered_xyz(std::size_t items) {
  std::vector<double> xyz(3 * items);
  for (std::size_t i = 0; i < items; ++i)
    for (int c = 0; c < 3; ++c) xyz[3 * i + c] = 100.0 * static_cast<double>(i) + c + 0.5;
  return xyz;
}

Uint32Vec indices(const std::vector<std::uint32_t>& from) { return hn::LoadU(Uint32s(), from.data()); }

}  // namespace

TEST_CASE("spread gives every flat component lane the value of its ball", "[unit][simd]") {
  std::vector<double> per_ball(N);
  for (std::size_t k = 0; k < N; ++k) per_ball[k] = 10.0 + static_cast<double>(k);
  const Flat<> spread = Spreader<>()(hn::LoadU(Doubles(), per_ball.data()));
  for (int p = 0; p < 3; ++p) {
    const std::vector<double> got = lanes_of(spread.part[p]);
    for (std::size_t j = 0; j < N; ++j) {
      CAPTURE(N, p, j);
      REQUIRE(got[j] == per_ball[(p * N + j) / 3]);
    }
  }
}

TEST_CASE("repeat gives every flat component lane its component of the vector", "[unit][simd]") {
  const double v[3] = {1.5, -2.5, 3.25};
  const Flat<> repeated = repeat(v);
  for (int p = 0; p < 3; ++p) {
    const std::vector<double> got = lanes_of(repeated.part[p]);
    for (std::size_t j = 0; j < N; ++j) {
      CAPTURE(N, p, j);
      REQUIRE(got[j] == v[(p * N + j) % 3]);
    }
  }
}

TEST_CASE("ComponentSorter gives the x, y and z of every ball from its flat components", "[unit][simd]") {
  const std::vector<double> xyz = numbered_xyz(N);
  const Flat<> flat = load_flat(xyz.data());
  const ComponentSorter sort;
  for (int c = 0; c < 3; ++c) {
    const std::vector<double> got = lanes_of(sort.component(flat, c));
    for (std::size_t k = 0; k < N; ++k) {
      CAPTURE(N, c, k);
      REQUIRE(got[k] == xyz[3 * k + c]);
    }
  }
}

TEST_CASE("xyz_of and value_of read the x, y, z and value of any item in every lane", "[unit][simd]") {
  const std::size_t items = 3 * N + 5;
  const std::vector<double> xyz = numbered_xyz(items);
  for (std::size_t shift = 0; shift < items; ++shift) {
    std::vector<std::uint32_t> item(N);
    for (std::size_t k = 0; k < N; ++k) item[k] = static_cast<std::uint32_t>((shift + 7 * k) % items);  // the last item too
    const Xyz got = xyz_of(xyz.data(), indices(item));
    const std::vector<double> x = lanes_of(got.x), y = lanes_of(got.y), z = lanes_of(got.z);
    const std::vector<double> value = lanes_of(value_of(xyz.data(), indices(item)));
    for (std::size_t k = 0; k < N; ++k) {
      CAPTURE(N, shift, k);
      REQUIRE(x[k] == xyz[3 * item[k]]);
      REQUIRE(y[k] == xyz[3 * item[k] + 1]);
      REQUIRE(z[k] == xyz[3 * item[k] + 2]);
      REQUIRE(value[k] == xyz[item[k]]);
    }
  }
}

TEST_CASE("NearBalls takes lanes within N balls above lane 0's and gives their values", "[unit][simd]") {
  const std::size_t balls = 2 * N + 1;
  const std::vector<double> xyz = numbered_xyz(balls);
  for (std::size_t first = 0; first + N <= balls; ++first)
    for (std::size_t top = 0; top < N; ++top) {  // lane k: ball first + min(k, top), the last lane first + top
      std::vector<std::uint32_t> ball(N);
      for (std::size_t k = 0; k < N; ++k) ball[k] = static_cast<std::uint32_t>(first + std::min(k, top));
      ball[N - 1] = static_cast<std::uint32_t>(first + top);
      NearBalls near;
      REQUIRE(NearBalls::of(indices(ball), balls, near));
      const Xyz got = near.xyz(xyz.data());
      const std::vector<double> x = lanes_of(got.x), y = lanes_of(got.y), z = lanes_of(got.z);
      const std::vector<double> value = lanes_of(near.value(xyz.data()));
      for (std::size_t k = 0; k < N; ++k) {
        CAPTURE(N, first, top, k);
        REQUIRE(x[k] == xyz[3 * ball[k]]);
        REQUIRE(y[k] == xyz[3 * ball[k] + 1]);
        REQUIRE(z[k] == xyz[3 * ball[k] + 2]);
        REQUIRE(value[k] == xyz[ball[k]]);
      }
    }
  NearBalls near;
  std::vector<std::uint32_t> ball(N, 1);
  SECTION("a lane N balls above lane 0's does not qualify") {
    if (N > 1) {  // one lane is lane 0 itself
      ball[N - 1] = static_cast<std::uint32_t>(1 + N);
      REQUIRE_FALSE(NearBalls::of(indices(ball), balls, near));
    }
  }
  SECTION("a lane below lane 0's does not qualify") {
    if (N > 1) {
      ball[N - 1] = 0;
      REQUIRE_FALSE(NearBalls::of(indices(ball), balls, near));
    }
  }
  SECTION("a window past the last ball does not qualify") {
    std::fill(ball.begin(), ball.end(), static_cast<std::uint32_t>(balls - N + 1));
    REQUIRE_FALSE(NearBalls::of(indices(ball), balls, near));
  }
}

TEST_CASE("compress_to stores the selected lanes in order, for every mask", "[unit][simd]") {
  std::vector<double> value(N);
  std::vector<std::uint32_t> id(N);
  for (std::size_t k = 0; k < N; ++k) {
    value[k] = 0.25 + static_cast<double>(k);
    id[k] = 1000u + static_cast<std::uint32_t>(k);
  }
  for (unsigned mask = 0; mask < (1u << N); ++mask) {
    std::vector<double> moved(N, -1.0);
    std::vector<std::uint32_t> moved_id(N, 0);
    compress_to(Doubles(), moved.data(), mask, hn::LoadU(Doubles(), value.data()));
    compress_to(Uint32s(), moved_id.data(), mask, indices(id));
    std::size_t to = 0;
    for (std::size_t k = 0; k < N; ++k)
      if (mask >> k & 1u) {
        CAPTURE(N, mask, k);
        REQUIRE(moved[to] == value[k]);
        REQUIRE(moved_id[to] == id[k]);
        ++to;
      }
  }
}

TEST_CASE("mask_bits gives bit k for lane k", "[unit][simd]") {
  for (std::size_t k = 0; k < N; ++k) {
    std::vector<double> value(N, 0.0);
    value[k] = 1.0;
    const unsigned bits = mask_bits(Doubles(), hn::Gt(hn::LoadU(Doubles(), value.data()), hn::Zero(Doubles())));
    REQUIRE(bits == 1u << k);
  }
}

TEST_CASE("the lane sums and maxima take the lanes in order and pass a NaN over", "[unit][simd]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < N; ++k) {
    std::vector<double> value(N), most(N, 2.0);
    double sum = 0.0;
    for (std::size_t j = 0; j < N; ++j) {
      value[j] = 0.1 * static_cast<double>(j + 1);
      sum += value[j];
    }
    CAPTURE(N, k);
    REQUIRE(sum_of_lanes(hn::LoadU(Doubles(), value.data())) == sum);
    value[k] = nan;
    double largest = 0.0;  // of the other lanes and 0
    for (std::size_t j = 0; j < N; ++j)
      if (j != k) largest = std::max(largest, value[j]);
    REQUIRE(largest_of_lanes(hn::LoadU(Doubles(), value.data())) == largest);
    // keep_larger: a NaN value leaves the running maximum, a larger one replaces it.
    value[k] = nan;
    const std::vector<double> kept = lanes_of(keep_larger(hn::LoadU(Doubles(), most.data()), hn::LoadU(Doubles(), value.data())));
    REQUIRE(kept[k] == 2.0);
    value[k] = 3.0;
    REQUIRE(lanes_of(keep_larger(hn::LoadU(Doubles(), most.data()), hn::LoadU(Doubles(), value.data())))[k] == 3.0);
  }
}

TEST_CASE("squared_distance rounds as Vec3::squaredNorm, fused_squared_norm as a plain sum from 0",
          "[unit][simd]") {
  // Components whose squares carry low bits that a fused sum keeps and a rounded one drops.
  std::vector<double> dx(N), dy(N), dz(N);
  for (std::size_t k = 0; k < N; ++k) {
    dx[k] = 1.0 + std::ldexp(1.0, -30) * static_cast<double>(k + 1);
    dy[k] = 3.0 - std::ldexp(1.0, -29) * static_cast<double>(k + 3);
    dz[k] = 0.7 + std::ldexp(1.0, -28) * static_cast<double>(2 * k + 1);
  }
  const Doubles d;
  const std::vector<double> got =
      lanes_of(squared_distance(hn::LoadU(d, dx.data()), hn::LoadU(d, dy.data()), hn::LoadU(d, dz.data())));
  const std::vector<double> fused =
      lanes_of(fused_squared_norm(hn::LoadU(d, dx.data()), hn::LoadU(d, dy.data()), hn::LoadU(d, dz.data())));
  for (std::size_t k = 0; k < N; ++k) {
    CAPTURE(N, k);
    REQUIRE(got[k] == Vec3(dx[k], dy[k], dz[k]).squaredNorm());
    double plain = 0.0;
    const double c[3] = {dx[k], dy[k], dz[k]};
    for (double v : c) plain += v * v;
    REQUIRE(fused[k] == plain);
  }
}
