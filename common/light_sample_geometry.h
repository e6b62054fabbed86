// Where a light sample lands on an emitting triangle or sphere, and its solid-angle density,
// for one shading point (float, vec3) or four or eight (simd.h's lanes) from one body
// (lane_math.h): LightSampler::sample (lights.cpp) runs these for one, the path tracer's lane
// kernel (algorithms/path/diffuse_vertices_lanes.cpp) for four or eight. A condition under which
// the scalar code returns "no sample" is the mask `valid`.
#pragma once

#include "common/frame.h"
#include "common/lane_math.h"
#include "common/ray_spawn.h"
#include "common/ray_sphere.h"
#include "common/sampling.h"

namespace gibench {

// A point on an emitter's surface with its rounding bound (ray_spawn.h) and unit normal.
template <class F>
struct LightPoint {
  lane::Vec3Of<F> point, error, normal;
};

// Uniform by area on the triangle p0 p1 p2 (sampling::uniform_triangle_barycentrics).
template <class F>
inline LightPoint<F> triangle_point(F u0, F u1, const lane::Vec3Of<F>& p0,
                                    const lane::Vec3Of<F>& p1, const lane::Vec3Of<F>& p2,
                                    const lane::Vec3Of<F>& normal) {
  const lane::Vec3Of<F> b = sampling::uniform_triangle_barycentrics(u0, u1);
  return {b.x * p0 + b.y * p1 + b.z * p2, barycentric_point_error(b.x, b.y, b.z, p0, p1, p2),
          normal};
}

// An emitter point sampled by area (density 1/area) seen from `from`: the density converted
// to solid angle (pbrt-v4 eq. 4.13), dist² / (A |cos θ_light|) = dist³ / (A |−d·n|). No
// light from the back of a one-sided emitter, from a point at distance 0 or edge-on.
template <class F>
inline DirectionSample<F> area_sample_direction(const lane::Vec3Of<F>& from,
                                                const LightPoint<F>& at, lane::MaskOf<F> two_sided,
                                                F area, F selection_probability) {
  using namespace lane;
  using V = Vec3Of<F>;
  const F zero = splat<F>(0.0f);
  const V d = at.point - from;
  const F distance2 = dot(d, d);
  // −d·n = |d| cos θ_light, computed beside |d|² rather than from the unit direction after
  // the square root, so that the square root and the division below are the only links in
  // the chain from the point to the density.
  const F d_cos_light = -dot(d, at.normal);
  const F distance = sqrt(distance2);
  const F pdf = selection_probability * distance2 * distance / (area * abs(d_cos_light));
  const auto valid = distance2 > zero && (two_sided || !(d_cos_light <= zero)) &&
                     !(d_cos_light == zero) && is_finite(pdf) && pdf > zero;
  return {d * (splat<F>(1.0f) / distance), pdf, valid};
}

// Points closer to a sphere's centre than this (relative to r²) sample it by area: from on
// or inside the sphere, the cone construction is undefined.
inline constexpr float kSphereInsideTolerance = 1e-4f;

// Whether the sphere (centre, radius) is sampled by its cone of directions from `from`:
// `from` is outside it by the tolerance above.
inline bool sphere_cone_applies(const vec3& center, float radius, const vec3& from) {
  const vec3 to_center = center - from;
  const float radius2 = radius * radius;
  return !(glm::dot(to_center, to_center) <= radius2 * (1.0f + kSphereInsideTolerance));
}

// Uniform in the cone of directions from `from` that hit the sphere (pbrt-v4 §6.2.4;
// sampling::uniform_cone around the axis to the centre); the point is where the direction
// first meets the sphere. Only for `from` outside (sphere_cone_applies).
template <class F>
struct ConeSample {
  LightPoint<F> at;
  DirectionSample<F> direction;
};
template <class F>
inline ConeSample<F> sphere_cone_sample(F u0, F u1, const lane::Vec3Of<F>& from,
                                        const lane::Vec3Of<F>& center, F radius,
                                        lane::MaskOf<F> two_sided, F selection_probability) {
  using namespace lane;
  using V = Vec3Of<F>;
  const V to_center = center - from;
  const F distance2 = dot(to_center, to_center);
  const F radius2 = radius * radius;
  const F sin2_theta_max = radius2 / distance2;
  const F cos_theta_max = safe_sqrt(splat<F>(1.0f) - sin2_theta_max);
  const F distance = sqrt(distance2);
  const V axis = to_center / distance;
  const V wi = BasicFrame<V>(axis).to_world(sampling::uniform_cone(u0, u1, cos_theta_max));
  const RaySphereQuadratic<F> quadratic = ray_sphere_quadratic(center, radius, from, wi);
  const RaySphereRoots<F> roots = ray_sphere_roots(quadratic);
  // A direction at the cone's rim can miss by rounding; the tangent point is then the
  // closest point of the ray to the centre.
  const F t = select(narrow(quadratic.hit), narrow(roots.t0), dot(to_center, wi));
  const V on_ray = from + t * wi;
  const V normal = normalize(on_ray - center);
  const V point = center + radius * normal;
  const F pdf = selection_probability * sampling::uniform_cone_pdf(cos_theta_max);
  const auto valid = (two_sided || !(dot(-wi, normal) <= splat<F>(0.0f))) && pdf > splat<F>(0.0f);
  return {{point, sphere_point_error(point), normal}, {wi, pdf, valid}};
}

}  // namespace gibench
