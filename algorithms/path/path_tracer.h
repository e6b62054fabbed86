// Unidirectional path tracing with next-event estimation and multiple importance sampling.
//
// | setting          | default | meaning                                                   |
// |------------------|---------|-----------------------------------------------------------|
// | max_bounces      | 64      | scattering events per path; -1 = unlimited (roulette     |
// |                  |         | alone ends paths). 0 shows emitters seen directly, 1 adds |
// |                  |         | direct illumination (DESIGN.md convention).               |
// | russian_roulette | true    | unbiased path termination (survival q, weight 1/q)        |
// | rr_start_bounce  | 3       | first bounce at which roulette may end a path             |
//
// Estimator: Kajiya's rendering equation sampled by camera paths (Kajiya 1986). At every
// non-specular vertex one light sample (lights.h) and one BSDF sample are combined with
// Veach's power heuristic, β = 2 (Veach & Guibas 1995, "Optimally Combining Sampling
// Techniques for Monte Carlo Rendering", eq. 8). Delta lights (point, directional) are
// reachable only by the light sample; specular vertices only by the BSDF sample; the
// background only by escaping paths. No clamping: every sample goes to the film as computed.
#pragma once

#include <atomic>
#include <memory>
#include <optional>

#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"
#include "common/rng.h"

namespace gibench {

class PathTracer final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

  // The radiance estimate of one camera path (exposed for tests).
  struct PathCounters {
    uint64_t camera_rays = 0, extension_rays = 0, shadow_rays = 0;
    uint64_t ended_escaped = 0, ended_max_bounces = 0, ended_roulette = 0, ended_absorbed = 0;
    void add(const PathCounters& other);
  };
  Color radiance(Ray ray, Sampler& sampler, PathCounters& counters) const;

 private:
  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  uint64_t seed_ = 0;
  int64_t max_bounces_ = 64;
  bool russian_roulette_ = true;
  int64_t rr_start_bounce_ = 3;
  uint64_t passes_done_ = 0;
  PathCounters totals_;
};

}  // namespace gibench
