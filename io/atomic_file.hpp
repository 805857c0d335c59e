#pragma once
/// Writing a whole file so that readers and a crash only ever see the old or the new version.
#include <cstddef>
#include <string>
#include <string_view>

namespace pressdem {

/// Writes bytes to path.tmp, fsyncs it and renames it over path. On any failure (a full disk, a
/// read-only folder) removes path.tmp, leaves path as it was and throws std::runtime_error
/// "cannot write PATH: REASON" (REASON: strerror of the failing call).
void write_file_atomically(const std::string& path, std::string_view bytes);

}  // namespace pressdem
