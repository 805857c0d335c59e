#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <type_traits>

namespace pressdem {

namespace {

constexpr char kMagic[16] = "PRESSDEM-CKPT-3";

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  void vec3(const Vec3& v) {
    pod(v.x());
    pod(v.y());
    pod(v.z());
  }
  template <class T, class Alloc>
  void pods(const std::vector<T, Alloc>& v) {
    pod<std::uint64_t>(v.size());
    for (const T& x : v) pod(x);
  }
  template <class Alloc>
  void vec3s(const std::vector<Vec3, Alloc>& v) {
    pod<std::uint64_t>(v.size());
    for (const Vec3& x : v) vec3(x);
  }
  std::vector<char> bytes;
};

class Reader {
 public:
  Reader(std::vector<char> data, std::string file) : data_(std::move(data)), file_(std::move(file)) {}
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (pos_ + sizeof(T) > data_.size()) throw std::runtime_error(file_ + ": checkpoint is truncated");
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  Vec3 vec3() {
    const double x = pod<double>(), y = pod<double>(), z = pod<double>();
    return {x, y, z};
  }
  std::uint64_t count() {
    const auto n = pod<std::uint64_t>();
    if (n > data_.size()) throw std::runtime_error(file_ + ": checkpoint is corrupt (bad array length)");
    return n;
  }
  template <class T, class Array = std::vector<T>>
  Array pods() {
    Array v(count());
    for (T& x : v) x = pod<T>();
    return v;
  }
  template <class Array = std::vector<Vec3>>
  Array vec3s() {
    Array v(count());
    for (Vec3& x : v) x = vec3();
    return v;
  }
  bool at_end() const { return pos_ == data_.size(); }

 private:
  std::vector<char> data_;
  std::string file_;
  std::size_t pos_ = 0;
};

void write_motion(Writer& w, const RigidMotion& m) {
  w.pod(m.angle);
  w.pod(m.angular_velocity);
  w.vec3(m.offset);
  w.vec3(m.velocity);
}
RigidMotion read_motion(Reader& r) {
  RigidMotion m;
  m.angle = r.pod<double>();
  m.angular_velocity = r.pod<double>();
  m.offset = r.vec3();
  m.velocity = r.vec3();
  return m;
}

void write_window(Writer& w, const WindowResult& x) {
  w.pod(x.step_begin);
  w.pod(x.step_end);
  w.pod(x.time_begin);
  w.pod(x.time_end);
  w.pods(x.cover_pressure);
  w.pods(x.casing_pressure);
  w.pods(x.heat_rate);
  w.pods(x.sector_pressure);
  w.pods(x.sector_heat_flux);
  w.pod(x.shaft_torque);
  w.pod(x.shaft_power);
  w.pod(x.slip_energy);
  w.pod(x.heat_energy);
  w.pod(x.ledger);
}
WindowResult read_window(Reader& r) {
  WindowResult x;
  x.step_begin = r.pod<std::uint64_t>();
  x.step_end = r.pod<std::uint64_t>();
  x.time_begin = r.pod<double>();
  x.time_end = r.pod<double>();
  x.cover_pressure = r.pods<double>();
  x.casing_pressure = r.pods<double>();
  x.heat_rate = r.pods<double>();
  x.sector_pressure = r.pods<double>();
  x.sector_heat_flux = r.pods<double>();
  x.shaft_torque = r.pod<double>();
  x.shaft_power = r.pod<double>();
  x.slip_energy = r.pod<double>();
  x.heat_energy = r.pod<double>();
  x.ledger = r.pod<EnergyLedger>();
  return x;
}

}  // namespace

std::uint64_t text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

