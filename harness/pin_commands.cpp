#include <cstdio>

#include "common/input_error.h"
#include "harness/commands.h"
#include "harness/pin_maker.h"
#include "harness/pin_verification.h"

namespace gibench {

int pin_command(const PinRequest& request) {
  const Reference pin = make_pin(request);
  const nlohmann::json& p = pin.provenance;
  std::printf("reference pinned: %s\n", pin.exr.string().c_str());
  std::printf("  algorithm %s, passes %s, seed %s, wall time %.1f s\n",
              p["algorithm"].value("name", "?").c_str(), p["passes"].dump().c_str(),
              p["seed"].dump().c_str(), p.value("wall_seconds", 0.0));
  std::printf("  noise (mean relative standard error): %.4g, noise floor (relMSE): %.4g\n",
              p.value("noise_mean_relative_standard_error", 0.0),
              p.value("noise_floor_rel_mse", 0.0));
  std::printf("  scene %s, content hash %s\n", p.value("scene_file", "").c_str(),
              p.value("scene_content_hash", "").c_str());
  std::printf("  provenance: %s\n", pin.provenance_file.string().c_str());
  return 0;
}

int verify_pins_command(const std::filesystem::path& pinned_folder, const PinSelection& selection,
                        const VerifyOptions& options) {
  // Every pin is checked (scene, content hash, EXR hash) before the first render, so bad
  // input stops the command at once rather than after minutes of rendering.
  std::vector<ResolvedPin> pins;
  for (const std::filesystem::path& folder :
       pins_to_verify(pinned_folder, selection, options.source_dir))
    pins.push_back(resolve_pin_for_verification(folder, options.source_dir));
  size_t disagreeing = 0;
  for (const ResolvedPin& resolved : pins) {
    const PinVerdict verdict = verify_pin(resolved, options);
    std::printf("%s\n", verdict.summary_line().c_str());
    std::fflush(stdout);
    disagreeing += !verdict.agrees();
  }
  std::printf("%zu of %zu pins agree with the current code\n", pins.size() - disagreeing,
              pins.size());
  return disagreeing > 0 ? 1 : 0;
}

}  // namespace gibench
