#include "io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "core/particle_fields.hpp"
#include "io/atomic_file.hpp"

namespace pressdem {

namespace {

constexpr char kMagic[16] = "PRESSDEM-CKPT-6";
constexpr std::size_t kChecksumBytes = sizeof(std::uint64_t);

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
  void item(const Vec3& v) { vec3(v); }
  void item(double v) { pod(v); }
  void item(std::uint32_t v) { pod(v); }
  void item(const WallHistory& h) {
    for (const WallHistorySlot& slot : h) {
      pod(slot.key);
      vec3(slot.shear);
    }
  }
  void item(const WallExtraHistory& h) {
    for (const auto& slot : h)
      for (double v : slot) pod(v);
  }
  /// A per-ball field: its count, then each ball's item.
  template <class T, class Alloc>
  void items(const std::vector<T, Alloc>& v) {
    pod<std::uint64_t>(v.size());
    for (const T& x : v) item(x);
  }
  template <class T, class Alloc>
  void pods(const std::vector<T, Alloc>& v) {
    pod<std::uint64_t>(v.size());
    for (const T& x : v) pod(x);
  }
  std::string bytes;
};

/// Bytes of one ball's item of a per-ball field in the file (packed, no padding).
template <class T>
constexpr std::size_t item_bytes() {
  if constexpr (std::is_same_v<T, Vec3>)
    return 3 * sizeof(double);
  else if constexpr (std::is_same_v<T, WallHistory>)
    return kWallSlots * (sizeof(std::int32_t) + 3 * sizeof(double));
  else
    return sizeof(T);
}

/// Optional fields this build knows (OptionalField bits).
constexpr std::uint32_t kKnownOptionalFields =
    OptionalField::insertion_time | OptionalField::wall_extra_history | OptionalField::material;

/// Reads the fields of a checkpoint whose checksum matched. Every count is checked against the
/// bytes left and, where the scene fixes it, against the scene before anything is allocated.
class Reader {
 public:
  Reader(const char* data, std::size_t size, std::string file) : data_(data), size_(size), file_(std::move(file)) {}
  [[noreturn]] void corrupt(const std::string& what) const {
    throw std::runtime_error(file_ + ": checkpoint is inconsistent (" + what + ")");
  }
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (sizeof(T) > size_ - pos_) corrupt("it ends inside a field");
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double finite(const char* what) {
    const double v = pod<double>();
    if (!std::isfinite(v)) corrupt(std::string(what) + " is not finite");
    return v;
  }
  Vec3 vec3() {
    const double x = pod<double>(), y = pod<double>(), z = pod<double>();
    return {x, y, z};
  }
  /// A count of items of item_bytes each that must fit in the bytes left.
  std::size_t count(std::size_t item_bytes, const char* what) {
    const auto n = pod<std::uint64_t>();
    if (item_bytes > 0 && n > (size_ - pos_) / item_bytes)
      corrupt(std::string(what) + ": " + std::to_string(n) + " entries do not fit in the file");
    return static_cast<std::size_t>(n);
  }
  /// A count the scene fixes.
  std::size_t count(std::size_t item_bytes, const char* what, std::size_t expected) {
    const std::size_t n = count(item_bytes, what);
    if (n != expected)
      corrupt(std::string(what) + " has " + std::to_string(n) + " entries, the scene " + std::to_string(expected));
    return n;
  }
  template <class T, class Array = std::vector<T>>
  Array pods(const char* what, std::size_t expected) {
    Array v(count(sizeof(T), what, expected));
    for (T& x : v) x = pod<T>();
    return v;
  }
  void item(Vec3& v) { v = vec3(); }
  void item(double& v) { v = pod<double>(); }
  void item(std::uint32_t& v) { v = pod<std::uint32_t>(); }
  void item(WallHistory& h) {
    for (WallHistorySlot& slot : h) {
      slot.key = pod<std::int32_t>();
      slot.shear = vec3();
    }
  }
  void item(WallExtraHistory& h) {
    for (auto& slot : h)
      for (double& v : slot) v = finite("a wall contact's extra history");
  }
  /// A per-ball field written by Writer::items, of `expected` balls (any count that fits when none).
  template <class T, class Alloc>
  void items(std::vector<T, Alloc>& v, const char* what, std::optional<std::size_t> expected) {
    v.resize(expected ? count(item_bytes<T>(), what, *expected) : count(item_bytes<T>(), what));
    for (T& x : v) item(x);
  }
  bool at_end() const { return pos_ == size_; }

