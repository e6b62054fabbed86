// Camera and light subpaths for the bidirectional path tracer (Veach 1997, §10.2), and the
// densities of every way a vertex can be sampled, which the strategies' weights compare.
//
// A camera subpath starts at the pinhole (its vertex 0) and follows BSDF samples in radiance
// mode; a light subpath starts at a point on a light chosen by power (LightSampler::pick),
// leaves it by the light's emission sampling (common/light_emission.h) and follows BSDF
// samples in importance mode (common/bsdf.h, TransportMode). Both walks end when a ray
// escapes, a BSDF sample carries nothing, the vertex budget is reached or Russian roulette
// ends them: from the `rr_start_bounce`-th scattering on, a walk goes on with probability
// q = min(1, max channel of the scattering weight) and divides by q (Arvo & Kirk 1990), as
// photons do; at a refraction of a camera subpath the weight's radiance scaling 1/eta² is
// left out of q (BsdfSample::eta), or entering glass would end 56% of the subpaths.
// Roulette leaves each strategy unbiased and the weights unchanged: they depend only on the
// path, not on how long its subpaths could have been.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/bdpt/path_vertex.h"
#include "common/bsdf.h"
#include "common/camera.h"
#include "common/lights.h"
#include "common/rng.h"
#include "common/settings.h"

namespace gibench::bdpt {

struct WalkCounters {
  uint64_t camera_rays = 0, light_rays = 0, extension_rays = 0, shadow_rays = 0;
  void add(const WalkCounters& o) {
    camera_rays += o.camera_rays;
    light_rays += o.light_rays;
    extension_rays += o.extension_rays;
    shadow_rays += o.shadow_rays;
  }
};

// The settings of every algorithm that samples these subpaths (bdpt, mlt): max_bounces
// (the shared convention), russian_roulette and rr_start_bounce, with their defaults.
std::vector<SettingSpec> subpath_settings();

class SubpathSampler {
 public:
  // With russian_roulette and rr_start_bounce read from settings declared by
  // subpath_settings().
  SubpathSampler(const SceneView& view, const Camera& camera, const LightSampler& lights,
                 const Settings& settings)
      : SubpathSampler(view, camera, lights, settings.boolean("russian_roulette"),
                       settings.integer("rr_start_bounce")) {}
  SubpathSampler(const SceneView& view, const Camera& camera, const LightSampler& lights,
                 bool russian_roulette, int64_t rr_start_bounce)
      : view_(view),
        camera_(camera),
        lights_(lights),
        russian_roulette_(russian_roulette),
        rr_start_bounce_(rr_start_bounce) {}

  const SceneView& view() const { return view_; }
  const Camera& camera() const { return camera_; }
  const LightSampler& lights() const { return lights_; }

  // The camera subpath through raster position (x, y): `path` is replaced by at most
  // `max_vertices` vertices, the camera first (-1: no limit but roulette's).
  // `Random` is Sampler (rng.h) or a stream of PrimarySamples (primary_samples.h): anything
  // with next_1d() and next_2d().
  template <class Random>
  void camera_subpath(float x, float y, Random& random, std::vector<PathVertex>& path,
                      int64_t max_vertices, WalkCounters& counters) const;
  // A light subpath of at most `max_vertices` vertices, the light vertex first; empty when the
  // scene has no light or the emission sample carries nothing.
  template <class Random>
  void light_subpath(Random& random, std::vector<PathVertex>& path, int64_t max_vertices,
                     WalkCounters& counters) const;

  // Per unit area at `next`, the density with which `at` samples `next`, where `before` is
  // the vertex `at` was reached from (nullptr for the camera and light vertices, which sample
  // by their own rule: the camera by image area, lights by emission).
  float pdf(const PathVertex& at, const PathVertex* before, const PathVertex& next) const;
  // Per unit area at `next`, the density with which light vertex or emitting surface `v`
  // emits towards `next`.
  float emission_pdf(const PathVertex& v, const PathVertex& next) const;
  // Per unit solid angle, the density with which `v` emits in unit `direction`.
  float emission_direction_pdf(const PathVertex& v, const vec3& direction) const;
  // Per unit area, the density with which a light subpath starts at `v` (a point on an
  // emitter, or a light vertex): the light's selection probability times its position
  // density; for a point light the selection probability alone.
  float light_origin_pdf(const PathVertex& v) const;
  // Radiance that light vertex or emitting surface `v` sends towards `towards` (unit); for a
  // point light its intensity.
  Color emitted(const PathVertex& v, const vec3& towards) const;
  // The scattering function at surface vertex `v` for light arriving from `from` and leaving
  // towards `to` (unit directions away from v), in the form whose product with the path's
  // geometric terms (geometric normals) gives the measurement contribution: f_s · |from·n_s| /
  // |from·n_g| (Veach 1997, §5.3, with shading normals; f_s when there are none).
  Color scattering(const PathVertex& v, const vec3& from, const vec3& to) const;

 private:
  // Extends `path` (its last vertex the ray's origin) along `ray` until the walk ends;
  // `pdf_direction` is the solid-angle density of the ray's direction at that vertex.
  template <class Random>
  void walk(Ray ray, Color beta, float pdf_direction, Random& random, TransportMode mode,
            std::vector<PathVertex>& path, int64_t max_vertices, WalkCounters& counters) const;

  const SceneView& view_;
  const Camera& camera_;
  const LightSampler& lights_;
  bool russian_roulette_;
  int64_t rr_start_bounce_;
};

}  // namespace gibench::bdpt
