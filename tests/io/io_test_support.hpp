#pragma once
/// Helpers of the io tests: an output folder, and a reader of results files that uses the HDF5 C
/// API directly (independent of the writer under test).
#include <hdf5.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pressdem::test {

/// Folder for the files of one test: $PRESSDEM_IO_TEST_DIR/name (set by ctest), else under the
/// system temporary folder. Created empty.
inline std::filesystem::path output_dir(const std::string& name) {
  const char* root = std::getenv("PRESSDEM_IO_TEST_DIR");
  const std::filesystem::path dir =
      (root ? std::filesystem::path(root) : std::filesystem::temp_directory_path() / "pressdem_io_tests") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Owner of one HDF5 identifier.
class Handle {
 public:
  Handle(hid_t id, herr_t (*closer)(hid_t), const std::string& what) : id_(id), closer_(closer) {
    if (id < 0) throw std::runtime_error("test reader: cannot " + what);
  }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*closer_)(hid_t);
};

inline Handle open_read_only(const std::string& path) {
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
}

/// True when every component of the absolute path exists (H5Lexists on each, as HDF5 requires).
inline bool path_exists(hid_t file, const std::string& path) {
  for (std::size_t slash = path.find('/', 1);; slash = path.find('/', slash + 1)) {
    const std::string prefix = path.substr(0, slash);
    if (prefix.size() > 1 && H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
  }
}

template <class T> hid_t native();
template <> inline hid_t native<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t native<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t native<std::uint32_t>() { return H5T_NATIVE_UINT32; }

inline std::vector<hsize_t> shape(hid_t file, const std::string& path) {
  Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
  Handle space(H5Dget_space(ds.get()), H5Sclose, "get the space of " + path);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space.get())));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

/// The whole dataset, row-major.
template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path) {
  std::size_t count = 1;
  for (const hsize_t d : shape(file, path)) count *= d;
  std::vector<T> values(count);
  Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
  if (count > 0 && H5Dread(ds.get(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error("test reader: cannot read " + path);
  return values;
}

template <class T>
T read_attribute(hid_t file, const std::string& object, const std::string& name) {
  Handle attr(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "open attribute " + name + " of " + object);
  T value{};
  if (H5Aread(attr.get(), native<T>(), &value) < 0) throw std::runtime_error("test reader: cannot read " + name);
  return value;
}

inline std::string read_string_attribute(hid_t file, const std::string& object, const std::string& name) {
  Handle attr(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "open attribute " + name + " of " + object);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "get the type of " + name);
  std::string text(H5Tget_size(type.get()), '\0');
  if (H5Aread(attr.get(), type.get(), text.data()) < 0) throw std::runtime_error("test reader: cannot read " + name);
  return text.substr(0, text.find('\0'));
}

inline std::string unit_of(hid_t file, const std::string& dataset) {
  return read_string_attribute(file, dataset, "unit");
}

}  // namespace pressdem::test
