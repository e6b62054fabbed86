// Analytic spheres as Embree user geometry: intersected as the quadratic |o + t·d − c|² = r²
// (the lecture's "Ray-sphere intersection"), not tessellated.
#pragma once

#include <embree3/rtcore.h>

#include <optional>

#include "common/scene.h"

namespace gibench {

// Creates (but does not commit or attach) a one-primitive user geometry for `sphere`, which
// must outlive the geometry. The hit's Ng is the unnormalised outward normal p − c.
RTCGeometry create_sphere_geometry(RTCDevice device, const Sphere* sphere);

// Both roots t0 ≤ t1 of the ray-sphere quadratic, or nothing when the ray misses: in double,
// free of cancellation (ray_sphere.h, which the path tracer's lane kernel shares).
// `direction` need not be unit length (instanced rays are not).
struct SphereRoots {
  double t0, t1;
};
std::optional<SphereRoots> intersect_sphere(const Sphere& sphere, const vec3& origin,
                                            const vec3& direction);

}  // namespace gibench