void write_checkpoint(const std::string& path, const RunState& state) {
  Writer w;
  w.bytes.insert(w.bytes.end(), kMagic, kMagic + sizeof kMagic);
  w.pod(state.scene_hash);
  const SimulationState& s = state.simulation;
  const ParticleStore& p = s.particles;
  w.vec3s(p.position);
  w.vec3s(p.velocity);
  w.vec3s(p.omega);
  w.vec3s(p.force);
  w.vec3s(p.torque);
  w.pods(p.radius);
  w.pods(p.mass);
  w.pods(p.inv_mass);
  w.pods(p.inv_inertia);
  w.pods(p.id);
  w.pod<std::uint64_t>(p.wall_history.size());
  for (const WallHistory& h : p.wall_history)
    for (const WallHistorySlot& slot : h) {
      w.pod(slot.key);
      w.vec3(slot.shear);
    }
  w.pods(p.index_of_id);
  w.pod<std::uint64_t>(s.pair_history.size());
  for (const PairHistoryRecord& r : s.pair_history) {
    w.pod(r.id_a);
    w.pod(r.id_b);
    w.vec3(r.shear);
  }
  w.pod<std::uint64_t>(s.wall_motion.size());
  for (const RigidMotion& m : s.wall_motion) write_motion(w, m);
  w.pods(s.wall_work);
  w.pods(s.previous_wall_power);
  w.pod(s.ledger);
  w.pod(s.previous_damping_power_forward);
  w.pod(s.previous_wall_dashpot_power);
  w.pod(s.gravity_potential0);
  w.pod(s.step);
  w.pod(s.time);
  w.pods(s.region_start);
  w.pods(state.servos);
  w.pod(static_cast<std::uint8_t>(state.has_measurements));
  const WindowAccumulator& a = state.window;
  w.pod(a.steps);
  w.pod(a.step_begin);
  w.pod(a.time_begin);
  w.pod(a.slip_begin);
  w.pods(a.cover_force);
  w.pods(a.casing_force);
  w.pods(a.heat);
  w.pods(a.sector_force);
  w.pods(a.sector_heat);
  w.pod(a.torque);
  w.pod(a.power);
  w.pod<std::uint64_t>(state.windows.size());
  for (const WindowResult& x : state.windows) write_window(w, x);

  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(tmp + ": cannot write checkpoint: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < w.bytes.size()) {
    const ssize_t n = ::write(fd, w.bytes.data() + done, w.bytes.size() - done);
    if (n <= 0) {
      ::close(fd);
      throw std::runtime_error(tmp + ": checkpoint write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot rename the checkpoint into place: " + std::strerror(errno));
}

RunState read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open checkpoint");
  std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  constexpr std::size_t kFamily = sizeof "PRESSDEM-CKPT-" - 1;  // the header without its version
  if (data.size() >= sizeof kMagic && std::memcmp(data.data(), kMagic, kFamily) == 0 &&
      std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(path + ": checkpoint of another format (" +
                             std::string(data.data(), strnlen(data.data(), sizeof kMagic)) + "; this build reads " +
                             kMagic + "): continue it with the build that wrote it");
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(path + ": not a pressdem checkpoint (bad header)");
  Reader r(std::vector<char>(data.begin() + sizeof kMagic, data.end()), path);
  RunState state;
  state.scene_hash = r.pod<std::uint64_t>();
  SimulationState& s = state.simulation;
  ParticleStore& p = s.particles;
  p.position = r.vec3s<LargeArray<Vec3>>();
  p.velocity = r.vec3s<LargeArray<Vec3>>();
  p.omega = r.vec3s<LargeArray<Vec3>>();
  p.force = r.vec3s<LargeArray<Vec3>>();
  p.torque = r.vec3s<LargeArray<Vec3>>();
  p.radius = r.pods<double, LargeArray<double>>();
  p.mass = r.pods<double, LargeArray<double>>();
  p.inv_mass = r.pods<double, LargeArray<double>>();
  p.inv_inertia = r.pods<double, LargeArray<double>>();
  p.id = r.pods<std::uint32_t, LargeArray<std::uint32_t>>();
  p.wall_history.resize(r.count());
  for (WallHistory& h : p.wall_history)
    for (WallHistorySlot& slot : h) {
      slot.key = r.pod<std::int32_t>();
      slot.shear = r.vec3();
    }
  p.index_of_id = r.pods<std::uint32_t, LargeArray<std::uint32_t>>();
  s.pair_history.resize(r.count());
  for (PairHistoryRecord& x : s.pair_history) {
    x.id_a = r.pod<std::uint32_t>();
    x.id_b = r.pod<std::uint32_t>();
    x.shear = r.vec3();
  }
  s.wall_motion.resize(r.count());
  for (RigidMotion& m : s.wall_motion) m = read_motion(r);
  s.wall_work = r.pods<double>();
  s.previous_wall_power = r.pods<double>();
  s.ledger = r.pod<EnergyLedger>();
  s.previous_damping_power_forward = r.pod<double>();
  s.previous_wall_dashpot_power = r.pod<double>();
  s.gravity_potential0 = r.pod<double>();
  s.step = r.pod<std::uint64_t>();
  s.time = r.pod<double>();
  s.region_start = r.pods<std::uint32_t>();
  state.servos = r.pods<ServoState>();
  state.has_measurements = r.pod<std::uint8_t>() != 0;
  WindowAccumulator& a = state.window;
  a.steps = r.pod<std::uint64_t>();
  a.step_begin = r.pod<std::uint64_t>();
  a.time_begin = r.pod<double>();
  a.slip_begin = r.pod<double>();
  a.cover_force = r.pods<double>();
  a.casing_force = r.pods<double>();
  a.heat = r.pods<double>();
  a.sector_force = r.pods<double>();
  a.sector_heat = r.pods<double>();
  a.torque = r.pod<double>();
  a.power = r.pod<double>();
  state.windows.resize(r.count());
  for (WindowResult& x : state.windows) x = read_window(r);
  if (!r.at_end()) throw std::runtime_error(path + ": checkpoint has trailing data (corrupt or other version)");
  const std::size_t n = p.position.size();
  if (p.velocity.size() != n || p.id.size() != n || p.wall_history.size() != n || p.index_of_id.size() != n)
    throw std::runtime_error(path + ": checkpoint is corrupt (particle arrays of different lengths)");
  return state;
}

}  // namespace pressdem
