// Runs a benchmark matrix cell by cell, writing each finished cell atomically and
// re-assembling results.json after each, so a run killed at any moment leaves valid results
// and `--resume` computes only what is missing (docs/results-schema.md).
//
// Output folder:
//   matrix-config.json          the configuration as run (scenes resolved)
//   results.json                every finished cell + derived rankings (docs/results-schema.md)
//   cells/<id>/cell.json        one cell: status, timings, checkpoints with metrics
//   cells/<id>/image.exr, .png  the cell's final image (linear EXR, sRGB preview)
//   cells/<id>/process.log      with the watchdog, what the cell process printed while it
//                               ran a failed cell
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "harness/cell_watchdog.h"
#include "harness/matrix_config.h"

namespace gibench {

struct MatrixOptions {
  std::filesystem::path out;
  std::filesystem::path store;  // reference store
  bool resume = false;
  size_t shard_index = 0, shard_count = 1;
  int threads = 0;
  // Run exactly this cell (one task of a distributed run, docs/distributed.md): the output
  // folder must already hold the same matrix-config.json, a cell with a valid cell.json is
  // skipped, and results.json is left to the merge step, since many tasks share the folder.
  std::optional<size_t> cell_index;
  // When enabled, the computed cells run in a child process, `gibench matrix --worker`, one
  // after another, each with a deadline; a cell that hangs or crashes there is recorded as
  // failed and a new child goes on with the next (harness/cell_watchdog.h). Off here; the
  // command line turns it on by default.
  WatchdogPolicy watchdog;
  // Be that child: run the cells whose indices arrive on file descriptor 3, in the folder's
  // prepared run, reporting on the same descriptor (docs/results-schema.md, "The watchdog").
  // Like --cell, it leaves results.json to its supervisor.
  bool worker = false;
};

struct MatrixSummary {
  size_t cells_in_run = 0;    // this shard's cells
  size_t cells_computed = 0;  // computed now (not resumed)
  size_t cells_failed = 0;
  size_t cells_not_applicable = 0;
  // Ctrl-C stopped the run (harness/interrupt.h): the cells before it are committed, the
  // one in progress (named here, when there was one) was discarded with its folder's files.
  bool interrupted = false;
  std::string interrupted_cell;
};

MatrixSummary run_matrix(const MatrixConfig& config, const MatrixOptions& options);

// Writes `out`/matrix-config.json for a run of `config`, refusing (InputError) a folder that
// holds another run, or this run's when `resume` is false. run_matrix calls it; a distributed
// run calls it once before its tasks start.
void prepare_matrix_output(const MatrixConfig& config, const std::filesystem::path& out,
                           bool resume);

// The cells of `config` that `out` holds no valid cell.json for: what a resumed run computes.
std::vector<CellSpec> uncommitted_cells(const MatrixConfig& config,
                                        const std::filesystem::path& out);

// What a merge found: the configuration's cells and those no shard holds a valid cell.json
// for (a shard not given, a task that never ran or was killed before it wrote its cell).
struct MergeSummary {
  size_t cells_expected = 0;
  std::vector<std::string> missing;  // cell ids, in the configuration's order
};

// Joins shard output folders (same configuration) into `out`, with results.json assembled
// exactly as a single run would have written it. `out` may be one of the shards (the cells
// of a distributed run all live in one folder): its cells stay where they are.
MergeSummary merge_matrix_outputs(const std::vector<std::filesystem::path>& shards,
                                  const std::filesystem::path& out);

// Parses "I/N" with 0 ≤ I < N.
std::pair<size_t, size_t> parse_shard(const std::string& text);

}  // namespace gibench
