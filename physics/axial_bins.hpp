#pragma once
/// Equal-width bins along the z axis; contacts outside the range count in the end bins so that
/// sums over bins equal sums over all contacts.
#include <algorithm>
#include <cmath>
#include <vector>

namespace pressdem {

struct AxialBins {
  double z_min = 0.0;   ///< m
  double z_max = 1.0;   ///< m
  double width = 0.025; ///< nominal bin width (m); the last bin may be shorter

  int count() const noexcept { return std::max(1, static_cast<int>(std::ceil((z_max - z_min) / width - 1e-9))); }
  int bin_of(double z) const noexcept { return bin_of(z, count()); }
  /// The same, given count() (for loops that know it).
  int bin_of(double z, int count) const noexcept {
    return std::clamp(static_cast<int>(std::floor((z - z_min) / width)), 0, count - 1);
  }
  /// Bin edges (m), count() + 1 values.
  std::vector<double> edges() const {
    std::vector<double> e;
    for (int k = 0; k < count(); ++k) e.push_back(z_min + k * width);
    e.push_back(z_max);
    return e;
  }
};

}  // namespace pressdem
