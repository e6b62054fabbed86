#include "harness/slurm_script.h"

#include <fmt/format.h>

#include "common/input_error.h"
#include "harness/slurm_manifest.h"

namespace gibench {

namespace fs = std::filesystem;

namespace {

// An #SBATCH option value. sbatch splits these lines on white space unless a value is in
// double quotes, and treats a backslash as an escape, so anything beyond a plain word is
// quoted and the characters that quoting cannot carry are refused.
std::string sbatch_value(const std::string& option, const std::string& value) {
  bool plain = !value.empty();
  for (char c : value) {
    if (c == '"' || c == '\\' || c == '\n' || c == '\r')
      throw InputError(option, value,
                       "cannot go into an #SBATCH line (no double quotes, backslashes or line "
                       "breaks)");
    if (!std::isalnum(static_cast<unsigned char>(c)) &&
        std::string_view("/._-+,=:@").find(c) == std::string_view::npos)
      plain = false;
  }
  return plain ? value : "\"" + value + "\"";
}

// Text for a comment line: a line break in a matrix name or path must not end the comment
// and start a command.
std::string one_line(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return out;
}

// A log file pattern: '%' is Slurm's replacement character (%A job, %a task, %j job id), so
// a literal one in the folder's name is doubled.
std::string log_pattern(const fs::path& logs, const std::string& file_pattern) {
  std::string folder;
  for (char c : logs.string()) folder += c == '%' ? std::string("%%") : std::string(1, c);
  return folder + "/" + file_pattern;
}

std::string common_header(const std::string& role, const SbatchOptions& options,
                          bool pinned_to_node_type) {
  std::string out;
  out += fmt::format("#SBATCH --job-name={}\n",
                     sbatch_value("--job-name", options.job_name + "-" + role));
  out += fmt::format("#SBATCH --cpus-per-task={}\n", options.cpus_per_task);
  if (!options.partition.empty())
    out += fmt::format("#SBATCH --partition={}\n", sbatch_value("--partition", options.partition));
  if (pinned_to_node_type && !options.constraint.empty())
    out +=
        fmt::format("#SBATCH --constraint={}\n", sbatch_value("--constraint", options.constraint));
  if (!options.time_limit.empty())
    out += fmt::format("#SBATCH --time={}\n", sbatch_value("--time-limit", options.time_limit));
  return out;
}

}  // namespace

void check_sbatch_options(const SbatchOptions& options) {
  sbatch_value("--job-name", options.job_name);
  if (!options.partition.empty()) sbatch_value("--partition", options.partition);
  if (!options.constraint.empty()) sbatch_value("--constraint", options.constraint);
  if (!options.time_limit.empty()) sbatch_value("--time-limit", options.time_limit);
  sbatch_value("--out", log_pattern(options.logs, "x"));
}

std::string array_job_script(const std::string& role, const std::string& what,
                             const fs::path& manifest, const std::vector<size_t>& tasks,
                             const SbatchOptions& options) {
  std::string array = array_ranges(tasks);
  if (options.max_parallel) array += fmt::format("%{}", *options.max_parallel);
  std::string out = "#!/bin/bash\n";
  out += fmt::format("# {}. Written by `gibench slurm` (docs/distributed.md).\n", one_line(what));
  out += fmt::format("# Task i runs line i + 1 of {}.\n", one_line(manifest.string()));
  out += common_header(role, options, true);
  out += fmt::format("#SBATCH --array={}\n", array);
  out += fmt::format("#SBATCH --output={}\n",
                     sbatch_value("--out", log_pattern(options.logs, role + "-%A_%a.out")));
  // A preempted or failed node requeues the task; its earlier attempt committed nothing (a
  // cell is committed by its cell.json, written last and atomically), so the rerun starts the
  // cell afresh. Appending keeps every attempt's log.
  out += "#SBATCH --requeue\n#SBATCH --open-mode=append\n";
  out += "set -euo pipefail\n";
  out += fmt::format("manifest={}\n", shell_quote(manifest.string()));
  out += ": \"${SLURM_ARRAY_TASK_ID:?this script runs as a Slurm array task}\"\n";
  out += "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$manifest\")\n";
  out += "if [ -z \"$line\" ]; then\n";
  out += "  echo \"gibench: $manifest has no line for task $SLURM_ARRAY_TASK_ID\" >&2\n";
  out += "  exit 2\n";
  out += "fi\n";
  out += "echo \"task $SLURM_ARRAY_TASK_ID on $(hostname): $line\"\n";
  // The manifest's lines are commands whose every argument is shell-quoted by gibench.
  out += "eval \"$line\"\n";
  return out;
}

std::string merge_job_script(const fs::path& gibench_binary, const fs::path& out_folder,
                             const SbatchOptions& options) {
  std::string out = "#!/bin/bash\n";
  out += fmt::format("# Joins the cells of {} into its results.json. Written by `gibench slurm`.\n",
                     one_line(out_folder.string()));
  out += common_header("merge", options, false);
  out += fmt::format("#SBATCH --output={}\n",
                     sbatch_value("--out", log_pattern(options.logs, "merge-%j.out")));
  out += "set -euo pipefail\n";
  out += fmt::format("{} merge {} --out {}\n", shell_quote(gibench_binary), shell_quote(out_folder),
                     shell_quote(out_folder));
  // `gibench merge` also writes DIR/report.html once results.json is complete.
  return out;
}

std::vector<std::string> sbatch_arguments(const JobStep& step, const std::string& after_job_id) {
  std::vector<std::string> args = {"--parsable"};
  if (step.after) {
    args.push_back(fmt::format("--dependency={}:{}", step.needs_success ? "afterok" : "afterany",
                               after_job_id));
    if (step.needs_success) args.push_back("--kill-on-invalid-dep=yes");
  }
  args.push_back(step.script.string());
  return args;
}

std::string submit_script(const std::vector<JobStep>& steps) {
  std::string out = "#!/usr/bin/env bash\n";
  out += "# Submits this distributed matrix run, exactly as `gibench slurm --submit` does.\n";
  out += "set -euo pipefail\n";
  out += "submit() {  # prints the job id (sbatch --parsable prints id[;cluster])\n";
  out += "  local id\n  id=$(sbatch \"$@\") || return\n  echo \"${id%%;*}\"\n}\n";
  std::string summary;
  for (const JobStep& step : steps) {
    const std::string after = step.after ? "\"$" + steps[*step.after].role + "\"" : "";
    std::string command;
    for (const std::string& arg : sbatch_arguments(step, "@AFTER@")) {
      std::string word = arg == step.script.string() ? shell_quote(arg) : arg;
      const size_t at = word.find("@AFTER@");
      if (at != std::string::npos) word.replace(at, 7, after);
      command += " " + word;
    }
    out += fmt::format("{}=$(submit{})\n", step.role, command);
    summary += fmt::format("{}{} job ${}", summary.empty() ? "" : ", ", step.role, step.role);
  }
  out += fmt::format("echo \"submitted: {}\"\n", summary);
  return out;
}

}  // namespace gibench
