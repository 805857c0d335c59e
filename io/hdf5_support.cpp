#include "io/hdf5_support.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace pressdem::h5 {

void silence() {
  static const bool silenced = H5dont_atexit() >= 0 && H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  (void)silenced;
}

int failure_errno() {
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

bool storage_error(int error) {
  return error == ENOSPC || error == EDQUOT || error == EFBIG || error == EIO || error == EROFS;
}

}  // namespace pressdem::h5
