// The camera side shared by `photon` and `sppm`: a camera path follows specular surfaces
// (mirror, dielectric, as bsdf_sample scatters radiance) to its first diffuse hit, the
// "visible point" where photon density estimates take over (Jensen 2001, ch. 9; Hachisuka &
// Jensen 2009). Emission seen along that specular chain is collected on the way: no
// other estimator can find it, because a specular vertex cannot use next-event estimation.
#pragma once

#include <cstdint>

#include "common/accel.h"
#include "common/rng.h"

namespace gibench {

struct CameraRayCounters {
  uint64_t camera_rays = 0, specular_rays = 0, shadow_rays = 0;
  void add(const CameraRayCounters& o) {
    camera_rays += o.camera_rays;
    specular_rays += o.specular_rays;
    shadow_rays += o.shadow_rays;
  }
};

struct VisiblePoint {
  bool found = false;  // a diffuse hit within max_bounces
  SurfaceHit hit;
  vec3 wo{0.0f};           // unit, towards the camera along the path
  Color throughput{0.0f};  // camera path weight up to the hit
  Color emitted{0.0f};     // emission collected along the way, weighted
  int64_t bounces = 0;     // specular scattering events before the hit
};

// `coherent` marks the first ray as a camera ray; `max_bounces` counts the specular events
// (−1 = unlimited). A path that has used max_bounces events at a diffuse hit collects that
// hit's emission but is not a visible point (no more scattering allowed).
VisiblePoint trace_to_diffuse(const SceneView& view, Ray ray, Sampler& sampler, int64_t max_bounces,
                              bool coherent, CameraRayCounters& counters);

}  // namespace gibench
