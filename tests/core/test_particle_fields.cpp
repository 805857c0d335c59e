/// The field manifest (core/particle_fields.hpp): an optional field holds no memory until enabled,
/// then moves with its ball at a re-sort and at a removal; memory counts follow the manifest.
#include <catch2/catch.hpp>

#include <vector>

#include "core/particle_fields.hpp"

using namespace pressdem;

namespace {
ParticleStore three_balls() {
  ParticleStore p;
  for (int i = 0; i < 3; ++i) p.add(Vec3(i, 0, 0), Vec3(0, i, 0), 0.001 * (i + 1), 1000.0);
  return p;
}
}  // namespace

static_assert(bytes_per_ball() == 5 * sizeof(Vec3) + 4 * sizeof(double) + 2 * sizeof(std::uint32_t) + sizeof(WallHistory));
static_assert(bytes_per_ball(OptionalField::insertion_time) == bytes_per_ball() + sizeof(double));

TEST_CASE("an optional field holds nothing until enabled, then moves with its ball", "[unit][fields]") {
  ParticleStore p = three_balls();
  CHECK(p.insertion_time.capacity() == 0);
  CHECK_FALSE(p.holds(OptionalField::insertion_time));
  ParticleStore sized;
  sized.reserve(1000);
  CHECK(sized.insertion_time.capacity() == 0);
  CHECK(sized.memory_bytes() == 1000 * bytes_per_ball());

  p.enable(OptionalField::insertion_time);
  REQUIRE(p.insertion_time.size() == 3);
  CHECK(p.insertion_time[2] == 0.0);
  for (int i = 0; i < 3; ++i) p.insertion_time[i] = 10.0 + i;  // id i inserted at 10 + i s
  p.add(Vec3(3, 0, 0), Vec3::Zero(), 0.004, 1000.0);
  CHECK(p.insertion_time[3] == 0.0);
  const std::vector<std::uint32_t> order = {3, 1, 0, 2};
  p.permute(order);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(p.id[k] == order[k]);
    CHECK(p.radius[k] == 0.001 * (order[k] + 1));
    CHECK(p.insertion_time[k] == (order[k] == 3 ? 0.0 : 10.0 + order[k]));
    CHECK(p.index_of_id[order[k]] == k);
  }
  const std::uint32_t gone[] = {1};
  p.remove(gone);
  REQUIRE(p.size() == 3);
  CHECK(p.index_of_id[1] == kNoSlot);
  CHECK(p.insertion_time[1] == 10.0);  // id 0 moved down one slot
  CHECK(p.id[1] == 0);
}
