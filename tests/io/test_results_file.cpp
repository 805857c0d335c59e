/// ResultsFile: round trip of every dataset kind read back with the HDF5 C API, equal time series
/// lengths, restarts (open_append, repairs) and survival of a SIGKILL.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <span>

#include "core/particle_store.hpp"
#include "io/results_file.hpp"
#include "tests/io/io_test_support.hpp"

using namespace pressdem;
using namespace pressdem::test;
using Catch::Contains;

namespace {

/// Bitwise equality, so that NaN, -0.0 and denormals count as round-tripped only when exact.
bool same_bits(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

RunInfo run_info(std::string scene = "scene: test\n") {
  return RunInfo{"0.1.0", "abc1234", std::move(scene), 8, "2026-12-13T21:54:58Z"};
}

ParticleStore particles(int n, double shift) {
  ParticleStore p;
  for (int i = 0; i < n; ++i)
    p.add(Vec3(0.001 * i + shift, -0.002 * i, 1.0 / (i + 3)), Vec3(0.1 * i, shift, -1e-9 * i), 0.002 + 1e-4 * i, 950.0,
          Vec3(3.0 * i, -2.0, 1.0 / 7.0));
  return p;
}

/// Interleaved rows of a [N,3] dataset.
std::vector<double> flat(std::span<const Vec3> v) {
  std::vector<double> out;
  for (const Vec3& x : v) out.insert(out.end(), {x.x(), x.y(), x.z()});
  return out;
}

/// p: the particles in id order (storage slot k holds id k), the order of the snapshot's rows.
void check_snapshot(hid_t file, const std::string& group, std::int64_t step, double time, const ParticleStore& p) {
  const std::size_t n = p.size();
  CHECK(read_attribute<std::int64_t>(file, group, "step") == step);
  CHECK(std::bit_cast<std::uint64_t>(read_attribute<double>(file, group, "time")) == std::bit_cast<std::uint64_t>(time));
  CHECK(shape(file, group + "/position") == std::vector<hsize_t>{n, 3});
  CHECK(shape(file, group + "/radius") == std::vector<hsize_t>{n});
  CHECK(same_bits(read_dataset<double>(file, group + "/position"), flat(p.position)));
  CHECK(same_bits(read_dataset<double>(file, group + "/velocity"), flat(p.velocity)));
  CHECK(same_bits(read_dataset<double>(file, group + "/omega"), flat(p.omega)));
  CHECK(same_bits(read_dataset<double>(file, group + "/radius"), p.radius));
  CHECK(std::ranges::equal(read_dataset<std::uint32_t>(file, group + "/id"), p.id));
  CHECK(unit_of(file, group + "/position") == "m");
  CHECK(unit_of(file, group + "/velocity") == "m/s");
  CHECK(unit_of(file, group + "/omega") == "rad/s");
  CHECK(unit_of(file, group + "/radius") == "m");
  CHECK(unit_of(file, group + "/id") == "1");
}

/// A value of series k at row i, awkward doubles included.
double series_value(int k, int i) {
  if (i == 17) return k == 0 ? -0.0 : std::numeric_limits<double>::denorm_min();
  if (i == 18) return k == 0 ? std::numeric_limits<double>::quiet_NaN() : -std::numeric_limits<double>::infinity();
  return (i + 1) / 3.0 * std::pow(10.0, k - 1);
}

std::vector<double> expected_series(int k, int rows) {
  std::vector<double> v;
  for (int i = 0; i < rows; ++i) v.push_back(series_value(k, i));
  return v;
}

std::vector<double> profile_row(int window, int width) {
  std::vector<double> row;
  for (int b = 0; b < width; ++b) row.push_back(1e6 * window + b / 7.0);
  return row;
}

const char* const kSeries[3] = {"time", "cover_pressure_front", "shaft_power"};
const char* const kUnits[3] = {"s", "Pa", "W"};

void append_rows(ResultsFile& f, int first, int count) {
  for (int i = first; i < first + count; ++i) {
    for (int k = 0; k < 3; ++k) f.append_series(kSeries[k], series_value(k, i), kUnits[k]);
    f.end_row();
  }
}

void check_series(hid_t file, int rows) {
  for (int k = 0; k < 3; ++k) {
    const std::string path = std::string("/timeseries/") + kSeries[k];
    CHECK(same_bits(read_dataset<double>(file, path), expected_series(k, rows)));
    CHECK(unit_of(file, path) == kUnits[k]);
  }
}

}  // namespace

TEST_CASE("results file: every dataset kind reads back exactly, with its unit", "[io]") {
  const auto dir = output_dir("round_trip");
  const std::string path = (dir / "results.h5").string();
  const std::string big_scene(100000, 'y');  // above the 64 KiB of a compact attribute
  const ParticleStore first = particles(5, 0.5), second = particles(3, -0.25);
  constexpr int kRows = 10000;  // crosses several chunk writes
  const std::int64_t big_step = (std::int64_t{1} << 60) + 1;
  {
    ResultsFile f = ResultsFile::create(path, run_info(big_scene));
    append_rows(f, 0, kRows / 2);
    f.flush();
    append_rows(f, kRows / 2, kRows / 2);
    CHECK(f.series_rows() == kRows);
    for (int w = 0; w < 5; ++w) {
      f.append_window(big_step + 2 * w, big_step + 2 * w + 1, 0.5 * w, 0.5 * w + 0.5);
      f.append_row("/casing_pressure", profile_row(w, 7), "Pa");
      f.append_row("/helicoid/pressure", profile_row(-w, 12), "Pa");
    }
    f.write_array("/bin_edges", std::vector<double>(8, 1.0), "m");
    f.write_array("/bin_edges", std::vector<double>{0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 1.0 / 3.0}, "m");
    f.write_array("/helicoid/sector_area", std::vector<double>(12, 2.5e-4), "m^2");
    f.write_attribute("/", "note", "first");
    f.write_attribute("/", "note", "replaced");
    f.write_attribute("/bin_edges", "scale", 2.5);
    f.write_attribute("/helicoid", "sectors", 12);
    const SnapshotInfo s0 = f.write_snapshot(100, 0.125, first);
    ParticleStore shuffled = second;  // storage order differs from id order
    shuffled.permute(std::vector<std::uint32_t>{2, 0, 1});
    const SnapshotInfo s1 = f.write_snapshot(250, 1.0 / 3.0, shuffled);
    CHECK(s0.group == "/snapshots/000000");
    CHECK(s1.group == "/snapshots/000001");
    CHECK(s1.particles == 3);
    REQUIRE(f.snapshots().size() == 2);
    CHECK(f.snapshots()[1].step == 250);
    f.close();
    CHECK_THROWS_WITH(f.flush(), Contains(path) && Contains("after close"));
  }
  const Handle file = open_read_only(path);
  const hid_t h = file.get();
  CHECK(read_string_attribute(h, "/", "engine_version") == "0.1.0");
  CHECK(read_string_attribute(h, "/", "git_commit") == "abc1234");
  CHECK(read_string_attribute(h, "/", "scene") == big_scene);
  CHECK(read_attribute<std::int64_t>(h, "/", "threads") == 8);
  CHECK(read_string_attribute(h, "/", "start_time") == "2026-12-13T21:54:58Z");
  CHECK(read_string_attribute(h, "/", "note") == "replaced");
  CHECK(read_attribute<double>(h, "/bin_edges", "scale") == 2.5);
  CHECK(read_attribute<std::int64_t>(h, "/helicoid", "sectors") == 12);

  check_series(h, kRows);

  std::vector<std::int64_t> step_begin, step_end;
  std::vector<double> time_begin, time_end, casing, helicoid;
  for (int w = 0; w < 5; ++w) {
    step_begin.push_back(big_step + 2 * w);
    step_end.push_back(big_step + 2 * w + 1);
    time_begin.push_back(0.5 * w);
    time_end.push_back(0.5 * w + 0.5);
    for (double v : profile_row(w, 7)) casing.push_back(v);
    for (double v : profile_row(-w, 12)) helicoid.push_back(v);
  }
  CHECK(read_dataset<std::int64_t>(h, "/windows/step_begin") == step_begin);
  CHECK(read_dataset<std::int64_t>(h, "/windows/step_end") == step_end);
  CHECK(same_bits(read_dataset<double>(h, "/windows/time_begin"), time_begin));
  CHECK(same_bits(read_dataset<double>(h, "/windows/time_end"), time_end));
  CHECK(unit_of(h, "/windows/step_begin") == "1");
  CHECK(unit_of(h, "/windows/time_end") == "s");
  CHECK(shape(h, "/casing_pressure") == std::vector<hsize_t>{5, 7});
  CHECK(shape(h, "/helicoid/pressure") == std::vector<hsize_t>{5, 12});
  CHECK(same_bits(read_dataset<double>(h, "/casing_pressure"), casing));
  CHECK(same_bits(read_dataset<double>(h, "/helicoid/pressure"), helicoid));
  CHECK(unit_of(h, "/casing_pressure") == "Pa");

  CHECK(same_bits(read_dataset<double>(h, "/bin_edges"), std::vector<double>{0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 1.0 / 3.0}));
  CHECK(unit_of(h, "/bin_edges") == "m");
  CHECK(same_bits(read_dataset<double>(h, "/helicoid/sector_area"), std::vector<double>(12, 2.5e-4)));
  CHECK(unit_of(h, "/helicoid/sector_area") == "m^2");

  check_snapshot(h, "/snapshots/000000", 100, 0.125, first);
  check_snapshot(h, "/snapshots/000001", 250, 1.0 / 3.0, second);
}

TEST_CASE("results file: time series stay of equal length, rows are written whole", "[io]") {
  const auto dir = output_dir("equal_lengths");
  const std::string path = (dir / "results.h5").string();
  ResultsFile f = ResultsFile::create(path, run_info());
  append_rows(f, 0, 10);

  f.append_series("time", 1.0, "s");  // an open row is not part of the file
  f.flush();
  {
    const Handle file = open_read_only(path);
    for (const char* name : kSeries) CHECK(shape(file.get(), std::string("/timeseries/") + name) == std::vector<hsize_t>{10});
  }
  CHECK_THROWS_WITH(f.end_row(), Contains("row 10") && Contains("cover_pressure_front, shaft_power"));
  CHECK_THROWS_WITH(f.append_series("time", 2.0, "s"), Contains("/timeseries/time") && Contains("two values"));
  CHECK_THROWS_WITH(f.append_series("cover_pressure_front", 2.0, "kPa"), Contains("unit 'Pa'") && Contains("'kPa'"));
  CHECK_THROWS_WITH(f.append_series("servo_position", 0.0, "m"), Contains("'servo_position' is new at row 10"));
  f.append_series("cover_pressure_front", series_value(1, 10), "Pa");
  f.append_series("shaft_power", series_value(2, 10), "W");
  f.end_row();
  CHECK(f.series_rows() == 11);
  f.close();

  const Handle file = open_read_only(path);
  CHECK(read_dataset<double>(file.get(), "/timeseries/time").back() == 1.0);
  for (const char* name : kSeries) CHECK(shape(file.get(), std::string("/timeseries/") + name) == std::vector<hsize_t>{11});
}

TEST_CASE("results file: errors name the file and the HDF5 object", "[io]") {
  const auto dir = output_dir("errors");
  const std::string missing_folder = (dir / "no" / "such" / "results.h5").string();
  CHECK_THROWS_WITH(ResultsFile::create(missing_folder, run_info()), Contains(missing_folder) && Contains("create"));
  CHECK_THROWS_WITH(ResultsFile::open_append(missing_folder), Contains(missing_folder) && Contains("open"));

  const std::string path = (dir / "results.h5").string();
  ResultsFile f = ResultsFile::create(path, run_info());
  CHECK_THROWS_WITH(f.end_row(), Contains(path) && Contains("without any append_series"));
  f.append_row("/casing_pressure", std::vector<double>(4, 1.0), "Pa");
  CHECK_THROWS_WITH(f.append_row("/casing_pressure", std::vector<double>(5, 1.0), "Pa"),
                    Contains("'/casing_pressure' has 4 values per row, appended 5"));
  CHECK_THROWS_WITH(f.append_row("/casing_pressure", std::vector<double>(4, 1.0), "MPa"), Contains("unit 'Pa'"));
  CHECK_THROWS_WITH(f.append_row("/heat_rate", std::vector<double>{}, "W"), Contains("empty row"));
  CHECK_THROWS_WITH(f.write_array("bin_edges", std::vector<double>(3, 0.0), "m"), Contains("'bin_edges' must start with '/'"));
  f.write_array("/bin_edges", std::vector<double>(3, 0.0), "m");
  CHECK_THROWS_WITH(f.write_array("/bin_edges", std::vector<double>(4, 0.0), "m"), Contains("'/bin_edges' exists with another shape"));
  CHECK_THROWS_WITH(f.write_attribute("/helicoid", "sectors", 12), Contains("no group or dataset '/helicoid'"));
  CHECK_THROWS_WITH(f.append_series("a/b", 1.0, "1"), Contains("'a/b'"));
  ParticleStore p = particles(3, 0.0);
  p.id[1] = 7;
  CHECK_THROWS_WITH(f.write_snapshot(4, 0.5, p), Contains("snapshot of step 4") && Contains("particle ids do not match index_of_id"));
  CHECK(f.snapshots().empty());
}

TEST_CASE("results file: open_append continues a run", "[io]") {
  const auto dir = output_dir("append");
  const std::string path = (dir / "results.h5").string();
  const ParticleStore p0 = particles(4, 0.0), p1 = particles(6, 1.0);
  {
    ResultsFile f = ResultsFile::create(path, run_info());
    append_rows(f, 0, 30);
    f.append_window(0, 10, 0.0, 1.0);
    f.append_row("/heat_rate", profile_row(0, 3), "W");
    f.write_snapshot(10, 1.0, p0);
  }  // closed by the destructor
  {
    ResultsFile f = ResultsFile::open_append(path);
    CHECK(f.series_rows() == 30);
    REQUIRE(f.snapshots().size() == 1);
    CHECK(f.snapshots()[0].group == "/snapshots/000000");
    CHECK(f.snapshots()[0].step == 10);
    CHECK(f.snapshots()[0].time == 1.0);
    CHECK(f.snapshots()[0].particles == 4);
    CHECK_THROWS_WITH(f.append_row("/heat_rate", profile_row(1, 3), "kW"), Contains("unit 'W'"));
    append_rows(f, 30, 5000);
    f.append_window(10, 20, 1.0, 2.0);
    f.append_row("/heat_rate", profile_row(1, 3), "W");
    CHECK(f.write_snapshot(20, 2.0, p1).group == "/snapshots/000001");
  }
  const Handle file = open_read_only(path);
  check_series(file.get(), 5030);
  CHECK(read_dataset<std::int64_t>(file.get(), "/windows/step_end") == std::vector<std::int64_t>{10, 20});
  std::vector<double> heat = profile_row(0, 3);
  for (double v : profile_row(1, 3)) heat.push_back(v);
  CHECK(same_bits(read_dataset<double>(file.get(), "/heat_rate"), heat));
  check_snapshot(file.get(), "/snapshots/000000", 10, 1.0, p0);
  check_snapshot(file.get(), "/snapshots/000001", 20, 2.0, p1);
}

TEST_CASE("results file: open_append repairs what a kill during a flush leaves", "[io]") {
  const auto dir = output_dir("repair");
  const std::string path = (dir / "results.h5").string();
  {
    ResultsFile f = ResultsFile::create(path, run_info());
    append_rows(f, 0, 10);
    for (int w = 0; w < 4; ++w) {
      f.append_window(w, w + 1, w, w + 1.0);
      f.append_row("/helicoid/pressure", profile_row(w, 3), "Pa");
    }
    f.write_snapshot(5, 0.5, particles(2, 0.0));
  }
  {  // a flush cut short: one series and one window column shorter, an unfinished snapshot group
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open " + path);
    const auto shorten = [&](const char* name, hsize_t rows) {
      Handle ds(H5Dopen2(file.get(), name, H5P_DEFAULT), H5Dclose, name);
      REQUIRE(H5Dset_extent(ds.get(), &rows) >= 0);
    };
    shorten("/timeseries/shaft_power", 7);
    shorten("/windows/time_end", 3);
    Handle g(H5Gcreate2(file.get(), "/snapshots/000001", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group");
  }
  {
    ResultsFile f = ResultsFile::open_append(path);
    CHECK(f.series_rows() == 7);
    CHECK(f.snapshots().size() == 1);
    append_rows(f, 7, 1);
    f.append_window(3, 4, 3.0, 4.0);
    f.append_row("/helicoid/pressure", profile_row(7, 3), "Pa");
    CHECK(f.write_snapshot(6, 0.6, particles(2, 1.0)).group == "/snapshots/000001");
  }
  const Handle file = open_read_only(path);
  check_series(file.get(), 8);
  std::vector<double> pressure;  // the fourth window's row went with the window
  for (int w : {0, 1, 2, 7})
    for (double v : profile_row(w, 3)) pressure.push_back(v);
  CHECK(same_bits(read_dataset<double>(file.get(), "/helicoid/pressure"), pressure));
  CHECK(read_dataset<std::int64_t>(file.get(), "/windows/step_begin") == std::vector<std::int64_t>{0, 1, 2, 3});
  CHECK(same_bits(read_dataset<double>(file.get(), "/windows/time_end"), std::vector<double>{1.0, 2.0, 3.0, 4.0}));
  CHECK(read_attribute<std::int64_t>(file.get(), "/snapshots/000001", "step") == 6);
}

TEST_CASE("results file: truncate_after drops what was recorded after a checkpoint's step", "[io]") {
  const auto dir = output_dir("truncate");
  const std::string path = (dir / "results.h5").string();
  const auto record = [](ResultsFile& f, int first, int count) {
    for (int i = first; i < first + count; ++i) {
      f.append_series("step", 10.0 * i, "1");
      f.append_series("time", 0.1 * i, "s");
      f.end_row();
    }
  };
  const auto window = [](ResultsFile& f, int w) {
    f.append_window(100 * w, 100 * (w + 1), w, w + 1.0);
    f.append_row("/casing_pressure", profile_row(w, 4), "Pa");
    f.append_row("/helicoid/heat_flux", profile_row(w, 2), "W/m^2");
  };
  {
    ResultsFile f = ResultsFile::create(path, run_info());
    record(f, 0, 100);  // steps 0..990
    for (int w = 0; w < 5; ++w) window(f, w);  // step_end 100..500
    for (int step : {100, 250, 400}) f.write_snapshot(step, step / 100.0, particles(3, step));
  }
  {
    ResultsFile f = ResultsFile::open_append(path);
    f.truncate_after(250);
    CHECK(f.series_rows() == 26);
    REQUIRE(f.snapshots().size() == 2);
    CHECK(f.snapshots().back().step == 250);
    record(f, 26, 4);  // steps 260..290 again
    window(f, 2);
    CHECK(f.write_snapshot(300, 3.0, particles(3, 300)).group == "/snapshots/000002");
  }
  const Handle file = open_read_only(path);
  std::vector<double> steps;
  for (int i = 0; i < 30; ++i) steps.push_back(10.0 * i);
  CHECK(read_dataset<double>(file.get(), "/timeseries/step") == steps);
  CHECK(shape(file.get(), "/timeseries/time") == std::vector<hsize_t>{30});
  CHECK(read_dataset<std::int64_t>(file.get(), "/windows/step_end") == std::vector<std::int64_t>{100, 200, 300});
  CHECK(shape(file.get(), "/casing_pressure") == std::vector<hsize_t>{3, 4});
  CHECK(shape(file.get(), "/helicoid/heat_flux") == std::vector<hsize_t>{3, 2});
  std::vector<double> casing;
  for (int w = 0; w < 3; ++w)
    for (double v : profile_row(w, 4)) casing.push_back(v);
  CHECK(same_bits(read_dataset<double>(file.get(), "/casing_pressure"), casing));
  CHECK(read_attribute<std::int64_t>(file.get(), "/snapshots/000001", "step") == 250);
  CHECK(read_attribute<std::int64_t>(file.get(), "/snapshots/000002", "step") == 300);
  CHECK_FALSE(path_exists(file.get(), "/snapshots/000003"));
}

TEST_CASE("results file: a run killed with SIGKILL leaves a readable file with everything flushed", "[io]") {
  const auto dir = output_dir("sigkill");
  const std::string path = (dir / "results.h5").string();
  const ParticleStore flushed = particles(7, 0.0);
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {  // the run: flushes, then keeps writing until it is killed
    close(ready[0]);
    try {
      ResultsFile f = ResultsFile::create(path, run_info());
      append_rows(f, 0, 100);
      for (int w = 0; w < 3; ++w) {
        f.append_window(10 * w, 10 * w + 10, w, w + 1.0);
        f.append_row("/casing_pressure", profile_row(w, 5), "Pa");
      }
      f.write_snapshot(30, 3.0, flushed);
      f.flush();
      append_rows(f, 100, 50);
      f.append_window(30, 40, 3.0, 4.0);
      f.append_row("/casing_pressure", profile_row(3, 5), "Pa");
      f.write_snapshot(40, 4.0, particles(9, 2.0));
      if (write(ready[1], "r", 1) != 1) _exit(3);
      for (;;) pause();
    } catch (...) {
      _exit(2);
    }
  }
  close(ready[1]);
  char c = 0;
  const bool child_ready = read(ready[0], &c, 1) == 1;
  close(ready[0]);
  kill(child, SIGKILL);
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(child_ready);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);

  {
    const Handle file = open_read_only(path);
    check_series(file.get(), 100);
    CHECK(shape(file.get(), "/windows/step_begin") == std::vector<hsize_t>{3});
    std::vector<double> casing;
    for (int w = 0; w < 3; ++w)
      for (double v : profile_row(w, 5)) casing.push_back(v);
    CHECK(same_bits(read_dataset<double>(file.get(), "/casing_pressure"), casing));
    check_snapshot(file.get(), "/snapshots/000000", 30, 3.0, flushed);
  }
  {  // and the run can go on from it
    ResultsFile f = ResultsFile::open_append(path);
    CHECK(f.series_rows() == 100);
    REQUIRE(!f.snapshots().empty());
    CHECK(f.snapshots()[0].step == 30);
    append_rows(f, 100, 1);
    f.append_window(30, 40, 3.0, 4.0);
  }
  const Handle file = open_read_only(path);
  check_series(file.get(), 101);
  CHECK(shape(file.get(), "/windows/time_begin") == std::vector<hsize_t>{4});
}
