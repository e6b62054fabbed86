// The plan of a distributed matrix run (docs/distributed.md): one shell command per cell
// index (the manifest), one per reference that is missing from the shared store, and the
// cells that hold no committed cell.json yet. The same plan drives Slurm job arrays,
// Kubernetes Indexed Jobs and a render farm's command list: task i runs manifest line i + 1.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "harness/matrix_config.h"

namespace gibench {

// Where the run lives and what each task is given. Every path is absolute: tasks start on
// other machines, in other working directories, and see the same shared file system.
struct DistributedRun {
  std::filesystem::path gibench_binary;
  std::filesystem::path out;          // the shared output folder (cells, results.json)
  std::filesystem::path config_copy;  // out/matrix-config.json: what every task runs
  std::filesystem::path store;        // the shared reference store
  int threads_per_task = 1;
  std::vector<std::pair<std::string, std::string>>
      watchdog_options;  // option, value: given to every cell command
};

struct DistributedPlan {
  std::vector<std::string> cell_commands;       // index = cell index
  std::vector<size_t> missing_cells;            // cell indices without a valid cell.json
  std::vector<std::string> reference_commands;  // one per distinct missing reference
  std::vector<std::string> notes;               // references that cannot be built, and why
};

// Plans `config` (whose configuration `run.config_copy` holds) against what `run.out` and
// `run.store` already contain. A reference is planned only when a missing cell needs it (an
// applicable algorithm on its scene) and it is not intact in the store; identical references
// (same store key) are planned once. A scene whose reference cannot be built is left to its
// cells, which record the failure exactly as a local run does.
DistributedPlan plan_distributed_run(const MatrixConfig& config, const DistributedRun& run);

// POSIX shell quoting: the text as one word for sh and bash, whatever it holds.
std::string shell_quote(const std::string& text);

// Slurm's --array syntax for sorted, distinct indices: "0-3,5,8-9".
std::string array_ranges(const std::vector<size_t>& indices);

}  // namespace gibench
