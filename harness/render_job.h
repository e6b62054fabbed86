// One render: scene file + algorithm + budget → film, timings and a provenance record.
// Used by `gibench render`; the matrix runner will drive the same steps per cell.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/film.h"
#include "common/scene.h"

namespace gibench {

struct RenderBudget {
  std::optional<uint64_t> samples_per_pixel;
  std::optional<double> seconds;  // passes are added until this much render time has passed
};

struct RenderRequest {
  std::filesystem::path scene_file;
  std::string algorithm;
  RenderBudget budget;
  std::optional<std::pair<int, int>> resolution;
  uint64_t seed = 0;
  int threads = 0;  // 0: every hardware thread
  std::map<std::string, std::string> settings;
  // When set, the render is shown on a ProgressMeter with this label (harness/
  // progress_meter.h; silent under --no-progress) and its advance calls are kept short, so
  // that Ctrl-C stops it within a fraction of a second (harness/render_session.h). The
  // image is the same either way.
  std::optional<std::string> progress_label;
};

struct RenderOutcome {
  std::optional<Film> film;
  nlohmann::json record;  // settings, seed, samples, times, stats, code version, machine
  bool failed = false;    // e.g. non-finite samples
};

// Loads the scene and applies the resolution override (InputError on bad input).
Scene load_scene_for_render(const std::filesystem::path& file,
                            const std::optional<std::pair<int, int>>& resolution);

// Throws InputError when the algorithm does not exist, cannot model the scene (naming the
// missing features) or a setting is bad; anything else that goes wrong is a failed run.
RenderOutcome run_render(const RenderRequest& request);

// Parses "WxH" (each in [1, 16384]).
std::pair<int, int> parse_resolution(const std::string& text);

// The code version, host name and CPU model, for every record.
nlohmann::json provenance_context();

}  // namespace gibench
