// The sbatch scripts of a distributed matrix run (docs/distributed.md): plain bash with
// #SBATCH lines, one job array over the reference manifest, one over the cell manifest (each
// task runs the manifest line numbered SLURM_ARRAY_TASK_ID + 1) and a merge job; and
// submit.sh, which chains them with dependencies exactly as `gibench slurm --submit` does.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gibench {

struct SbatchOptions {
  std::string job_name;                // prefix: gibench-<matrix name>
  std::optional<size_t> max_parallel;  // array throttle: --array=...%K
  std::string partition, constraint;   // empty: the cluster's default
  std::string time_limit;              // --time; empty: the partition's default
  int cpus_per_task = 1;
  std::filesystem::path logs;  // one log file per task
};

// Checks that every option value can go into an #SBATCH line (InputError naming the option
// otherwise), so a refused value stops `gibench slurm` before it writes anything.
void check_sbatch_options(const SbatchOptions& options);

// An array job whose task i runs line i + 1 of `manifest`, for the listed task indices.
// `role` ("references", "cells") names the job and its logs.
std::string array_job_script(const std::string& role, const std::string& what,
                             const std::filesystem::path& manifest,
                             const std::vector<size_t>& tasks, const SbatchOptions& options);

// The job that joins the cells in `out` into out/results.json (and writes the report, once
// gibench has a report subcommand).
std::string merge_job_script(const std::filesystem::path& gibench_binary,
                             const std::filesystem::path& out, const SbatchOptions& options);

// One job to submit, waiting for an earlier one.
struct JobStep {
  std::string role;  // "references", "cells", "merge"
  std::filesystem::path script;
  std::optional<size_t> after;  // index of the step it depends on
  // afterok: only when every task of `after` succeeded (cells need their references), and
  // cancelled otherwise instead of pending forever; afterany: once `after` ended in any way
  // (the merge joins whatever cells were committed).
  bool needs_success = false;
};

// sbatch's arguments for `step`, given the id of the job it waits for.
std::vector<std::string> sbatch_arguments(const JobStep& step, const std::string& after_job_id);

// A bash script that submits `steps` in order with their dependencies and prints the job ids.
std::string submit_script(const std::vector<JobStep>& steps);

}  // namespace gibench
