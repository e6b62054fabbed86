#include <cstdio>

#include "harness/commands.h"
#include "harness/matrix_runner.h"

namespace gibench {

int matrix_command(const std::optional<std::filesystem::path>& config_file,
                   const std::filesystem::path& scenes_folder, const MatrixOptions& options) {
  const MatrixConfig config =
      config_file ? load_matrix_config(*config_file) : default_matrix_config(scenes_folder);
  const MatrixSummary summary = run_matrix(config, options);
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
  return summary.cells_failed > 0 ? 1 : 0;
}

int merge_command(const std::vector<std::filesystem::path>& shards,
                  const std::filesystem::path& out) {
  merge_matrix_outputs(shards, out);
  std::printf("merged %zu shard folders -> %s\n", shards.size(),
              (out / "results.json").string().c_str());
  return 0;
}

}  // namespace gibench
