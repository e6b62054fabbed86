// Stress cases on units (docs/testing.md, "Scale sweep and translation" and
// "Linearity under emitter scaling"): the same scene at every
// scale from 1e-4 to 1e7 and up to 1e8 from the origin must render like scale 1, and emitters
// scaled by 1e8 or 1e-8 must scale the image exactly.
//
// Scaled and unscaled images are rendered with the same seed: the camera samples in pixel
// space and every light and BSDF sample map the same uniforms to the same relative places,
// so a scale-invariant renderer traces the same paths and the images differ only by
// rounding. A lost emitter, self-shadowing or a leak shows up as pixels far outside the
// Z-test's bound.
#include <fmt/format.h>

#include <cmath>

#include "harness/stress_families.h"
#include "harness/stress_measure.h"

namespace gibench {

namespace {

// Renders `variant` and Z-tests it against the base scene's image.
nlohmann::json compare_variant(const StressContext& context, const std::string& algorithm,
                               const Scene& variant, const std::string& label,
                               double& worst_fraction, std::string& worst_label) {
  const Film& reference = scale_base_film(context, algorithm);
  const StressRender render = stress_render(variant, algorithm, context.seed);
  const FilmComparison comparison = compare_films(render.film, reference);
  if (comparison.pass_fraction < worst_fraction) {
    worst_fraction = comparison.pass_fraction;
    worst_label = label;
  }
  return {{"variant", label},
          {"pass_fraction", comparison.pass_fraction},
          {"worst_z", comparison.worst_z}};
}

StressOutcome z_outcome(double worst_fraction, const std::string& worst_label,
                        nlohmann::json parts) {
  StressOutcome out;
  out.figure_name = "lowest fraction of pixel tests passing";
  out.figure = worst_fraction;
  out.threshold = ">= 0.9975";
  out.status = worst_fraction >= 0.9975 ? StressStatus::Pass : StressStatus::Fail;
  out.detail = "worst: " + worst_label;
  out.parts = std::move(parts);
  return out;
}

// The mutation (a wrong scale): everything is scaled except the camera.
Scene scaled_variant(const Scene& base, double scale, bool mutate) {
  Scene variant = transformed_scene(base, scale, dvec3(0.0));
  if (mutate) variant.camera = base.camera;
  return variant;
}

StressOutcome run_scale_sweep(const StressContext& context, const std::string& algorithm) {
  const Scene base = load_stress_scene(context, "scale-base.json");
  double worst = 1.0;
  std::string worst_label = "none";
  nlohmann::json parts = nlohmann::json::array();
  for (int k = -4; k <= 7; ++k) {
    if (k == 0) continue;
    const double scale = std::pow(10.0, k);
    parts.push_back(compare_variant(context, algorithm, scaled_variant(base, scale, context.mutate),
                                    fmt::format("x1e{}", k), worst, worst_label));
  }
  return z_outcome(worst, worst_label, std::move(parts));
}

StressOutcome run_translation(const StressContext& context, const std::string& algorithm) {
  double worst = 1.0;
  std::string worst_label = "none";
  nlohmann::json parts = nlohmann::json::array();
  // Along a diagonal, so every coordinate is that far away. Every coordinate of the base
  // scene is a multiple of 1/16, so d + it is exact in double up to 2^53/16 ≈ 5.6e14: the
  // file describes the same scene at every d. In float, 1e6 is the last such distance
  // (spacing 1/16); the loader's render frame (common/render_frame.h) must keep 1e7 and 1e8
  // rendering like the original.
  for (const double d : {1e4, 1e5, 1e6, 1e7, 1e8}) {
    const Scene variant =
        translated_stress_scene(context, "scale-base.json", dvec3(d), !context.mutate);
    parts.push_back(
        compare_variant(context, algorithm, variant, fmt::format("+{:g}", d), worst, worst_label));
  }
  return z_outcome(worst, worst_label, std::move(parts));
}

// |image(factor · emitters) / factor − image| relative, same seed: the paths are identical
// (Russian roulette and light selection depend on ratios only), so only float rounding of
// the products along a path remains: about 2^-24 per multiplication, a few dozen per path.
StressOutcome run_emitter_scaling(const StressContext& context, const std::string& algorithm) {
  const Scene base = load_stress_scene(context, "scale-base.json");
  const Film& reference = scale_base_film(context, algorithm);
  StressOutcome out;
  out.figure_name = "largest relative pixel difference";
  out.threshold = "<= 1e-5";
  out.figure = 0.0;
  for (const double factor : {1e8, 1e-8}) {
    const Scene variant = scaled_emitters(base, factor);
    const StressRender render = stress_render(variant, algorithm, context.seed);
    // Mutation (a wrong scale): expect the image scaled by 1.001 × the factor.
    const double expected = context.mutate ? 1.001 * factor : factor;
    const double difference = max_relative_difference(render.film, reference, expected);
    out.parts.push_back(
        {{"variant", fmt::format("emitters x{:g}", factor)}, {"relative_difference", difference}});
    if (difference >= out.figure) {
      out.figure = difference;
      out.detail = fmt::format("worst: emitters x{:g}", factor);
    }
  }
  out.status = out.figure <= 1e-5 ? StressStatus::Pass : StressStatus::Fail;
  return out;
}

Scene base_scene(const StressContext& context) {
  return load_stress_scene(context, "scale-base.json");
}

}  // namespace

void add_scale_cases(std::vector<StressCase>& cases) {
  cases.push_back({"scale-sweep",
                   "scale",
                   "scene and camera scaled by 10^k, k = -4..7: image matches scale 1 (per-pixel "
                   "Z-test, Sidak alpha = 0.01, >= 99.75% pass)",
                   base_scene,
                   {},
                   run_scale_sweep});
  cases.push_back({"translate-1e8",
                   "scale",
                   "scene file translated by 1e4 ... 1e8 on every axis, camera included: image "
                   "matches (Z-test)",
                   base_scene,
                   {},
                   run_translation});
  cases.push_back({"emitters-1e8-1e-8",
                   "scale",
                   "every emitter scaled by 1e8 and 1e-8: the image scales exactly (relative "
                   "difference <= 1e-5)",
                   base_scene,
                   {},
                   run_emitter_scaling});
}

}  // namespace gibench
