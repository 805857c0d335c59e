/// Checkpoints: round trip, and that no damaged file gets past the reader: every byte changed, every
/// truncation, changes with the checksum recomputed, and files of another scene shape are refused
/// with a message naming the file (std::runtime_error), never a crash. Also write_file_atomically's
/// failures (no .tmp left, the old file kept).
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "tests/io/io_test_support.hpp"

using namespace pressdem;
using Catch::Contains;
using Catch::StartsWith;

namespace {

constexpr std::size_t kParticles = 5, kWalls = 3;

/// A small state with every part filled: ids stored out of order, contact and wall histories,
/// one servo, an open window and two closed ones (2 covers, 3 bins, 6 sectors).
RunState sample_state() {
  RunState s;
  s.scene_hash = 0x1234abcdull;
  ParticleStore& p = s.simulation.particles;
  for (std::size_t i = 0; i < kParticles; ++i)
    p.add(Vec3(0.01 * i, 0.002, -0.003 * i), Vec3(0.1, -0.2 * i, 0.0), 0.002 + 1e-4 * i, 950.0, Vec3(1.0, 0.0, i));
  const std::uint32_t ids[kParticles] = {3, 0, 4, 1, 2};
  for (std::size_t slot = 0; slot < kParticles; ++slot) {
    p.id[slot] = ids[slot];
    p.index_of_id[ids[slot]] = static_cast<std::uint32_t>(slot);
  }
  p.wall_history[1][0].key = 2 * 8 + 1;
  p.wall_history[1][0].shear = Vec3(1e-6, 0.0, 2e-6);
  s.simulation.pair_history = {{0, 3, Vec3(1e-7, 2e-7, 0.0)}, {4, 2, Vec3(0.0, -1e-7, 0.0)}};
  s.simulation.wall_motion.resize(kWalls);
  s.simulation.wall_motion[1].angular_velocity = 4.0;
  s.simulation.wall_work = {0.0, 0.5, 0.25};
  s.simulation.previous_wall_power = {0.0, 1.5, 0.0};
  s.simulation.step = 1234;
  s.simulation.time = 0.0456;
  s.simulation.region_start = {0, 2, 5};
  s.servos = {ServoState{1e-3, 2e-3, 4000.0}};
  s.has_measurements = true;
  s.window = WindowAccumulator{7, 1200, 0.04, 0.1, {1.0, 2.0}, {3.0, 4.0, 5.0}, {6.0, 7.0, 8.0},
                               std::vector<double>(6, 0.5), std::vector<double>(6, 0.25), 9.0, 10.0};
  for (int w = 0; w < 2; ++w) {
    WindowResult r;
    r.step_begin = 600 * w;
    r.step_end = 600 * (w + 1);
    r.time_begin = 0.02 * w;
    r.time_end = 0.02 * (w + 1);
    r.cover_pressure = {100.0 + w, 200.0};
    r.casing_pressure = {1.0, 2.0, 3.0};
    r.heat_rate = {0.1, 0.2, 0.3};
    r.sector_pressure = std::vector<double>(6, 50.0 + w);
    r.sector_heat_flux = std::vector<double>(6, 5.0);
    r.shaft_power = 0.7;
    s.windows.push_back(r);
  }
  return s;
}

CheckpointShape sample_shape() {
  CheckpointShape shape;
  shape.scene_hash = 0x1234abcdull;
  shape.scene_file = "scene.yaml";
  shape.particles = kParticles;
  shape.walls = kWalls;
  shape.servos = 1;
  shape.covers = 2;
  shape.bins = shape.casing_bins = shape.heat_bins = 3;
  shape.sectors = 6;
  return shape;
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/// Path of the damaged copies, rewritten thousands of times: in memory (/dev/shm) where there is one,
/// as truncating and rewriting a file on disk takes milliseconds.
std::string scratch_path(const std::filesystem::path& dir, const std::string& name) {
  const std::filesystem::path shm = "/dev/shm";
  std::error_code ec;
  return ((std::filesystem::is_directory(shm, ec) ? shm : dir) / ("pressdem_io_checkpoint_" + name)).string();
}

/// The checkpoint bytes with the checksum (the last 8 bytes) recomputed over the rest.
std::string resealed(std::string bytes) {
  const std::uint64_t sum = fnv1a64(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  return bytes;
}

/// "" when reading path is refused with a message starting with the path, else what happened.
std::string refusal_problem(const std::string& path, const CheckpointShape& shape) {
  try {
    read_checkpoint(path, shape);
    return "accepted";
  } catch (const std::runtime_error& e) {
    return std::string(e.what()).rfind(path + ": ", 0) == 0 ? "" : std::string("message ") + e.what();
  }
}

}  // namespace

TEST_CASE("a checkpoint reads back what was written, and writes the same bytes again", "[io][checkpoint]") {
  const auto dir = test::output_dir("checkpoint_round_trip");
  const std::string a = (dir / "a.bin").string(), b = (dir / "b.bin").string();
  write_checkpoint(a, sample_state());
  const RunState r = read_checkpoint(a, sample_shape());
  CHECK(r.simulation.particles.id[2] == 4);
  CHECK(r.simulation.pair_history.size() == 2);
  CHECK(r.windows.size() == 2);
  CHECK(r.window.sector_heat.size() == 6);
  write_checkpoint(b, r);
  CHECK(read_bytes(a) == read_bytes(b));
  CHECK(read_bytes(a).substr(0, 16) == std::string("PRESSDEM-CKPT-6\0", 16));
  CHECK_FALSE(std::filesystem::exists(a + ".tmp"));
}

TEST_CASE("a checkpoint keeps the next id, the gaps of removed ids and the optional fields", "[io][checkpoint]") {
  const auto dir = test::output_dir("checkpoint_optional");
  const std::string path = (dir / "a.bin").string();
  RunState state = sample_state();
  ParticleStore& p = state.simulation.particles;
  const std::uint32_t removed[] = {1};
  p.remove(removed);
  p.enable(OptionalField::insertion_time | OptionalField::material);
  for (std::size_t i = 0; i < p.size(); ++i) p.insertion_time[i] = 0.5 + i;
  for (std::size_t i = 0; i < p.size(); ++i) p.material[i] = static_cast<std::uint32_t>(i % 3);
  state.simulation.region_start = {0, 2, 4};
  write_checkpoint(path, state);
  CheckpointShape shape = sample_shape();
  shape.particles = kParticles - 1;
  const RunState r = read_checkpoint(path, shape);
  const ParticleStore& q = r.simulation.particles;
  CHECK(q.next_id == kParticles);
  CHECK(q.optional_fields == (OptionalField::insertion_time | OptionalField::material));
  REQUIRE(q.index_of_id.size() == kParticles);
  CHECK(q.index_of_id[1] == kNoSlot);
  for (std::size_t i = 0; i < q.size(); ++i) {
    CHECK(q.index_of_id[q.id[i]] == i);
    CHECK(q.insertion_time[i] == 0.5 + i);
    CHECK(q.material[i] == i % 3);
  }
  // An optional field this build does not know (bit 8 at byte 28: header, scene hash, next id).
  std::string bytes = read_bytes(path);
  bytes[28] = 9;
  write_bytes(path, resealed(bytes));
  CHECK_THROWS_WITH(read_checkpoint(path, shape),
                    path + ": checkpoint is inconsistent (optional fields 9 are not all known to this build)");
}

TEST_CASE("a contact law's extra history is written only where the scene has one, and must match it",
          "[io][checkpoint]") {
  const auto dir = test::output_dir("checkpoint_extra_history");
  const std::string plain = (dir / "plain.bin").string(), path = (dir / "extra.bin").string();
  write_checkpoint(plain, sample_state());
  RunState state = sample_state();
  ParticleStore& p = state.simulation.particles;
  p.enable(OptionalField::wall_extra_history);
  p.wall_extra_history[1][0][0] = 3e-6;
  state.simulation.extra_history = 1;
  state.simulation.pair_history[0].extra[0] = 1.5e-5;
  state.simulation.pair_history[1].extra[0] = 2.5e-5;
  write_checkpoint(path, state);
  // The extra block: the wall slots (kMaxExtraHistory x kWallSlots doubles and a count), the width
  // and one double per pair record.
  CHECK(read_bytes(path).size() ==
        read_bytes(plain).size() + 8 + kParticles * sizeof(WallExtraHistory) + 4 + 2 * sizeof(double));
  CheckpointShape shape = sample_shape();
  shape.extra_history = 1;
  const RunState r = read_checkpoint(path, shape);
  CHECK(r.simulation.extra_history == 1);
  CHECK(r.simulation.particles.wall_extra_history[1][0][0] == 3e-6);
  CHECK(r.simulation.pair_history[0].extra[0] == 1.5e-5);
  CHECK(r.simulation.pair_history[1].extra[0] == 2.5e-5);
  shape.extra_history = 3;
  CHECK_THROWS_WITH(read_checkpoint(path, shape),
                    path + ": the checkpoint holds an extra contact history of 1 per contact, the scene's contact "
                           "law keeps 3 (restart needs the contact law the run started with)");
  CHECK_THROWS_WITH(read_checkpoint(plain, shape),
                    plain + ": the checkpoint holds no extra contact history, the scene's contact law keeps 3 per "
                            "contact (restart needs the contact law the run started with)");
  CHECK_THROWS_WITH(read_checkpoint(path, sample_shape()),
                    path + ": the checkpoint holds extra contact history, the scene's contact law keeps none (restart "
                           "needs the contact law the run started with)");
}

TEST_CASE("every changed byte and every truncation of a checkpoint is refused naming the file",
          "[io][checkpoint]") {
  const auto dir = test::output_dir("checkpoint_damage");
  const std::string good = (dir / "good.bin").string(), bad = scratch_path(dir, "damaged.bin");
  write_checkpoint(good, sample_state());
  const std::string bytes = read_bytes(good);
  std::size_t changed = 0, cut = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string d = bytes;
    d[i] = static_cast<char>(d[i] ^ (1 << (i % 8)));
    write_bytes(bad, d);
    const std::string problem = refusal_problem(bad, sample_shape());
    if (!problem.empty()) FAIL("byte " << i << " changed: " << problem);
    ++changed;
  }
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    write_bytes(bad, bytes.substr(0, n));
    const std::string problem = refusal_problem(bad, sample_shape());
    if (!problem.empty()) FAIL("cut to " << n << " bytes: " << problem);
    ++cut;
  }
  std::filesystem::remove(bad);
  CHECK(changed == bytes.size());
  CHECK(cut == bytes.size());
}

