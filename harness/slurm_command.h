// `gibench slurm`: a benchmark matrix as Slurm job arrays (docs/distributed.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gibench {

struct SlurmCommandOptions {
  std::filesystem::path config;  // the matrix configuration
  std::filesystem::path out;     // shared output folder
  std::optional<std::filesystem::path> store;
  std::optional<size_t> max_parallel;  // tasks of one array running at once
  std::string partition, constraint, time_limit;
  int cpus_per_task = 1;
  // {"--watchdog", F}, {"--watchdog-seconds", S} for every task's `gibench matrix --cell`, checked
  // (docs/distributed.md, "Cells that hang"); empty: the tasks' default watchdog.
  std::vector<std::pair<std::string, std::string>> watchdog_options;
  bool submit = false;  // false: write the scripts only
};

// Writes out/matrix-config.json (once: a later call must give the same configuration), the
// cell and reference manifests, the sbatch scripts and submit.sh under out/slurm/, and with
// `submit` submits them: the missing references, then the cells without a committed
// cell.json, then the merge job. Exit code 0; bad input is an InputError (exit 2).
int slurm_command(const SlurmCommandOptions& options);

}  // namespace gibench
