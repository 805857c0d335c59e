#pragma once
/// Stability guards: limits that stop (or warn about) a run going numerically wrong.
#include <stdexcept>
#include <string>

namespace pressdem {

enum class GuardAction { stop, warn };

struct GuardConfig {
  double max_overlap_fraction = 0.5;  ///< overlap / smaller radius above which the guard trips (-)
  double max_energy_residual = 0.05;  ///< |ledger residual| / energy scale above which it trips (-)
  GuardAction action = GuardAction::stop;
};

/// Thrown when a guard trips with action `stop`; what() is the full diagnostic for the user.
class GuardTripped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pressdem
