// The gibench subcommands. Each returns the process exit code: 0 success, 1 a failed run,
// 2 bad usage or input (InputError, reported by main).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "harness/check_runner.h"
#include "harness/matrix_runner.h"
#include "harness/pin_maker.h"
#include "harness/pin_verification.h"
#include "harness/reference_store.h"
#include "harness/render_job.h"
#include "harness/slurm_command.h"
#include "harness/stress_runner.h"

namespace gibench {

struct RenderOutputOptions {
  std::filesystem::path output;  // FILE.exr; FILE.png and FILE.json are written beside it
  bool variance_channels = false;
  float exposure = 0.0f;
};

// `gibench render`; with algorithm "all", every algorithm that can model the scene renders
// it to FILE.<algorithm>.exr and those that cannot are listed with their missing features.
int render_command(const RenderRequest& request, const RenderOutputOptions& output);

// `gibench reference`: reuse or build the scene's reference in the store, or import an
// external EXR.
int reference_command(const ReferenceRequest& request,
                      const std::optional<std::filesystem::path>& store_option,
                      const std::optional<std::filesystem::path>& external);

// `gibench reference --pin`: make a pinned reference (docs/references.md).
int pin_command(const PinRequest& request);

// `gibench reference --verify`: render the pins in `pinned_folder` that `selection` chooses
// afresh and test each against its pinned image. Exit code 1 when any pin disagrees.
int verify_pins_command(const std::filesystem::path& pinned_folder, const PinSelection& selection,
                        const VerifyOptions& options);

// `gibench matrix`: the benchmark matrix from a configuration file or the embedded default.
// Exit code 1 when any cell failed.
int matrix_command(const std::optional<std::filesystem::path>& config_file,
                   const std::filesystem::path& scenes_folder, const MatrixOptions& options);

// `gibench merge`: shard outputs into one. Exit 1 when cells are missing, unless
// `allow_incomplete` (the merged results.json and report are written either way).
int merge_command(const std::vector<std::filesystem::path>& shards,
                  const std::filesystem::path& out, bool allow_incomplete);

// `gibench report DIR [-o FILE]`: the HTML report of a matrix output folder (default
// DIR/report.html).
int report_command(const std::filesystem::path& folder,
                   const std::optional<std::filesystem::path>& output);

// `gibench algorithms [--json]`
int algorithms_command(bool as_json, bool as_markdown);

// `gibench scenes [DIR] [--json]`
int scenes_command(const std::filesystem::path& folder, bool as_json);

// `gibench export --format mitsuba SCENE -o FILE.xml`: the scene as Mitsuba 3 XML with its
// meshes in FILE-meshes/ (docs/scene-format.md, "Exporting to Mitsuba 3"). A scene Mitsuba
// cannot render the same is refused (exit 2) before anything is written.
int export_command(const std::filesystem::path& scene_file, const std::string& format,
                   const std::filesystem::path& out);

// `gibench check`: the statistical gates of a check suite (docs/check.md). Exit code 1 when
// a gate fails (with --update-baselines: when the baselines were not written).
int check_command(const std::filesystem::path& suite_file, const CheckOptions& options);
// `gibench stress`: the stress cases (docs/stress.md). Exit code 1 when any case fails (with
// --mutate: when any broken input passes).
int stress_command(const StressOptions& options);

}  // namespace gibench
