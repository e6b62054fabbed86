#include <cstdio>

#include "common/counted.h"
#include "common/json_reader.h"
#include "harness/commands.h"
#include "harness/interrupt.h"
#include "harness/matrix_runner.h"
#include "reports/report_writer.h"

namespace gibench {

namespace {

// The report of a finished run. Its failure is the run's failure (exit 1), but it comes
// after results.json is complete, so `gibench report` can retry it.
bool write_matrix_report(const std::filesystem::path& out) {
  try {
    const ReportResult report = write_report(out);
    std::printf("report: %.1f MB -> %s\n", static_cast<double>(report.bytes) / 1e6,
                report.file.string().c_str());
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gibench: the report failed: %s\n", e.what());
    return false;
  }
}

}  // namespace

int matrix_command(const std::optional<std::filesystem::path>& config_file,
                   const std::filesystem::path& scenes_folder, const MatrixOptions& options) {
  // Resuming, or running one cell, without --config works on the folder's own run, whatever
  // configuration it was (its scene paths were resolved when it started). The watchdog's
  // cell process runs that way (docs/results-schema.md, "The watchdog").
  const std::filesystem::path saved = options.out / "matrix-config.json";
  const bool folder_run = options.resume || options.cell_index.has_value() || options.worker;
  const MatrixConfig config = config_file ? load_matrix_config(*config_file)
                              : folder_run && std::filesystem::exists(saved)
                                  ? parse_matrix_config(load_json_file(saved), saved.string(), "")
                                  : default_matrix_config(scenes_folder);
  const MatrixSummary summary = run_matrix(config, options);
  if (options.worker) return 0;  // its cells' records say how they went
  if (summary.interrupted) {
    std::fflush(stdout);
    std::fprintf(stderr,
                 "gibench: interrupted: kept %s computed now, of %zu in the run, in %s "
                 "(results.json lists every committed cell; --resume finishes the run)\n",
                 counted(summary.cells_computed, "completed cell").c_str(), summary.cells_in_run,
                 (options.out / "cells").string().c_str());
    if (!summary.interrupted_cell.empty())
      std::fprintf(stderr, "gibench: discarded the unfinished cell %s (its folder removed)\n",
                   summary.interrupted_cell.c_str());
    return kInterruptedExitCode;
  }
  if (options.cell_index) {
    std::printf("matrix %s: cell %zu %s -> %s\n", config.name.c_str(), *options.cell_index,
                summary.cells_computed == 0 ? "was already committed"
                : summary.cells_failed > 0  ? "failed"
                                            : "computed",
                (options.out / "cells").string().c_str());
    return summary.cells_failed > 0 ? 1 : 0;
  }
  std::printf("matrix %s: %zu cells (%zu computed now, %zu not applicable, %zu failed) -> %s\n",
              config.name.c_str(), summary.cells_in_run, summary.cells_computed,
              summary.cells_not_applicable, summary.cells_failed,
              (options.out / "results.json").string().c_str());
  const bool report_ok = write_matrix_report(options.out);
  return summary.cells_failed > 0 || !report_ok ? 1 : 0;
}

int merge_command(const std::vector<std::filesystem::path>& shards,
                  const std::filesystem::path& out, bool allow_incomplete) {
  const MergeSummary merged = merge_matrix_outputs(shards, out);
  const size_t present = merged.cells_expected - merged.missing.size();
  std::printf("merged %s: %zu of %s -> %s\n", counted(shards.size(), "shard folder").c_str(),
              present, counted(merged.cells_expected, "cell").c_str(),
              (out / "results.json").string().c_str());
  const bool report_ok = write_matrix_report(out);
  if (merged.missing.empty()) return report_ok ? 0 : 1;
  // Name a few: enough to find the task that did not run, not a wall of ids.
  std::string first;
  for (size_t i = 0; i < std::min<size_t>(merged.missing.size(), 5); ++i)
    first += (i ? ", " : "") + merged.missing[i];
  if (merged.missing.size() > 5) first += ", ...";
  std::fprintf(stderr, "gibench merge: %s missing (%s): %s\n",
               counted(merged.missing.size(), "cell is", "cells are").c_str(), first.c_str(),
               allow_incomplete ? "the merged results are incomplete (--allow-incomplete)"
                                : "give every shard folder, or --allow-incomplete to accept a "
                                  "partial result");
  return allow_incomplete && report_ok ? 0 : 1;
}

}  // namespace gibench
