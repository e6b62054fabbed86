#include "harness/slurm_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/image_io.h"
#include "common/input_error.h"
#include "common/output_folder.h"
#include "harness/matrix_runner.h"
#include "harness/reference_store.h"
#include "harness/slurm_manifest.h"
#include "harness/slurm_script.h"
#include "harness/slurm_submit.h"

namespace gibench {

namespace fs = std::filesystem;

namespace {

// Job names show in squeue; keep them to letters, digits, '-', '_' and '.'.
std::string job_name_for(const std::string& matrix_name) {
  std::string out = "gibench-";
  for (char c : matrix_name)
    out +=
        std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ? c : '_';
  return out;
}

std::string lines(const std::vector<std::string>& commands) {
  std::string out;
  for (const std::string& command : commands) out += command + "\n";
  return out;
}

}  // namespace

int slurm_command(const SlurmCommandOptions& options) {
  if (options.submit && !program_on_path("sbatch"))
    throw InputError("--submit", "",
                     "sbatch is not on PATH (is this a Slurm login node?); without --submit "
                     "gibench slurm only writes the scripts");
  if (options.max_parallel && *options.max_parallel == 0)
    throw InputError("--max-parallel", "0", "give at least 1");

  // Absolute paths throughout: the tasks start elsewhere, in other working directories.
  const MatrixConfig config = load_matrix_config(fs::absolute(options.config).lexically_normal());
  DistributedRun run;
  run.out = fs::absolute(options.out).lexically_normal();
  run.store = fs::absolute(reference_store_folder(options.store)).lexically_normal();
  run.gibench_binary = fs::read_symlink("/proc/self/exe");
  run.config_copy = run.out / "matrix-config.json";
  run.threads_per_task = options.cpus_per_task;
  run.watchdog_options = options.watchdog_options;
  const fs::path slurm = run.out / "slurm";
  // The manifests hold one command per line, so no path in them may break a line.
  auto require_one_line = [](const std::string& option, const fs::path& path) {
    if (path.string().find_first_of("\n\r") != std::string::npos)
      throw InputError(option, path.string(), "a path in a manifest cannot hold a line break");
  };
  require_one_line("--out", run.out);
  require_one_line("--store", run.store);
  require_one_line("gibench", run.gibench_binary);
  for (const fs::path& scene : config.scenes) require_one_line("scenes", scene);

  SbatchOptions sbatch;
  sbatch.job_name = job_name_for(config.name);
  sbatch.max_parallel = options.max_parallel;
  sbatch.partition = options.partition;
  sbatch.constraint = options.constraint;
  sbatch.time_limit = options.time_limit;
  sbatch.cpus_per_task = options.cpus_per_task;
  sbatch.logs = slurm / "logs";
  check_sbatch_options(sbatch);

  require_writable_folder("--out", run.out);
  require_writable_folder("--store", run.store);
  // Written once, here, before any task starts: the tasks only read it (run_matrix --cell).
  prepare_matrix_output(config, run.out, /*resume=*/true);

  const DistributedPlan plan = plan_distributed_run(config, run);
  for (const std::string& note : plan.notes)
    std::fprintf(stderr, "gibench: note: %s\n", note.c_str());
  fs::create_directories(sbatch.logs);
  write_text_file_atomically(slurm / "manifest.txt", lines(plan.cell_commands));

  // Scripts of an earlier call that this one does not need are removed, so the folder never
  // offers a stale script to submit.
  std::vector<JobStep> steps;
  const fs::path references_script = slurm / "references.sbatch";
  const fs::path cells_script = slurm / "cells.sbatch";
  std::error_code ignored;
  if (!plan.reference_commands.empty()) {
    std::vector<size_t> tasks(plan.reference_commands.size());
    for (size_t i = 0; i < tasks.size(); ++i) tasks[i] = i;
    write_text_file_atomically(slurm / "references.txt", lines(plan.reference_commands));
    write_text_file_atomically(
        references_script,
        array_job_script("references",
                         fmt::format("Builds the missing references of matrix '{}' into {}",
                                     config.name, run.store.string()),
                         slurm / "references.txt", tasks, sbatch));
    steps.push_back({"references", references_script, std::nullopt, false});
  } else {
    fs::remove(slurm / "references.txt", ignored);
    fs::remove(references_script, ignored);
  }
  if (!plan.missing_cells.empty()) {
    write_text_file_atomically(
        cells_script,
        array_job_script("cells",
                         fmt::format("Runs the uncommitted cells of matrix '{}' into {}",
                                     config.name, run.out.string()),
                         slurm / "manifest.txt", plan.missing_cells, sbatch));
    std::optional<size_t> after;
    if (!steps.empty()) after = steps.size() - 1;
    steps.push_back({"cells", cells_script, after, true});
  } else {
    fs::remove(cells_script, ignored);
  }
  const fs::path merge_script = slurm / "merge.sbatch";
  write_text_file_atomically(merge_script, merge_job_script(run.gibench_binary, run.out, sbatch));
  std::optional<size_t> after_cells;
  if (!plan.missing_cells.empty()) after_cells = steps.size() - 1;
  steps.push_back({"merge", merge_script, after_cells, false});
  const fs::path submit_file = slurm / "submit.sh";
  write_text_file_atomically(submit_file, submit_script(steps));
  fs::permissions(submit_file,
                  fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);

  const size_t cells = plan.cell_commands.size();
  std::printf("slurm: matrix %s: %zu cells, %zu to run (%zu committed), %zu references to build\n",
              config.name.c_str(), cells, plan.missing_cells.size(),
              cells - plan.missing_cells.size(), plan.reference_commands.size());
  std::printf("  manifest: %s\n", (slurm / "manifest.txt").string().c_str());
  for (const JobStep& step : steps)
    std::printf("  %s job: %s\n", step.role.c_str(), step.script.string().c_str());
  if (!options.submit) {
    std::printf("  submit with: bash %s\n", shell_quote(submit_file.string()).c_str());
    return 0;
  }

  nlohmann::json jobs = nlohmann::json::object();
  std::vector<std::string> ids;
  std::string submitted;
  for (const JobStep& step : steps) {
    try {
      ids.push_back(run_sbatch(sbatch_arguments(step, step.after ? ids[*step.after] : "")));
    } catch (const std::exception& e) {
      // Jobs already queued wait on this one or run harmlessly; say which, so they can be
      // cancelled (scancel) before submitting again.
      throw std::runtime_error(std::string(e.what()) +
                               (submitted.empty() ? "" : "; already submitted: " + submitted));
    }
    jobs[step.role] = ids.back();
    submitted += fmt::format("{}{} job {}", submitted.empty() ? "" : ", ", step.role, ids.back());
  }
  write_text_file_atomically(slurm / "jobs.json", jobs.dump(2) + "\n");
  std::printf("  submitted: %s\n", submitted.c_str());
  std::printf("  results: %s once the merge job has run\n",
              (run.out / "results.json").string().c_str());
  return 0;
}

}  // namespace gibench
