#pragma once
/// Small helpers over the HDF5 C API shared by the results file's sources: an owner of identifiers,
/// the HDF5 types of the C++ types written, and the error handling (no printing, errno of a failure).
#include <hdf5.h>

#include <cstdint>
#include <type_traits>
#include <utility>

namespace pressdem::h5 {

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
void silence();
/// The errno a failed HDF5 call left on its error stack (the file driver records "errno = N"), or 0.
int failure_errno();
/// Errors of the storage rather than of the file's content.
bool storage_error(int error);

template <class T> hid_t memory_type();
template <> inline hid_t memory_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t memory_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t memory_type<std::uint32_t>() { return H5T_NATIVE_UINT32; }
template <class T> hid_t file_type();
template <> inline hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> inline hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <> inline hid_t file_type<std::uint32_t>() { return H5T_STD_U32LE; }
template <class T> inline H5T_class_t type_class() { return std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER; }

}  // namespace pressdem::h5
