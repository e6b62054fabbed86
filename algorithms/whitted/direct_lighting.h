// Direct illumination with shadow rays, the Shade step of Whitted-style ray tracing
// (Whitted 1980, "An Improved Illumination Model for Shaded Display"; CPSC 314, "Simulating
// shadows": shadow = RayTrace(LightRay(obj, r, light))). Every light contributes to the
// irradiance E at a shading point q with normal n:
//
//   point light (intensity I at p):          E += I cosθ / |p − q|² · V   (one shadow ray)
//   directional light (irradiance E_l):      E += E_l cosθ · V           (one shadow ray)
//   area emitter (radiance L, area A):       E += (A/N) Σ_k L cosθ_q cosθ_k / d_k² · V_k
//                                            (N points per emitter, emitter_integration.h)
//
// A Lambertian surface of albedo ρ then reflects L = (ρ/π) E. Lights that cannot reach q cast
// no shadow ray at all: emitters behind q's tangent plane, one-sided emitters with q behind
// them, and, per point, directions below the surface or onto a light's back face.
//
// This is deliberately not common/direct_light.h's one-light-sample estimate: Whitted's
// Shade step sums every light, with N fixed or stratified points per emitter, and counts
// culled lights and blocked shadow rays (docs/algorithms.md, "`whitted` — Whitted-style
// ray tracing").
#pragma once

#include <vector>

#include "algorithms/whitted/emitter_integration.h"
#include "common/accel.h"
#include "common/rng.h"

namespace gibench::whitted {

struct DirectLightCounters {
  uint64_t shadow_rays = 0;
  uint64_t shadow_rays_blocked = 0;
  // (light, shading point) pairs skipped whole because the light cannot reach the point.
  uint64_t lights_culled = 0;
  void add(const DirectLightCounters& other);
};

class DirectLighting {
 public:
  // `samples_per_emitter` must be a perfect square for grid and stratified sampling.
  DirectLighting(const SceneView& view, LightSampling sampling, int samples_per_emitter);

  LightSampling sampling() const { return rule_.sampling(); }
  int samples_per_emitter() const { return rule_.count(); }
  // Point lights + directional lights + emitters.
  size_t light_count() const;

  // Irradiance E at `hit` on the side `towards_viewer` (unit, pointing away from the surface)
  // faces, with the cosine taken against the shading normal on that side (light below the
  // geometric surface on that side is excluded, as bsdf_evaluate does). Draws from `sampler`
  // for random and stratified emitter points only.
  Color irradiance(const SurfaceHit& hit, const vec3& towards_viewer, Sampler& sampler,
                   DirectLightCounters& counters) const;

 private:
  struct Side {
    vec3 geometric, shading;  // unit normals flipped to the viewer's side
  };
  Color emitter_irradiance(const Emitter& emitter, const SurfaceHit& hit, const Side& side,
                           Sampler& sampler, DirectLightCounters& counters) const;
  bool emitter_can_reach(const Emitter& emitter, const vec3& q, const Side& side) const;

  const SceneView& view_;
  UnitSquareRule rule_;
  float inverse_samples_;
};

}  // namespace gibench::whitted
