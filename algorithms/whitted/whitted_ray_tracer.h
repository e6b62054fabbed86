// Whitted-style recursive ray tracing (Turner Whitted, "An Improved Illumination Model for
// Shaded Display", CACM 23(6), 1980), in the form of the lecture (CPSC 314, "Basic
// ray-tracing algorithm"):
//
//   RayTrace(r): first intersection; none → background. Otherwise
//                Shade = emission + direct light (shadow rays) + ambient·ρ      (diffuse)
//                      + k_r · RayTrace(ReflectRay(r))                          (mirror, glass)
//                      + k_t · RayTrace(RefractRay(r))                          (glass)
//
// with k_r = reflectance for mirrors and k_r = F, k_t = (1 − F)/η² for dielectrics (exact
// Fresnel; both branches are traced, not one chosen at random), specular_branches.h. Direct
// light comes from every point, directional and area light; area lights are integrated
// numerically over points on them (direct_lighting.h, emitter_integration.h).
//
// | setting          | default    | range            | meaning                                  |
// |------------------|------------|------------------|------------------------------------------|
// | max_depth        | 16         | 0 … 10⁶          | most specular bounces on a branch of the |
// |                  |            |                  | ray tree; 0 traces camera rays only      |
// | min_contribution | 0.001      | [0, 1]           | a secondary ray whose accumulated weight |
// |                  |            |                  | (max channel of the product of k's along |
// |                  |            |                  | its branch) is below this, or zero, is   |
// |                  |            |                  | not traced                               |
// | light_sampling   | stratified | grid, random,    | points on each area emitter: k×k cell    |
// |                  |            | stratified       | centres / iid uniform / jittered k×k     |
// | light_samples    | 4          | 1 … 65536        | points per emitter per shading point; a  |
// |                  |            |                  | perfect square for grid and stratified   |
// | ambient          | 0          | [0, 10⁶]         | non-physical stand-in for indirect light:|
// |                  |            |                  | diffuse surfaces add ambient · ρ         |
//
// The lecture's three termination criteria are the three ways a branch ends besides a diffuse
// surface: no intersection, contribution below `min_contribution`, `max_depth` reached.
// Light that is not modelled at all, and so is this algorithm's bias: indirect diffuse light
// (beyond `ambient`), caustics (light reaching a diffuse surface via mirrors or glass), and
// the background lighting diffuse surfaces. Shadow rays see mirrors and glass as opaque.
//
// The recursion is linear in the returned radiance, so it runs as a loop over a stack of
// pending rays, each carrying the product of the weights above it: the same sum as the
// recursive RayTrace, without a call stack as deep as max_depth.
#pragma once

#include <optional>
#include <vector>

#include "algorithms/whitted/direct_lighting.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/rng.h"

namespace gibench {

class WhittedRayTracer final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

  // Every ray of the ray tree is counted once where it ends or continues (stats() documents
  // the identities they satisfy).
  struct RayCounters {
    uint64_t camera_rays = 0, reflected_rays = 0, refracted_rays = 0;
    // Outcomes of traced rays: camera_rays + reflected_rays + refracted_rays of them.
    uint64_t escaped = 0, diffuse_surface = 0, specular_surface = 0;
    // Reflected and refracted rays the specular hits asked for, and those not traced.
    uint64_t secondary_proposed = 0;
    uint64_t below_min_contribution = 0, max_depth = 0, below_surface = 0;
    whitted::DirectLightCounters direct;
    uint64_t traced() const { return camera_rays + reflected_rays + refracted_rays; }
    void add(const RayCounters& other);
  };

  // RayTrace for one camera ray (exposed for tests); draws light samples from `sampler`.
  Color radiance(const Ray& camera_ray, Sampler& sampler, RayCounters& counters) const;

  // Available after prepare (exposed for tests).
  const whitted::DirectLighting& direct_lighting() const { return *direct_; }

  struct PendingRay {
    Ray ray;
    Color weight{1.0f};  // product of the k_r / k_t factors from the camera ray down
    int64_t depth = 0;   // specular bounces so far
  };

 private:
  Color trace(const Ray& camera_ray, Sampler& sampler, RayCounters& counters,
              std::vector<PendingRay>& pending) const;

  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::optional<whitted::DirectLighting> direct_;
  uint64_t seed_ = 0;
  int64_t max_depth_ = 16;
  float min_contribution_ = 1e-3f;
  float ambient_ = 0.0f;
  uint64_t passes_done_ = 0;
  RayCounters totals_;
};

}  // namespace gibench
