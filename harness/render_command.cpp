#include <cstdio>
#include <vector>

#include "algorithms/registry.h"
#include "common/counted.h"
#include "common/image_io.h"
#include "common/input_error.h"
#include "common/output_folder.h"
#include "harness/commands.h"
#include "harness/interrupt.h"

namespace gibench {

namespace fs = std::filesystem;

namespace {

// `written` collects the files of finished renders, for the summary of an interrupted run.
int render_one(const RenderRequest& request, const RenderOutputOptions& options,
               std::vector<fs::path>& written) {
  RenderRequest shown = request;
  shown.progress_label = request.algorithm + " " + request.scene_file.stem().string();
  RenderOutcome outcome = run_render(shown);
  const fs::path exr = options.output;
  fs::path png = exr, sidecar = exr;
  png.replace_extension(".png");
  sidecar.replace_extension(".json");
  write_exr(exr, *outcome.film, ExrOptions{options.variance_channels});
  write_png(png, *outcome.film, options.exposure);
  outcome.record["outputs"] = {{"exr", exr.string()},
                               {"png", png.string()},
                               {"variance_channels", options.variance_channels},
                               {"png_exposure_stops", options.exposure}};
  // The sidecar goes last: its presence says the images beside it are complete.
  write_text_file_atomically(sidecar, outcome.record.dump(2) + "\n");
  written.insert(written.end(), {exr, png, sidecar});
  const auto& t = outcome.record["time_seconds"];
  std::printf("%s: %s, %s in %.3f s (prepare %.3f s) -> %s\n", request.algorithm.c_str(),
              outcome.record["scene"]["name"].get<std::string>().c_str(),
              counted_unit(outcome.record["passes"].get<uint64_t>(),
                           outcome.record["pass_unit"].get<std::string>())
                  .c_str(),
              t["render"].get<double>(), t["prepare"].get<double>(), exr.string().c_str());
  if (outcome.failed) {
    std::fprintf(stderr, "gibench: error: %s: %s\n", request.algorithm.c_str(),
                 outcome.record["failure"].get<std::string>().c_str());
    return 1;
  }
  return 0;
}

// The summary of a render stopped by Ctrl-C: the unfinished render wrote nothing (its files
// are written only when it is complete, under temporary names that are renamed).
int interrupted_render(const std::string& algorithm, const std::vector<fs::path>& written) {
  std::fprintf(stderr,
               "gibench: interrupted: discarded the unfinished %s render (no file of it "
               "was written)\n",
               algorithm.c_str());
  if (written.empty()) std::fprintf(stderr, "gibench: kept: nothing\n");
  for (const fs::path& file : written)
    std::fprintf(stderr, "gibench: kept: %s\n", file.string().c_str());
  return kInterruptedExitCode;
}

}  // namespace

int render_command(const RenderRequest& request, const RenderOutputOptions& options) {
  if (options.output.extension() != ".exr")
    throw InputError("--out", options.output.string(), "expected a file name ending in .exr");
  // Before the render: a result must not be lost to an output that cannot be written.
  require_writable_folder("--out", options.output.parent_path());
  std::vector<fs::path> written;
  if (request.algorithm != "all") {
    try {
      return render_one(request, options, written);
    } catch (const Interrupted&) {
      return interrupted_render(request.algorithm, written);
    }
  }

  // Every algorithm that can model the scene; the rest are named with what they lack.
  const Scene scene = load_scene_for_render(request.scene_file, request.resolution);
  const FeatureSet required = required_features(scene);
  int status = 0;
  for (const AlgorithmEntry& entry : algorithm_table()) {
    const AlgorithmInfo info = entry.info();
    const FeatureSet missing = required.missing_from(info.supported);
    if (!missing.empty()) {
      std::printf("%s: not applicable: lacks %s\n", info.name.c_str(),
                  join_feature_names(missing).c_str());
      continue;
    }
    RenderRequest one = request;
    one.algorithm = info.name;
    RenderOutputOptions out = options;
    out.output =
        options.output.parent_path() / (options.output.stem().string() + "." + info.name + ".exr");
    try {
      status = std::max(status, render_one(one, out, written));
    } catch (const Interrupted&) {
      std::fflush(stdout);
      return interrupted_render(info.name, written);
    }
  }
  return status;
}

}  // namespace gibench
