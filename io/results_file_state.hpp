#pragma once
/// The inside of ResultsFile (io/results_file.hpp), shared by its sources: results_file.cpp (writing)
/// and results_file_restart.cpp (reopening and truncation). Not for other users.
#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/hdf5_support.hpp"
#include "io/results_file.hpp"

namespace pressdem {

using h5::H5Id;
using h5::file_type;
using h5::memory_type;
using h5::type_class;

/// Values per chunk of the extendible datasets (32 KiB of doubles); also the rows a dataset buffers
/// before it writes them.
constexpr hsize_t kChunkValues = 4096;
/// Room (bytes) kept free for HDF5's metadata by every write (see State::require_room).
constexpr std::uint64_t kMetadataRoom = 1 << 20;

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
    const int error = h5::failure_errno();
    if (h5::storage_error(error)) throw std::runtime_error("cannot write " + path + ": " + std::strerror(error));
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

  /// Adds the paths of the per-window datasets (2-D, growing) under group_path, "" for the root.
  void find_profiles(const std::string& group_path, std::vector<std::string>& found) const;
  /// Cuts every per-window dataset to the first `kept` windows (their buffers must be written).
  void cut_profiles(hsize_t kept);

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

  // ---- reopening (results_file_restart.cpp) ----

  /// Reopens the time series and cuts them to the shortest.
  void reopen_series();
  /// Reopens /windows/* and cuts them and the per-window datasets to the shortest.
  void reopen_windows();
  /// Lists the snapshots; a group without its time attribute (written last) is removed.
  void reopen_snapshots();
};

}  // namespace pressdem
