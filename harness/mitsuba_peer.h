// Runs Mitsuba 3 on an exported scene for the peer renderer `mitsuba:path` (docs/peers.md):
// scripts/mitsuba_render.py, in the Python of the virtual environment that
// `scripts/setup.sh --mitsuba` makes, as a child process that cannot outlive gibench
// (harness/child_process.h). The script times each render itself, from the call to the
// finished image; Mitsuba's scene load and one untimed warm-up render (the LLVM variants'
// kernel compilation) come before the clock and are recorded apart.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/metrics.h"

namespace gibench {

struct MitsubaRunRequest {
  std::filesystem::path scene_xml;    // written by export_mitsuba_xml
  std::filesystem::path work_folder;  // the renders and the script's result.json go here
  std::string variant = "llvm_ad_rgb";
  int64_t max_bounces = 64;  // Mitsuba's max_depth is this + 1 (−1 stays −1: unlimited)
  int64_t rr_depth = 5;
  int threads = 0;  // 0: every hardware thread
  // Exactly one: a sample budget is one render of `samples_per_pixel`; a time budget is a
  // calibration render of `calibration_spp`, then renders sized from the measured rate to
  // fill the rest of `seconds` (scripts/mitsuba_render.py, docs/peers.md).
  std::optional<uint64_t> samples_per_pixel;
  std::optional<double> seconds;
  int64_t calibration_spp = 4;
  uint64_t seed = 0;  // the cell's; each render's 32-bit seed is derived from it
};

struct MitsubaRender {
  uint64_t samples_per_pixel = 0;
  uint32_t seed = 0;
  double seconds = 0.0;  // the render alone
  RgbImage image;
  uint64_t nonfinite_values = 0;  // NaN/Inf pixel channels in Mitsuba's image
};

struct MitsubaRun {
  std::vector<MitsubaRender> renders;  // in the order they ran
  nlohmann::json record;  // the script's result.json: versions, threads, load and warm-up
};

// The Python that runs Mitsuba: $GIBENCH_MITSUBA_PYTHON, else the virtual environment
// `.venv-mitsuba` beside the shipped data (harness/shipped_data.h).
std::filesystem::path mitsuba_python();

// Throws std::runtime_error naming what failed: no Mitsuba installed (and how to install
// it), the script's own message, or an image that does not match the scene's resolution.
// An interrupt (harness/interrupt.h) kills the script and throws Interrupted.
MitsubaRun run_mitsuba(const MitsubaRunRequest& request, int width, int height);

}  // namespace gibench
