// The ray-sphere quadratic |o + t·d − c|² = r², for one ray (float inputs, double
// arithmetic) or four or eight (simd.h's lanes) from one body (lane_math.h).
//
// Computed in double with the cancellation-free form of Haines et al., "Precision
// Improvements for Ray/Sphere Intersection", Ray Tracing Gems (2019), ch. 7: the
// discriminant from the perpendicular distance of the centre to the ray, and the smaller
// root via c/q. `direction` need not be unit length (instanced rays are not).
#pragma once

#include "common/lane_math.h"

namespace gibench {

template <class F>
struct RaySphereQuadratic {
  lane::DoubleOf<F> a, b, c, discriminant;
  lane::DMaskOf<F> hit;  // the ray's line meets the sphere (discriminant ≥ 0)
};

template <class F>
inline RaySphereQuadratic<F> ray_sphere_quadratic(const lane::Vec3Of<F>& center, F radius,
                                                  const lane::Vec3Of<F>& origin,
                                                  const lane::Vec3Of<F>& direction) {
  using namespace lane;
  using D = DoubleOf<F>;
  using DV = DVec3Of<F>;
  const DV d = widen(direction);
  const DV f = widen(origin) - widen(center);
  const D r = widen(radius);
  const D a = dot(d, d);
  const D b = -dot(f, d);  // half of the usual −b
  // |f + (b/a)·d|² is the squared distance from the centre to the ray's closest point;
  // r² minus it is the discriminant divided by a, free of the catastrophic cancellation of
  // b² − a·c when the ray starts far away.
  const DV closest = f + (b / a) * d;
  const D discriminant = a * (r * r - dot(closest, closest));
  const D c = dot(f, f) - r * r;
  return {a, b, c, discriminant, !(discriminant < splat<D>(0.0))};
}

// Both roots t0 ≤ t1 where `quadratic.hit` (elsewhere NaN or meaningless).
template <class F>
struct RaySphereRoots {
  lane::DoubleOf<F> t0, t1;
};
template <class F>
inline RaySphereRoots<F> ray_sphere_roots(const RaySphereQuadratic<F>& quadratic) {
  using namespace lane;
  using D = DoubleOf<F>;
  const D zero = splat<D>(0.0);
  const D q = quadratic.b + copysign(sqrt(quadratic.discriminant), quadratic.b);
  const auto degenerate = q == zero;
  const D near = select(degenerate, zero, quadratic.c / q);
  const D far = select(degenerate, zero, q / quadratic.a);
  const auto swapped = near > far;
  return {select(swapped, far, near), select(swapped, near, far)};
}

}  // namespace gibench
