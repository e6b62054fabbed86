// One next-event estimate of the direct light reflected at a surface point (Veach 1997,
// §9.1.2 with a single light sample and no MIS; Pharr, Jakob & Humphreys, "Physically Based
// Rendering", 3rd ed., §14.3): one light chosen by power and a point on it (lights.h), its
// shadow ray, and f · L · |cosθ| / p.
//
// Used where nothing else samples the emitters, so the light sample alone is unbiased:
// SPPM's and the photon mapper's visible points, and radiosity's per-pixel direct light.
// Two estimators that look alike stay apart on purpose: the path tracer weights its light
// sample by MIS against the BSDF sample that can find the same emitter (and traces its
// shadow rays as a stream), and Whitted's DirectLighting visits every light, with fixed or
// stratified points on each emitter, as the Shade step of Whitted 1980 does
// (algorithms/whitted/direct_lighting.h; docs/algorithms.md).
#pragma once

#include <cstdint>

#include "common/accel.h"
#include "common/lights.h"
#include "common/rng.h"

namespace gibench {

// Reflected radiance towards `wo` (unit, away from the surface) at `hit` from one light
// sample. Draws three numbers from `sampler` (the light choice, then the point on it) unless
// the scene has no light. Adds one to `shadow_rays` for each shadow ray traced: none when
// the light sample fails or the BSDF is black towards it.
Color sample_direct_light(const SceneView& view, const LightSampler& lights, const SurfaceHit& hit,
                          const vec3& wo, Sampler& sampler, uint64_t& shadow_rays);

}  // namespace gibench