TEST_CASE("a resealed checkpoint with any changed byte is read or refused, never crashes the reader",
          "[io][checkpoint]") {
  const auto dir = test::output_dir("checkpoint_resealed");
  const std::string good = (dir / "good.bin").string(), bad = scratch_path(dir, "resealed.bin");
  write_checkpoint(good, sample_state());
  const std::string bytes = read_bytes(good);
  std::size_t refused = 0, accepted = 0;
  for (std::size_t i = 16; i + 8 < bytes.size(); ++i) {
    for (int bit : {0, 7}) {
      std::string d = bytes;
      d[i] = static_cast<char>(d[i] ^ (1 << bit));
      write_bytes(bad, resealed(d));
      if (refusal_problem(bad, sample_shape()).empty()) ++refused;
      else ++accepted;
    }
  }
  std::filesystem::remove(bad);
  INFO("refused " << refused << ", accepted " << accepted);
  CHECK(refused > 100);
  CHECK(accepted > 100);  // changed doubles are data, not damage the reader can see
}

TEST_CASE("a checkpoint of another scene shape or format is refused by name", "[io][checkpoint]") {
  const auto dir = test::output_dir("checkpoint_shape");
  const std::string path = (dir / "c.bin").string();
  write_checkpoint(path, sample_state());
  CheckpointShape shape = sample_shape();
  shape.particles = 4;
  CHECK_THROWS_WITH(read_checkpoint(path, shape),
                    path + ": checkpoint is inconsistent (position has 5 entries, the scene 4)");
  shape = sample_shape();
  shape.walls = 2;
  CHECK_THROWS_WITH(read_checkpoint(path, shape),
                    path + ": checkpoint is inconsistent (wall motions has 3 entries, the scene 2)");
  shape = sample_shape();
  shape.sectors = 12;
  CHECK_THROWS_WITH(read_checkpoint(path, shape),
                    path + ": checkpoint is inconsistent (the window's sector forces has 6 entries, the scene 12)");
  shape = sample_shape();
  shape.scene_hash = 1;
  CHECK_THROWS_WITH(read_checkpoint(path, shape), StartsWith(path + ": the checkpoint was written by a different "
                                                                    "scene text than scene.yaml"));
  std::string old = read_bytes(path);
  old.replace(0, 16, std::string("PRESSDEM-CKPT-4\0", 16));
  write_bytes(path, old);
  CHECK_THROWS_WITH(read_checkpoint(path, sample_shape()),
                    path + ": checkpoint format PRESSDEM-CKPT-4, this build reads PRESSDEM-CKPT-6: continue it with "
                           "the build that wrote it");
  CHECK_THROWS_WITH(read_checkpoint((dir / "none.bin").string(), sample_shape()),
                    (dir / "none.bin").string() + ": no checkpoint file there");
}

TEST_CASE("a failed atomic write leaves no temporary and the old file as it was", "[io][checkpoint]") {
  const auto dir = test::output_dir("atomic_file");
  const std::string missing = (dir / "no_such_folder" / "f.txt").string();
  CHECK_THROWS_WITH(write_file_atomically(missing, "text"), "cannot write " + missing + ": No such file or directory");
  // The rename fails onto a folder: the temporary goes, the folder stays.
  const std::filesystem::path folder = dir / "taken";
  std::filesystem::create_directories(folder / "inside");
  CHECK_THROWS_WITH(write_file_atomically(folder.string(), "text"), StartsWith("cannot write " + folder.string() + ": "));
  CHECK_FALSE(std::filesystem::exists(folder.string() + ".tmp"));
  CHECK(std::filesystem::is_directory(folder / "inside"));
  const std::string file = (dir / "f.txt").string();
  write_file_atomically(file, "first");
  write_file_atomically(file, "second");
  CHECK(read_bytes(file) == "second");
  CHECK_FALSE(std::filesystem::exists(file + ".tmp"));
}
