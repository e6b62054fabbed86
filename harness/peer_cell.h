// One matrix cell rendered by a peer renderer (harness/peer_renderer.h): the scene exported
// into the cell's folder, the peer run under the cell's budget, its renders combined into
// one film and a checkpoint after each (docs/peers.md). The matrix runner turns the result
// into a cell record exactly as it does for its own algorithms' renders.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/film.h"
#include "common/metrics.h"
#include "common/scene.h"
#include "common/settings.h"
#include "harness/budget.h"
#include "harness/peer_renderer.h"

namespace gibench {

// Why the peer cannot render `scene` exactly, one sentence each; empty when it can.
std::vector<std::string> peer_obstacles(const PeerRendererInfo& peer, const Scene& scene);

struct PeerCheckpoint {
  uint64_t samples_per_pixel = 0;  // so far
  double render_seconds = 0.0;     // so far
  uint64_t nonfinite_values = 0;   // so far
  RgbImage mean;                   // the renders so far, weighted by their samples per pixel
};

struct PeerCellRun {
  // The final image as a film: each pixel holds the sum of the renders' means times their
  // samples per pixel and that many samples, so its mean is the combined estimate. A peer
  // returns only means, so the film's per-sample variance is not an estimate (zero) and the
  // record says so.
  Film film{1, 1};
  std::vector<PeerCheckpoint> checkpoints;
  nlohmann::json record;  // the cell's "peer" object (docs/results-schema.md)
  int threads = 0;
  double export_seconds = 0.0;
};

// `cell_folder` is the cell's folder; the export and the peer's files go into a subfolder.
// Throws std::runtime_error (or InputError for an obstacle) when the peer fails; Interrupted
// on Ctrl-C.
PeerCellRun run_peer_cell(const PeerRendererInfo& peer, const Settings& settings,
                          const Scene& scene, const Budget& budget, uint64_t seed, int threads,
                          const std::filesystem::path& cell_folder);

}  // namespace gibench
