#pragma once
/// Sweeps: a scene declares `sweep: {key: PATH, values: [...]}`; each value makes one case, a full
/// scene of its own written into its own results folder. Cases run several at once on one machine
/// (cases x threads not above the cores) and, under mpirun, shared among the ranks.
#include <string>
#include <vector>

namespace pressdem {

struct SweepCase {
  int index = 0;
  std::string value;        ///< the swept value as written in the scene
  std::string scene_text;   ///< the case's complete scene (no sweep block)
  std::string folder;       ///< its results folder
  int value_line = 0;       ///< line of the value in the sweep file's sweep.values (1-based)
};

struct SweepPlan {
  std::string key;                 ///< dotted path of the swept key
  std::string folder;              ///< folder of the sweep (cases are subfolders)
  int threads_per_case = 1;
  int parallel_cases = 0;          ///< 0 = cores / threads_per_case
  std::vector<SweepCase> cases;
};

/// Expands the sweep of a scene text (SceneError when it has none or the key path is wrong).
SweepPlan expand_sweep(const std::string& text, const std::string& file);

/// Parses case c of a sweep read from `file`; a SceneError names the value's line in sweep.values.
struct Scene;
Scene parse_sweep_case(const SweepPlan& plan, const SweepCase& c, const std::string& file);

struct SweepOptions {
  std::string executable;   ///< the pressdem binary to run each case with
  bool quiet = true;
};

/// Runs the cases of this rank (OMPI_COMM_WORLD_RANK/SIZE or PMI_RANK/SIZE, else rank 0 of 1),
/// then rank 0 gathers summary.csv and summary.h5. Returns the exit status.
int run_sweep(const std::string& scene_path, const SweepOptions& options);

}  // namespace pressdem