 private:
  const char* data_;
  std::size_t size_;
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
WindowResult read_window(Reader& r, const CheckpointShape& scene) {
  WindowResult x;
  x.step_begin = r.pod<std::uint64_t>();
  x.step_end = r.pod<std::uint64_t>();
  x.time_begin = r.pod<double>();
  x.time_end = r.pod<double>();
  x.cover_pressure = r.pods<double>("a window's cover pressures", scene.covers);
  x.casing_pressure = r.pods<double>("a window's casing pressures", scene.casing_bins);
  x.heat_rate = r.pods<double>("a window's heat rates", scene.heat_bins);
  x.sector_pressure = r.pods<double>("a window's sector pressures", scene.sectors);
  x.sector_heat_flux = r.pods<double>("a window's sector heat fluxes", scene.sectors);
  x.shaft_torque = r.pod<double>();
  x.shaft_power = r.pod<double>();
  x.slip_energy = r.pod<double>();
  x.heat_energy = r.pod<double>();
  x.ledger = r.pod<EnergyLedger>();
  if (x.step_end < x.step_begin) r.corrupt("a window ends before it begins");
  return x;
}

void write_flow(Writer& w, const FlowState& f) {
  w.pod(f.feed.random.state);
  w.pod(f.feed.owed_mass);
  w.pod(f.feed.inserted);
  w.pod(f.feed.inserted_mass);
  w.pod(f.feed.unplaced_mass);
  w.pod(f.feed.short_events);
  w.pod(f.feed.next_radius);
  const FlowAccumulator& a = f.window;
  w.pod(a.step_begin);
  w.pod(a.time_begin);
  for (std::uint64_t n : {a.inserted, a.discharged, a.lost, a.samples}) w.pod(n);
  for (double m : {a.inserted_mass, a.discharged_mass, a.lost_mass, a.unplaced_mass}) w.pod(m);
  w.pods(a.bin_volume);
  w.pods(a.bin_mass);
  w.pods(a.bin_momentum);
  w.pods(a.residence);
  w.pod<std::uint64_t>(f.windows.size());
  for (const FlowWindow& x : f.windows) {
    for (std::uint64_t n : {x.step_begin, x.step_end, x.inserted, x.discharged, x.lost, x.held, x.residence_count}) w.pod(n);
    for (double v : {x.time_begin, x.time_end, x.inserted_mass, x.discharged_mass, x.lost_mass, x.held_mass,
                     x.unplaced_mass, x.throughput, x.residence_mean, x.residence_std})
      w.pod(v);
    w.pods(x.fill_degree);
    w.pods(x.axial_velocity);
    w.pods(x.residence_histogram);
  }
  const FlowTotals& t = f.totals;
  for (std::uint64_t n : {t.initial, t.inserted, t.discharged, t.lost}) w.pod(n);
  for (double m : {t.initial_mass, t.inserted_mass, t.discharged_mass, t.lost_mass}) w.pod(m);
  w.pod(t.first_fed_id);
  w.pod(f.previous_event_step);
}

FlowState read_flow(Reader& r, const CheckpointShape& scene) {
  FlowState f;
  f.feed.random.state = r.pod<std::uint64_t>();
  f.feed.owed_mass = r.finite("the feed's owed mass");
  f.feed.inserted = r.pod<std::uint64_t>();
  f.feed.inserted_mass = r.finite("the feed's mass");
  f.feed.unplaced_mass = r.finite("the feed's unplaced mass");
  f.feed.short_events = r.pod<std::uint64_t>();
  f.feed.next_radius = r.finite("the feed's next radius");
  FlowAccumulator& a = f.window;
  a.step_begin = r.pod<std::uint64_t>();
  a.time_begin = r.finite("the flow window's start");
  for (std::uint64_t* n : {&a.inserted, &a.discharged, &a.lost, &a.samples}) *n = r.pod<std::uint64_t>();
  for (double* m : {&a.inserted_mass, &a.discharged_mass, &a.lost_mass, &a.unplaced_mass}) *m = r.finite("a flow mass");
  a.bin_volume = r.pods<double>("the flow window's bin volumes", scene.flow_bins);
  a.bin_mass = r.pods<double>("the flow window's bin masses", scene.flow_bins);
  a.bin_momentum = r.pods<double>("the flow window's bin momenta", scene.flow_bins);
  a.residence.resize(r.count(sizeof(double), "the flow window's residence times"));
  for (double& x : a.residence) x = r.pod<double>();
  constexpr std::size_t kFlowWindowMinBytes = 7 * 8 + 10 * 8 + 3 * 8;
  f.windows.resize(r.count(kFlowWindowMinBytes, "flow windows"));
  for (FlowWindow& x : f.windows) {
    for (std::uint64_t* n : {&x.step_begin, &x.step_end, &x.inserted, &x.discharged, &x.lost, &x.held, &x.residence_count})
      *n = r.pod<std::uint64_t>();
    for (double* v : {&x.time_begin, &x.time_end, &x.inserted_mass, &x.discharged_mass, &x.lost_mass, &x.held_mass,
                      &x.unplaced_mass, &x.throughput, &x.residence_mean, &x.residence_std})
      *v = r.pod<double>();
    x.fill_degree = r.pods<double>("a flow window's fill degrees", scene.flow_bins);
    x.axial_velocity = r.pods<double>("a flow window's axial velocities", scene.flow_bins);
    x.residence_histogram = r.pods<double>("a flow window's residence histogram", scene.residence_bins);
    if (x.step_end < x.step_begin) r.corrupt("a flow window ends before it begins");
  }
  FlowTotals& t = f.totals;
  for (std::uint64_t* n : {&t.initial, &t.inserted, &t.discharged, &t.lost}) *n = r.pod<std::uint64_t>();
  for (double* m : {&t.initial_mass, &t.inserted_mass, &t.discharged_mass, &t.lost_mass}) *m = r.finite("a flow total");
  t.first_fed_id = r.pod<std::uint32_t>();
  f.previous_event_step = r.pod<std::uint64_t>();
  return f;
}

/// Refuses ids that are not distinct and below next_id (then builds index_of_id from them), and
/// history records naming particles or walls that do not exist: they are used as indices later.
void check_ids(Reader& r, SimulationState& s, std::size_t walls) {
  ParticleStore& p = s.particles;
  const std::size_t n = p.id.size();
  if (p.next_id < n) r.corrupt("the next id " + std::to_string(p.next_id) + " is below the particle count");
  std::vector<bool> seen(p.next_id, false);
  for (std::size_t slot = 0; slot < n; ++slot) {
    const std::uint32_t id = p.id[slot];
    if (id >= p.next_id)
      r.corrupt("particle id " + std::to_string(id) + " out of range 0.." + std::to_string(p.next_id - 1));
    if (seen[id]) r.corrupt("particle id " + std::to_string(id) + " appears twice");
    seen[id] = true;
  }
  p.index_ids();
  const auto present = [&](std::uint32_t id) { return id < p.next_id && p.index_of_id[id] != kNoSlot; };
  for (const PairHistoryRecord& x : s.pair_history)
    if (!present(x.id_a) || !present(x.id_b) || x.id_a == x.id_b)
      r.corrupt("a contact history record names no valid pair");
  for (const WallHistory& h : p.wall_history)
    for (const WallHistorySlot& slot : h)
      if (slot.key < -1 || (slot.key >= 0 && static_cast<std::size_t>(slot.key / 8) >= walls))
        r.corrupt("a wall history slot names wall key " + std::to_string(slot.key));
}

void check_particles(Reader& r, const ParticleStore& p) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!p.position[k].allFinite() || !p.velocity[k].allFinite() || !p.omega[k].allFinite())
      r.corrupt("particle slot " + std::to_string(k) + " has a non-finite position, velocity or spin");
    if (!(p.radius[k] > 0.0) || !(p.mass[k] > 0.0) || !std::isfinite(p.radius[k]) || !std::isfinite(p.mass[k]) ||
        !std::isfinite(p.inv_mass[k]) || !std::isfinite(p.inv_inertia[k]))
      r.corrupt("particle slot " + std::to_string(k) + " has a radius or mass that is not positive and finite");
  }
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error(path + ": no checkpoint file there");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open checkpoint");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": cannot read checkpoint");
  return data;
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < size; ++k) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

