// What the stress cases measure with: small renders with settings sized for a 2-core
// machine, the per-pixel Z-test between two films, exact-ratio comparison, and the scene
// transforms that generate the scale-sweep and emitter-scaling variants from a base scene.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "common/algorithm.h"
#include "common/film.h"
#include "common/scene.h"
#include "harness/stress_case.h"

namespace gibench {

struct StressRender {
  Film film{1, 1};
  nlohmann::json stats;
  double seconds = 0.0;  // prepare + render (RenderSession)
};

// Renders `scene` with `algorithm` at the pass count and settings of its stress budget
// (AlgorithmInfo::stress_budget),
// `overrides` replacing single settings. A run with NaN/Inf samples throws runtime_error
// (a failed case, never a masked one).
StressRender stress_render(const Scene& scene, const std::string& algorithm, uint64_t seed,
                           const std::map<std::string, std::string>& overrides = {},
                           int passes = 0);

// An algorithm prepared on its own view of `scene` (which must outlive it), for cases that
// drive `advance` themselves.
class PreparedAlgorithm {
 public:
  PreparedAlgorithm(const Scene& scene, const std::string& algorithm, uint64_t seed,
                    const std::map<std::string, std::string>& overrides = {});
  ~PreparedAlgorithm();
  void advance(Film& film, int passes);
  nlohmann::json stats() const;

 private:
  std::unique_ptr<SceneView> view_;
  std::unique_ptr<Algorithm> algorithm_;
};

// The scale-1 image of scenes/stress/scale-base.json, rendered once per algorithm and run.
const Film& scale_base_film(const StressContext& context, const std::string& algorithm);

// Per-pixel two-sample Z-test (docs/testing.md, "Per-pixel Z-test"):
// z = (a − f·b) / sqrt(var_a/n_a + f²·var_b/n_b), each per-sample variance floored at
// 1e-4·(scale)², Šidák-corrected α = 0.01 over every pixel×channel; pass when at least 99.75%
// of the tests have p > α'. `b_factor` f compares a with a scaled b.
struct FilmComparison {
  double pass_fraction = 0.0;
  double worst_z = 0.0;
  bool passed() const { return pass_fraction >= 0.9975; }
};
FilmComparison compare_films(const Film& a, const Film& b, double b_factor = 1.0,
                             double variance_floor = 1e-4);

// max over pixels and channels of |mean_a − f·mean_b| / (|f·mean_b| + floor), with the floor
// 1e-3 × the mean of |f·mean_b| over the image (black pixels compare absolutely).
double max_relative_difference(const Film& a, const Film& b, double b_factor);

// Mean of one channel over every sample of the film, with its standard error.
struct FilmMean {
  double mean = 0.0, standard_error = 0.0;
};
FilmMean film_mean(const Film& film, int channel);

// p ↦ s·p + t applied to the whole scene, camera included, computed in double and rounded
// once. Radiance is scale-invariant; point-light intensities are multiplied by s² so that
// the irradiance I/r² they give stays the same, hence the image is unchanged.
Scene transformed_scene(const Scene& scene, double scale, const dvec3& translation);
// Every emitter (emissive shapes, point and directional lights, background) times `factor`.
Scene scaled_emitters(const Scene& scene, double factor);

// A scene of scenes/stress/ with every position in its file moved by `translation` (the
// camera only when `camera_too`), then loaded as a file written there would be: the loader's
// double-precision render frame is part of what is tested.
Scene translated_stress_scene(const StressContext& context, const std::string& file_name,
                              const dvec3& translation, bool camera_too = true);
// A scene of scenes/stress/ (InputError when it is missing or malformed).
Scene load_stress_scene(const StressContext& context, const std::string& file_name);

}  // namespace gibench
