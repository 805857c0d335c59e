#include "io/results_file.hpp"

#include <hdf5.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "core/particle_store.hpp"

namespace pressdem {
namespace {

/// Values per chunk of the extendible datasets (32 KiB of doubles); also the rows a dataset buffers
/// before it writes them.
constexpr hsize_t kChunkValues = 4096;
/// Room (bytes) kept free for HDF5's metadata by every write (see State::require_room).
constexpr std::uint64_t kMetadataRoom = 1 << 20;

/// Owner of one HDF5 identifier, closed by its close function.
class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Id() = default;
  H5Id(hid_t id, Closer closer) noexcept : id_(id), closer_(closer) {}
  H5Id(H5Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  H5Id& operator=(H5Id&& o) noexcept {
    if (this != &o) {
      release();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~H5Id() { release(); }
  hid_t get() const noexcept { return id_; }
  /// Closes now; returns the close function's status (negative: failure).
  herr_t release() noexcept {
    const herr_t r = id_ >= 0 ? closer_(id_) : 0;
    id_ = H5I_INVALID_HID;
    return r;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Turns off HDF5's printing of its error stack (failures become exceptions naming the file) and its
/// clean-up at exit, which crashes on a file whose close failed (a full disk; HDF5 1.10). Every
/// results file is closed by its ResultsFile, so the clean-up has nothing else to do.
void silence_hdf5() {
  static const bool silenced = H5dont_atexit() >= 0 && H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  (void)silenced;
}

/// The errno a failed HDF5 call left on its error stack (the file driver records "errno = N"), or 0.
int hdf5_errno() {
  int found = 0;
  const H5E_walk2_t visit = [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
    const char* at = e->desc ? std::strstr(e->desc, "errno = ") : nullptr;
    if (!at) return 0;
    *static_cast<int*>(data) = std::atoi(at + 8);
    return 1;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, visit, &found);
  return found;
}

/// Errors of the storage rather than of the file's content.
bool storage_error(int error) {
  return error == ENOSPC || error == EDQUOT || error == EFBIG || error == EIO || error == EROFS;
}

template <class T> hid_t memory_type();
template <> hid_t memory_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t memory_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t memory_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <class T> hid_t file_type();
template <> hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <> hid_t file_type<std::uint32_t>() { return H5T_STD_U32LE; }
template <class T> H5T_class_t type_class() { return std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER; }

/// A dataset growing along its first dimension: [rows] (width 0) or [rows, width].
template <class T>
struct Extendible {
  std::string path;
  H5Id dataset;
  hsize_t width = 0;
  hsize_t rows_on_disk = 0;
  hsize_t chunk_rows = 1;
  std::string unit;
  std::vector<T> pending;  ///< whole rows not yet written

  hsize_t values_per_row() const { return std::max<hsize_t>(width, 1); }
};

}  // namespace

struct ResultsFile::State {
  struct Series {
    Extendible<double> data;
    double staged = 0.0;
    bool has_staged = false;
  };
  struct Windows {
    Extendible<std::int64_t> step_begin, step_end;
    Extendible<double> time_begin, time_end;
  };

  std::string path;
  H5Id file;  // declared before the datasets: destroyed after them
  std::map<std::string, Series, std::less<>> series;  ///< by name under /timeseries
  std::size_t rows = 0;                               ///< committed time series rows
  std::map<std::string, Extendible<double>, std::less<>> profiles;  ///< 2-D per-window datasets by path
  std::optional<Windows> windows;
  std::vector<SnapshotInfo> snapshots;

  mutable bool failed = false;  ///< an HDF5 call failed: close() then writes nothing more

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("results file '" + path + "': " + what);
  }
  /// After a failed HDF5 call: "cannot write PATH: REASON" when the storage failed (a full disk),
  /// else what failed, with the system's reason where HDF5 recorded one.
  [[noreturn]] void hdf5_failed(const std::string& what) const {
    failed = true;
    const int error = hdf5_errno();
    if (storage_error(error)) throw std::runtime_error("cannot write " + path + ": " + std::strerror(error));
    fail("cannot " + what + (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
  }
  H5Id own(hid_t id, H5Id::Closer closer, const std::string& what) const {
    if (id < 0) hdf5_failed(what);
    return H5Id(id, closer);
  }
  void check(herr_t status, const std::string& what) const {
    if (status < 0) hdf5_failed(what);
  }
  void require_absolute(const std::string& object) const {
    if (object.empty() || object.front() != '/' || (object.size() > 1 && object.back() == '/'))
      fail("HDF5 path '" + object + "' must start with '/' and not end with it");
  }

  /// True when every component of the absolute path exists.
  bool exists(const std::string& object) const {
    for (std::size_t slash = object.find('/', 1);; slash = object.find('/', slash + 1)) {
      const std::string prefix = object.substr(0, slash);
      if (prefix.size() > 1 && H5Lexists(file.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (slash == std::string::npos) return true;
    }
  }

  /// Link creation property list that creates missing groups on the way.
  H5Id intermediate_groups() const {
    H5Id lcpl = own(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "create a link property list");
    check(H5Pset_create_intermediate_group(lcpl.get(), 1), "set intermediate group creation");
    return lcpl;
  }

  /// Names of the members of a group, in name order.
  std::vector<std::string> members(const std::string& group_path) const {
    H5Id group = own(H5Gopen2(file.get(), group_path.c_str(), H5P_DEFAULT), H5Gclose, "open group '" + group_path + "'");
    H5G_info_t info;
    check(H5Gget_info(group.get(), &info), "list group '" + group_path + "'");
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t n = H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      if (n < 0) fail("cannot list group '" + group_path + "'");
      std::string name(static_cast<std::size_t>(n) + 1, '\0');
      if (H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT) != n)
        fail("cannot list group '" + group_path + "'");
      name.resize(static_cast<std::size_t>(n));
      names.push_back(std::move(name));
    }
    return names;
  }

  // ---- attributes ----

  void write_attribute(hid_t object, const std::string& object_path, const std::string& name, hid_t stored_type,
                       hid_t memory, const void* value) const {
    const std::string what = "attribute '" + name + "' of '" + object_path + "'";
    const htri_t present = H5Aexists(object, name.c_str());
    check(present, "look up " + what);
    if (present > 0) check(H5Adelete(object, name.c_str()), "replace " + what);
    H5Id space = own(H5Screate(H5S_SCALAR), H5Sclose, "create the dataspace of " + what);
    H5Id attr = own(H5Acreate2(object, name.c_str(), stored_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    "create " + what);
    check(H5Awrite(attr.get(), memory, value), "write " + what);
  }
  /// Null-terminated fixed-length UTF-8 string.
  void write_attribute(hid_t object, const std::string& object_path, const std::string& name,
                       const std::string& value) const {
    H5Id type = own(H5Tcopy(H5T_C_S1), H5Tclose, "create a string type");
    check(H5Tset_size(type.get(), value.size() + 1), "size a string type");
    check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "pad a string type");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "set a string type's character set");
    write_attribute(object, object_path, name, type.get(), type.get(), value.c_str());
  }
  /// 1-D array of null-terminated fixed-length UTF-8 strings, as long as the longest plus one.
  void write_attribute(hid_t object, const std::string& object_path, const std::string& name,
                       std::span<const std::string> values) const {
    const std::string what = "attribute '" + name + "' of '" + object_path + "'";
    std::size_t width = 1;
    for (const std::string& v : values) width = std::max(width, v.size() + 1);
    std::string packed(width * values.size(), '\0');
    for (std::size_t k = 0; k < values.size(); ++k) packed.replace(k * width, values[k].size(), values[k]);
    H5Id type = own(H5Tcopy(H5T_C_S1), H5Tclose, "create a string type");
    check(H5Tset_size(type.get(), width), "size a string type");
    check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "pad a string type");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "set a string type's character set");
    const htri_t present = H5Aexists(object, name.c_str());
    check(present, "look up " + what);
    if (present > 0) check(H5Adelete(object, name.c_str()), "replace " + what);
    const hsize_t count = values.size();
    H5Id space = own(H5Screate_simple(1, &count, nullptr), H5Sclose, "create the dataspace of " + what);
    H5Id attr = own(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    "create " + what);
    if (count > 0) check(H5Awrite(attr.get(), type.get(), packed.data()), "write " + what);
  }
  template <class T>
  void write_attribute(hid_t object, const std::string& object_path, const std::string& name, T value) const {
    write_attribute(object, object_path, name, file_type<T>(), memory_type<T>(), &value);
  }

  std::string read_string_attribute(hid_t object, const std::string& object_path, const std::string& name) const {
    const std::string what = "attribute '" + name + "' of '" + object_path + "'";
    H5Id attr = own(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open " + what);
    H5Id type = own(H5Aget_type(attr.get()), H5Tclose, "read the type of " + what);
    if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0)
      fail(what + " is not a fixed-length string");
    std::string text(H5Tget_size(type.get()), '\0');
    check(H5Aread(attr.get(), type.get(), text.data()), "read " + what);
    text.resize(text.find('\0') == std::string::npos ? text.size() : text.find('\0'));
    return text;
  }
  template <class T>
  T read_attribute(hid_t object, const std::string& object_path, const std::string& name) const {
    const std::string what = "attribute '" + name + "' of '" + object_path + "'";
    H5Id attr = own(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "open " + what);
    T value{};
    check(H5Aread(attr.get(), memory_type<T>(), &value), "read " + what);
    return value;
  }

  // ---- fixed datasets ----

  /// Creates dataset name under loc (dims: its shape) holding data, with a unit attribute.
  template <class T>
  void write_fixed(hid_t loc, const std::string& dataset_path, const char* name, std::vector<hsize_t> dims,
                   const T* data, const std::string& unit) const {
    H5Id space = own(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                     "create the dataspace of '" + dataset_path + "'");
    H5Id lcpl = intermediate_groups();
    H5Id ds = own(H5Dcreate2(loc, name, file_type<T>(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                  "create dataset '" + dataset_path + "'");
    if (H5Sget_simple_extent_npoints(space.get()) > 0)
      check(H5Dwrite(ds.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
            "write dataset '" + dataset_path + "'");
    write_attribute(ds.get(), dataset_path, "unit", unit);
  }

  // ---- extendible datasets ----

  template <class T>
  Extendible<T> create_extendible(const std::string& dataset_path, hsize_t width, std::string_view unit) const {
    Extendible<T> e;
    e.path = dataset_path;
    e.width = width;
    e.unit = unit;
    e.chunk_rows = std::max<hsize_t>(1, kChunkValues / e.values_per_row());
    const int rank = width > 0 ? 2 : 1;
    const hsize_t dims[2] = {0, width}, max_dims[2] = {H5S_UNLIMITED, width}, chunk[2] = {e.chunk_rows, width};
    H5Id space = own(H5Screate_simple(rank, dims, max_dims), H5Sclose, "create the dataspace of '" + dataset_path + "'");
    H5Id dcpl = own(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create a dataset property list");
    check(H5Pset_chunk(dcpl.get(), rank, chunk), "set the chunks of '" + dataset_path + "'");
    H5Id lcpl = intermediate_groups();
    e.dataset = own(H5Dcreate2(file.get(), dataset_path.c_str(), file_type<T>(), space.get(), lcpl.get(), dcpl.get(),
                               H5P_DEFAULT),
                    H5Dclose, "create dataset '" + dataset_path + "'");
    write_attribute(e.dataset.get(), dataset_path, "unit", e.unit);
    return e;
  }

  /// Opens an extendible dataset of an earlier run, with its unit attribute.
  template <class T>
  Extendible<T> open_extendible(const std::string& dataset_path) const {
    Extendible<T> e;
    e.path = dataset_path;
    e.dataset = own(H5Dopen2(file.get(), dataset_path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset '" + dataset_path + "'");
    H5Id type = own(H5Dget_type(e.dataset.get()), H5Tclose, "read the type of '" + dataset_path + "'");
    H5Id space = own(H5Dget_space(e.dataset.get()), H5Sclose, "read the shape of '" + dataset_path + "'");
    H5Id dcpl = own(H5Dget_create_plist(e.dataset.get()), H5Pclose, "read the layout of '" + dataset_path + "'");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    hsize_t dims[2] = {0, 0}, max_dims[2] = {0, 0}, chunk[2] = {1, 1};
    if (rank < 1 || rank > 2 || H5Tget_class(type.get()) != type_class<T>() || H5Pget_layout(dcpl.get()) != H5D_CHUNKED)
      fail("dataset '" + dataset_path + "' is not an extendible dataset of this writer");
    H5Sget_simple_extent_dims(space.get(), dims, max_dims);
    H5Pget_chunk(dcpl.get(), rank, chunk);
    if (max_dims[0] != H5S_UNLIMITED) fail("dataset '" + dataset_path + "' cannot grow");
    e.width = rank == 2 ? dims[1] : 0;
    e.rows_on_disk = dims[0];
    e.chunk_rows = chunk[0];
    e.unit = read_string_attribute(e.dataset.get(), dataset_path, "unit");
    return e;
  }

  template <class T>
  void require_width(const Extendible<T>& e, hsize_t width) const {
    if (e.width != width)
      fail("dataset '" + e.path + "' has " + (e.width ? std::to_string(e.width) + " values per row" : "one value per row") +
           ", appended " + std::to_string(width ? width : 1));
  }
  template <class T>
  void require_unit(const Extendible<T>& e, std::string_view unit) const {
    if (e.unit != unit) fail("dataset '" + e.path + "' has unit '" + e.unit + "', appended with '" + std::string(unit) + "'");
  }

  template <class T>
  void push(Extendible<T>& e, const T* row) const {
    e.pending.insert(e.pending.end(), row, row + e.values_per_row());
    if (e.pending.size() >= e.chunk_rows * e.values_per_row()) {
      require_room(flush_bytes());
      write_pending(e);
    }
  }

  template <class T>
  void write_pending(Extendible<T>& e) const {
    const hsize_t n = e.pending.size() / e.values_per_row();
    if (n == 0) return;
    const int rank = e.width > 0 ? 2 : 1;
    const hsize_t dims[2] = {e.rows_on_disk + n, e.width}, start[2] = {e.rows_on_disk, 0}, count[2] = {n, e.width};
    check(H5Dset_extent(e.dataset.get(), dims), "extend dataset '" + e.path + "'");
    H5Id file_space = own(H5Dget_space(e.dataset.get()), H5Sclose, "read the shape of '" + e.path + "'");
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
          "select rows of '" + e.path + "'");
    H5Id memory_space = own(H5Screate_simple(rank, count, nullptr), H5Sclose, "create a memory dataspace");
    check(H5Dwrite(e.dataset.get(), memory_type<T>(), memory_space.get(), file_space.get(), H5P_DEFAULT, e.pending.data()),
          "write rows of '" + e.path + "'");
    e.rows_on_disk += n;
    e.pending.clear();
  }

  template <class T>
  void truncate(Extendible<T>& e, hsize_t rows_kept) const {
    const hsize_t dims[2] = {rows_kept, e.width};
    check(H5Dset_extent(e.dataset.get(), dims), "shorten dataset '" + e.path + "'");
    e.rows_on_disk = rows_kept;
  }

  template <class T>
  std::vector<T> read_rows(const Extendible<T>& e) const {
    std::vector<T> values(e.rows_on_disk);
    if (!values.empty())
      check(H5Dread(e.dataset.get(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
            "read dataset '" + e.path + "'");
    return values;
  }

  void write_buffers() {
    for (auto& [name, s] : series) write_pending(s.data);
    for (auto& [name, p] : profiles) write_pending(p);
    if (windows) {
      write_pending(windows->step_begin);
      write_pending(windows->step_end);
      write_pending(windows->time_begin);
      write_pending(windows->time_end);
    }
  }

  /// Bytes the next writes may put on disk: every buffered row twice over (a partly written chunk
  /// is rewritten whole), two chunks per dataset and kMetadataRoom for HDF5's own structures.
  std::uint64_t flush_bytes() const {
    std::uint64_t bytes = kMetadataRoom, datasets = 0;
    const auto add = [&](const auto& e) {
      bytes += 2 * e.pending.size() * sizeof(e.pending.front());
      ++datasets;
    };
    for (const auto& [name, x] : series) add(x.data);
    for (const auto& [name, p] : profiles) add(p);
    if (windows) {
      add(windows->step_begin);
      add(windows->step_end);
      add(windows->time_begin);
      add(windows->time_end);
    }
    return bytes + datasets * 2 * kChunkValues * sizeof(double);
  }

  /// Refuses to write when the disk holding the file has less than `bytes` free: HDF5 writes in place,
  /// and a write that fails half-way through leaves a file that no longer opens.
  void require_room(std::uint64_t bytes) const {
    struct statvfs disk;
    const std::string folder = std::filesystem::path(path).parent_path().string();
    if (::statvfs(folder.empty() ? "." : folder.c_str(), &disk) != 0) return;  // no figure: let the writes tell
    if (static_cast<std::uint64_t>(disk.f_bavail) * disk.f_frsize >= bytes) return;
    failed = true;
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(ENOSPC));
  }

  void flush() {
    require_room(flush_bytes());
    write_buffers();
    check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flush");
  }

  /// Adds the paths of the per-window datasets (2-D, growing) under group_path, which is "" for the root.
  void find_profiles(const std::string& group_path, std::vector<std::string>& found) const {
    for (const std::string& name : members(group_path.empty() ? "/" : group_path)) {
      const std::string path = group_path + "/" + name;
      if (path == "/timeseries" || path == "/windows" || path == "/snapshots") continue;
      H5Id object = own(H5Oopen(file.get(), path.c_str(), H5P_DEFAULT), H5Oclose, "open object '" + path + "'");
      if (H5Iget_type(object.get()) == H5I_GROUP) {
        find_profiles(path, found);
      } else if (H5Iget_type(object.get()) == H5I_DATASET) {
        H5Id space = own(H5Dget_space(object.get()), H5Sclose, "read the shape of '" + path + "'");
        hsize_t dims[2], max_dims[2];
        if (H5Sget_simple_extent_ndims(space.get()) == 2 && H5Sget_simple_extent_dims(space.get(), dims, max_dims) == 2 &&
            max_dims[0] == H5S_UNLIMITED)
          found.push_back(path);
      }
    }
  }

  /// Cuts every per-window dataset to the first `kept` windows (their buffers must be written).
  void cut_profiles(hsize_t kept) {
    std::vector<std::string> paths;
    find_profiles("", paths);
    for (const std::string& path : paths) {
      auto it = profiles.find(path);
      if (it == profiles.end()) it = profiles.emplace(path, open_extendible<double>(path)).first;
      if (it->second.rows_on_disk > kept) truncate(it->second, kept);
    }
  }

  /// File access of every results file: the HDF5 1.8 format. It stores large attributes (the scene
  /// text) and large groups efficiently, and unlike the 1.10 "latest" format (superblock 3) it does
  /// not mark the file as open for writing, which would leave the file of a killed run unreadable
  /// until `h5clear -s` is run on it.
  H5Id file_access() const {
    H5Id fapl = own(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create a file access property list");
    check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "set the file format");
    return fapl;
  }

  /// Opens the existing group or dataset an attribute goes on.
  H5Id attribute_owner(const std::string& object, const std::string& name) const {
    require_absolute(object);
    if (!exists(object)) fail("no group or dataset '" + object + "' to put attribute '" + name + "' on");
    return own(H5Oopen(file.get(), object.c_str(), H5P_DEFAULT), H5Oclose, "open object '" + object + "'");
  }

  // ---- reopening ----

  /// Reopens the time series and cuts them to the shortest.
  void reopen_series() {
    if (!exists("/timeseries")) return;
    hsize_t shortest = 0;
    for (const std::string& name : members("/timeseries")) {
      Series s{open_extendible<double>("/timeseries/" + name)};
      require_width(s.data, 0);
      shortest = series.empty() ? s.data.rows_on_disk : std::min(shortest, s.data.rows_on_disk);
      series.emplace(name, std::move(s));
    }
    for (auto& [name, s] : series)
      if (s.data.rows_on_disk > shortest) truncate(s.data, shortest);
    rows = shortest;
  }

  /// Reopens /windows/* and cuts them and the per-window datasets to the shortest.
  void reopen_windows() {
    if (!exists("/windows")) return;
    Windows w{open_extendible<std::int64_t>("/windows/step_begin"), open_extendible<std::int64_t>("/windows/step_end"),
              open_extendible<double>("/windows/time_begin"), open_extendible<double>("/windows/time_end")};
    const hsize_t shortest = std::min({w.step_begin.rows_on_disk, w.step_end.rows_on_disk, w.time_begin.rows_on_disk,
                                       w.time_end.rows_on_disk});
    for (auto* e : {&w.step_begin, &w.step_end}) {
      require_width(*e, 0);
      if (e->rows_on_disk > shortest) truncate(*e, shortest);
    }
    for (auto* e : {&w.time_begin, &w.time_end}) {
      require_width(*e, 0);
      if (e->rows_on_disk > shortest) truncate(*e, shortest);
    }
    windows = std::move(w);
    cut_profiles(shortest);
  }

  /// Lists the snapshots; a group without its time attribute (written last) is removed.
  void reopen_snapshots() {
    if (!exists("/snapshots")) return;
    for (const std::string& name : members("/snapshots")) {
      const std::string group_path = "/snapshots/" + name;
      H5Id group = own(H5Gopen2(file.get(), group_path.c_str(), H5P_DEFAULT), H5Gclose, "open group '" + group_path + "'");
      if (H5Aexists(group.get(), "time") <= 0) {
        group.release();
        check(H5Ldelete(file.get(), group_path.c_str(), H5P_DEFAULT), "remove unfinished snapshot '" + group_path + "'");
        continue;
      }
      const std::string position = group_path + "/position";
      H5Id ds = own(H5Dopen2(file.get(), position.c_str(), H5P_DEFAULT), H5Dclose, "open dataset '" + position + "'");
      H5Id space = own(H5Dget_space(ds.get()), H5Sclose, "read the shape of '" + position + "'");
      hsize_t dims[2] = {0, 0};
      H5Sget_simple_extent_dims(space.get(), dims, nullptr);
      snapshots.push_back({group_path, read_attribute<std::int64_t>(group.get(), group_path, "step"),
                           read_attribute<double>(group.get(), group_path, "time"), static_cast<std::size_t>(dims[0])});
    }
  }
};

ResultsFile::ResultsFile(std::string path, std::unique_ptr<State> state) : path_(std::move(path)), s_(std::move(state)) {}
ResultsFile::ResultsFile(ResultsFile&&) noexcept = default;

ResultsFile& ResultsFile::operator=(ResultsFile&& other) noexcept {
  if (this != &other) {
    close_reporting();
    path_ = std::move(other.path_);
    s_ = std::move(other.s_);
  }
  return *this;
}

ResultsFile::~ResultsFile() { close_reporting(); }

void ResultsFile::close_reporting() noexcept {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
  }
}

ResultsFile::State& ResultsFile::state() const {
  if (!s_) throw std::runtime_error("results file '" + path_ + "': used after close()");
  return *s_;
}

const std::string& ResultsFile::path() const { return path_; }

ResultsFile ResultsFile::create(const std::string& path, const RunInfo& info) {
  silence_hdf5();
  auto s = std::make_unique<State>();
  s->path = path;
  s->require_room(kMetadataRoom + info.scene_text.size());
  H5Id fapl = s->file_access();
  s->file = s->own(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose, "create the file");
  const hid_t root = s->file.get();
  s->write_attribute(root, "/", "engine_version", info.engine_version);
  s->write_attribute(root, "/", "git_commit", info.git_commit);
  s->write_attribute(root, "/", "scene", info.scene_text);
  s->write_attribute(root, "/", "threads", static_cast<std::int64_t>(info.threads));
  s->write_attribute(root, "/", "start_time", info.start_time);
  return ResultsFile(path, std::move(s));
}

ResultsFile ResultsFile::open_append(const std::string& path) {
  silence_hdf5();
  auto s = std::make_unique<State>();
  s->path = path;
  s->require_room(kMetadataRoom);
  H5Id fapl = s->file_access();
  s->file = s->own(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), H5Fclose, "open the file for appending");
  s->reopen_series();
  s->reopen_windows();
  s->reopen_snapshots();
  return ResultsFile(path, std::move(s));
}

void ResultsFile::append_series(std::string_view name, double value, std::string_view unit) {
  State& s = state();
  auto it = s.series.find(name);
  if (it == s.series.end()) {
    const std::string n(name);
    if (s.rows > 0)
      s.fail("time series '" + n + "' is new at row " + std::to_string(s.rows) +
             ": every series needs a value in every row from the first on");
    if (n.empty() || n.find('/') != std::string::npos) s.fail("time series name '" + n + "' is empty or holds '/'");
    it = s.series.emplace(n, State::Series{s.create_extendible<double>("/timeseries/" + n, 0, unit)}).first;
  }
  State::Series& series = it->second;
  s.require_unit(series.data, unit);
  if (series.has_staged)
    s.fail("time series '" + series.data.path + "' got two values in row " + std::to_string(s.rows));
  series.staged = value;
  series.has_staged = true;
}

void ResultsFile::end_row() {
  State& s = state();
  if (s.series.empty()) s.fail("end_row() without any append_series()");
  std::string missing;
  for (const auto& [name, series] : s.series)
    if (!series.has_staged) missing += (missing.empty() ? "" : ", ") + name;
  if (!missing.empty()) s.fail("row " + std::to_string(s.rows) + " lacks a value of the time series " + missing);
  for (auto& [name, series] : s.series) {
    s.push(series.data, &series.staged);
    series.has_staged = false;
  }
  ++s.rows;
}

std::size_t ResultsFile::series_rows() const { return state().rows; }

void ResultsFile::append_row(const std::string& path, std::span<const double> row, const std::string& unit,
                             std::span<const std::string> columns) {
  State& s = state();
  if (row.empty()) s.fail("empty row appended to '" + path + "'");
  if (!columns.empty() && columns.size() != row.size())
    s.fail(std::to_string(columns.size()) + " column names for rows of " + std::to_string(row.size()) + " in '" + path + "'");
  auto it = s.profiles.find(path);
  if (it == s.profiles.end()) {
    s.require_absolute(path);
    const bool existed = s.exists(path);
    Extendible<double> e = existed ? s.open_extendible<double>(path) : s.create_extendible<double>(path, row.size(), unit);
    if (!existed && !columns.empty()) s.write_attribute(e.dataset.get(), path, "columns", columns);
    it = s.profiles.emplace(path, std::move(e)).first;
  }
  s.require_width(it->second, row.size());
  s.require_unit(it->second, unit);
  s.push(it->second, row.data());
}

void ResultsFile::append_window(std::int64_t step_begin, std::int64_t step_end, double time_begin, double time_end) {
  State& s = state();
  if (!s.windows)
    s.windows = State::Windows{s.create_extendible<std::int64_t>("/windows/step_begin", 0, "1"),
                               s.create_extendible<std::int64_t>("/windows/step_end", 0, "1"),
                               s.create_extendible<double>("/windows/time_begin", 0, "s"),
                               s.create_extendible<double>("/windows/time_end", 0, "s")};
  s.push(s.windows->step_begin, &step_begin);
  s.push(s.windows->step_end, &step_end);
  s.push(s.windows->time_begin, &time_begin);
  s.push(s.windows->time_end, &time_end);
}

void ResultsFile::write_array(const std::string& path, std::span<const double> values, const std::string& unit) {
  State& s = state();
  s.require_room(s.flush_bytes() + values.size() * sizeof(double));
  s.require_absolute(path);
  if (!s.exists(path)) {
    s.write_fixed(s.file.get(), path, path.c_str(), {values.size()}, values.data(), unit);
    return;
  }
  H5Id ds = s.own(H5Dopen2(s.file.get(), path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset '" + path + "'");
  H5Id space = s.own(H5Dget_space(ds.get()), H5Sclose, "read the shape of '" + path + "'");
  hsize_t dims[1] = {0};
  const bool same_shape = H5Sget_simple_extent_ndims(space.get()) == 1 &&
                          H5Sget_simple_extent_dims(space.get(), dims, nullptr) == 1 && dims[0] == values.size();
  if (!same_shape)
    s.fail("dataset '" + path + "' exists with another shape than [" + std::to_string(values.size()) + "]");
  if (!values.empty())
    s.check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
            "write dataset '" + path + "'");
  s.write_attribute(ds.get(), path, "unit", unit);
}

void ResultsFile::write_attribute(const std::string& object, const std::string& name, const std::string& value) {
  const State& s = state();
  s.write_attribute(s.attribute_owner(object, name).get(), object, name, value);
}

void ResultsFile::write_attribute(const std::string& object, const std::string& name, double value) {
  const State& s = state();
  s.write_attribute(s.attribute_owner(object, name).get(), object, name, value);
}

void ResultsFile::write_attribute(const std::string& object, const std::string& name,
                                  std::span<const std::string> values) {
  const State& s = state();
  s.write_attribute(s.attribute_owner(object, name).get(), object, name, values);
}

void ResultsFile::write_int_attribute(const std::string& object, const std::string& name, std::int64_t value) {
  const State& s = state();
  s.write_attribute(s.attribute_owner(object, name).get(), object, name, value);
}

SnapshotInfo ResultsFile::write_snapshot(std::int64_t step, double time, const ParticleStore& particles) {
  State& s = state();
  const std::size_t n = particles.size();
  const std::string which = "snapshot of step " + std::to_string(step);
  if (particles.velocity.size() != n || particles.omega.size() != n || particles.radius.size() != n ||
      particles.id.size() != n || particles.index_of_id.size() != n)
    s.fail(which + ": particle arrays of different lengths");
  std::vector<std::size_t> slot(n);  // row k holds particle id k
  for (std::size_t k = 0; k < n; ++k) {
    slot[k] = particles.index_of_id[k];
    if (slot[k] >= n || particles.id[slot[k]] != k) s.fail(which + ": particle ids are not 0..N-1");
  }
  s.require_room(s.flush_bytes() + 2 * n * (9 * sizeof(double) + sizeof(double) + sizeof(std::uint32_t)));
  char group_path[32];
  std::snprintf(group_path, sizeof group_path, "/snapshots/%06zu", s.snapshots.size());
  const std::string g = group_path;
  H5Id lcpl = s.intermediate_groups();
  H5Id group = s.own(H5Gcreate2(s.file.get(), group_path, lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                     "create group '" + g + "'");
  const hid_t loc = group.get();
  std::vector<double> rows(3 * n);
  const auto vectors = [&](const char* name, std::span<const Vec3> v, const char* unit) {
    for (std::size_t k = 0; k < n; ++k) std::copy_n(v[slot[k]].data(), 3, &rows[3 * k]);
    s.write_fixed(loc, g + "/" + name, name, {n, 3}, rows.data(), unit);
  };
  vectors("position", particles.position, "m");
  vectors("velocity", particles.velocity, "m/s");
  vectors("omega", particles.omega, "rad/s");
  for (std::size_t k = 0; k < n; ++k) rows[k] = particles.radius[slot[k]];
  s.write_fixed(loc, g + "/radius", "radius", {n}, rows.data(), "m");
  std::vector<std::uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  s.write_fixed(loc, g + "/id", "id", {n}, ids.data(), "1");
  s.write_attribute(loc, g, "step", step);  // time last: open_append takes a group without it as unfinished
  s.write_attribute(loc, g, "time", time);
  s.snapshots.push_back({g, step, time, n});
  return s.snapshots.back();
}

const std::vector<SnapshotInfo>& ResultsFile::snapshots() const { return state().snapshots; }

namespace {

/// Rows before the first whose step is after `step`.
template <class T>
hsize_t rows_up_to(const std::vector<T>& steps, std::int64_t step) {
  const auto after = std::find_if(steps.begin(), steps.end(), [&](T s) { return s > static_cast<T>(step); });
  return static_cast<hsize_t>(after - steps.begin());
}

}  // namespace

void ResultsFile::truncate_after(std::int64_t step) {
  State& s = state();
  s.require_room(s.flush_bytes());
  s.write_buffers();
  if (!s.series.empty()) {
    const auto steps = s.series.find("step");
    if (steps == s.series.end()) s.fail("truncate_after() needs the time series 'step'");
    const hsize_t kept = rows_up_to(s.read_rows(steps->second.data), step);
    for (auto& [name, series] : s.series)
      if (series.data.rows_on_disk > kept) s.truncate(series.data, kept);
    s.rows = kept;
  }
  if (s.windows) {
    const hsize_t kept = rows_up_to(s.read_rows(s.windows->step_end), step);
    for (auto* e : {&s.windows->step_begin, &s.windows->step_end})
      if (e->rows_on_disk > kept) s.truncate(*e, kept);
    for (auto* e : {&s.windows->time_begin, &s.windows->time_end})
      if (e->rows_on_disk > kept) s.truncate(*e, kept);
    s.cut_profiles(kept);
  }
  while (!s.snapshots.empty() && s.snapshots.back().step > step) {
    const std::string& group = s.snapshots.back().group;
    s.check(H5Ldelete(s.file.get(), group.c_str(), H5P_DEFAULT), "remove snapshot '" + group + "'");
    s.snapshots.pop_back();
  }
  s.check(H5Fflush(s.file.get(), H5F_SCOPE_GLOBAL), "flush");
}

void ResultsFile::flush() { state().flush(); }

void ResultsFile::abandon() noexcept {
  if (!s_) return;
  s_->failed = true;
  close_reporting();
}

void ResultsFile::close() {
  if (!s_) return;
  const std::unique_ptr<State> s = std::move(s_);
  if (s->failed) return;  // the file and its datasets close as s goes; errors there are not news
  s->flush();
  s->series.clear();
  s->profiles.clear();
  s->windows.reset();
  if (s->file.release() < 0) s->fail("cannot close the file");
}

}  // namespace pressdem