std::uint64_t text_hash(const std::string& text) { return fnv1a64(text.data(), text.size()); }

void write_checkpoint(const std::string& path, const RunState& state) {
  Writer w;
  w.bytes.append(kMagic, sizeof kMagic);
  w.pod(state.scene_hash);
  const SimulationState& s = state.simulation;
  const ParticleStore& p = s.particles;
  w.pod(p.next_id);
  w.pod(p.optional_fields);
  for_each_field_of(p, kCheckpointed, [&](const auto&, const auto& array) { w.items(array); });
  w.pod<std::uint64_t>(s.pair_history.size());
  for (const PairHistoryRecord& r : s.pair_history) {
    w.pod(r.id_a);
    w.pod(r.id_b);
    w.vec3(r.shear);
  }
  // A law with extra history (only then): its width, then the records' extra history in their order.
  if (p.holds(OptionalField::wall_extra_history)) {
    w.pod(s.extra_history);
    for (const PairHistoryRecord& r : s.pair_history)
      for (std::uint32_t c = 0; c < s.extra_history; ++c) w.pod(r.extra[c]);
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
  w.pod(static_cast<std::uint8_t>(state.has_flow));
  if (state.has_flow) write_flow(w, state.flow);
  w.pod(fnv1a64(w.bytes.data(), w.bytes.size()));
  write_file_atomically(path, w.bytes);
}

RunState read_checkpoint(const std::string& path, const CheckpointShape& scene) {
  const std::string data = read_whole_file(path);
  constexpr std::size_t kFamily = sizeof "PRESSDEM-CKPT-" - 1;  // the header without its version
  if (data.size() >= sizeof kMagic && std::memcmp(data.data(), kMagic, kFamily) == 0 &&
      std::memcmp(data.data(), kMagic, sizeof kMagic) != 0) {
    std::string found = data.substr(0, strnlen(data.data(), sizeof kMagic));
    for (char& c : found)
      if (c < 0x20 || c > 0x7e) c = '?';
    throw std::runtime_error(path + ": checkpoint format " + found + ", this build reads " + kMagic +
                             ": continue it with the build that wrote it");
  }
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error(path + ": not a pressdem checkpoint (bad header)");
  if (data.size() < sizeof kMagic + kChecksumBytes) throw std::runtime_error(path + ": checkpoint is truncated");
  const std::size_t body = data.size() - kChecksumBytes;
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + body, kChecksumBytes);
  if (stored != fnv1a64(data.data(), body))
    throw std::runtime_error(path + ": checkpoint is damaged or truncated (its checksum does not match its content)");

  Reader r(data.data() + sizeof kMagic, body - sizeof kMagic, path);
  RunState state;
  state.scene_hash = r.pod<std::uint64_t>();
  if (state.scene_hash != scene.scene_hash)
    throw std::runtime_error(path + ": the checkpoint was written by a different scene text than " + scene.scene_file +
                             " (restart needs the scene the run started from)");
  SimulationState& s = state.simulation;
  ParticleStore& p = s.particles;
  p.next_id = r.pod<std::uint32_t>();
  p.optional_fields = r.pod<std::uint32_t>();
  if ((p.optional_fields & ~kKnownOptionalFields) != 0)
    r.corrupt("optional fields " + std::to_string(p.optional_fields) + " are not all known to this build");
  const bool extra = p.holds(OptionalField::wall_extra_history);
  if (extra != (scene.extra_history > 0))
    throw std::runtime_error(path + (extra ? ": the checkpoint holds extra contact history, the scene's contact law keeps none"
                                           : ": the checkpoint holds no extra contact history, the scene's contact law keeps " +
                                                 std::to_string(scene.extra_history) + " per contact") +
                             " (restart needs the contact law the run started with)");
  // Where balls come and go, the first field gives the count and every other field must match it.
  std::size_t n = scene.particles;
  bool counted = !scene.particles_vary;
  for_each_field_of(p, kCheckpointed, [&](const auto& field, auto& array) {
    r.items(array, field.name, counted ? n : std::optional<std::size_t>());
    n = array.size();
    counted = true;
  });
  s.pair_history.resize(r.count(2 * sizeof(std::uint32_t) + 3 * sizeof(double), "contact histories"));
  for (PairHistoryRecord& x : s.pair_history) {
    x.id_a = r.pod<std::uint32_t>();
    x.id_b = r.pod<std::uint32_t>();
    x.shear = r.vec3();
  }
  if (extra) {
    s.extra_history = r.pod<std::uint32_t>();
    if (s.extra_history != scene.extra_history)
      throw std::runtime_error(path + ": the checkpoint holds an extra contact history of " + std::to_string(s.extra_history) +
                               " per contact, the scene's contact law keeps " +
                               std::to_string(scene.extra_history) + " (restart needs the contact law the run started with)");
    for (PairHistoryRecord& x : s.pair_history)
      for (std::uint32_t c = 0; c < s.extra_history; ++c) x.extra[c] = r.finite("a contact's extra history");
  }
  s.wall_motion.resize(r.count(8 * sizeof(double), "wall motions", scene.walls));
  for (RigidMotion& m : s.wall_motion) m = read_motion(r);
  s.wall_work = r.pods<double>("wall works", scene.walls);
  s.previous_wall_power = r.pods<double>("wall powers", scene.walls);
  s.ledger = r.pod<EnergyLedger>();
  s.previous_damping_power_forward = r.pod<double>();
  s.previous_wall_dashpot_power = r.pod<double>();
  s.gravity_potential0 = r.pod<double>();
  s.step = r.pod<std::uint64_t>();
  s.time = r.finite("the time");
  s.region_start.resize(r.count(sizeof(std::uint32_t), "pair region borders"));
  for (std::uint32_t& b : s.region_start) b = r.pod<std::uint32_t>();
  state.servos = r.pods<ServoState>("servo states", scene.servos);
  const auto has_measurements = r.pod<std::uint8_t>();
  if (has_measurements > 1) r.corrupt("the measurement flag is neither 0 nor 1");
  state.has_measurements = has_measurements != 0;
  WindowAccumulator& a = state.window;
  a.steps = r.pod<std::uint64_t>();
  a.step_begin = r.pod<std::uint64_t>();
  a.time_begin = r.pod<double>();
  a.slip_begin = r.pod<double>();
  a.cover_force = r.pods<double>("the window's cover forces", scene.covers);
  a.casing_force = r.pods<double>("the window's casing forces", scene.bins);
  a.heat = r.pods<double>("the window's heat", scene.bins);
  a.sector_force = r.pods<double>("the window's sector forces", scene.sectors);
  a.sector_heat = r.pods<double>("the window's sector heat", scene.sectors);
  a.torque = r.pod<double>();
  a.power = r.pod<double>();
  constexpr std::size_t kWindowMinBytes = 2 * 8 + 2 * 8 + 5 * 8 + 4 * 8 + sizeof(EnergyLedger);
  state.windows.resize(r.count(kWindowMinBytes, "windows"));
  for (WindowResult& x : state.windows) x = read_window(r, scene);
  const auto has_flow = r.pod<std::uint8_t>();
  if (has_flow != static_cast<std::uint8_t>(scene.flow))
    r.corrupt(has_flow > 1 ? "the flow flag is neither 0 nor 1"
                           : has_flow ? "it holds a flow state, the scene has no flow block"
                                      : "it holds no flow state, the scene has a flow block");
  state.has_flow = has_flow != 0;
  if (state.has_flow) state.flow = read_flow(r, scene);
  if (!r.at_end()) r.corrupt("data after the last window");
  check_ids(r, s, scene.walls);
  check_particles(r, p);
  return state;
}

}  // namespace pressdem
