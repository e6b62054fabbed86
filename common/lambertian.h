// The Lambertian (diffuse) reflection's pieces that bsdf.cpp and the path tracer's lane
// kernel (algorithms/path/diffuse_vertices_lanes.cpp) share, for one lane (vec3) or four or
// eight (simd.h's Lanes3) from one body (lane_math.h): f = ρ/π and cosine-weighted sampling
// (Malley's method, sampling.h) above the side of the surface that wo is on.
#pragma once

#include "common/frame.h"
#include "common/lane_math.h"
#include "common/sampling.h"

namespace gibench {

// The geometric normal flipped to wo's side, and the shading normal flipped with it.
template <class V>
struct SidedNormals {
  V geometric, shading;
};
template <class V>
inline SidedNormals<V> normals_towards(const V& wo, const V& geometric, const V& shading) {
  using namespace lane;
  const auto front = dot(wo, geometric) >= splat<decltype(wo.x)>(0.0f);
  return {select(front, geometric, -geometric), select(front, shading, -shading)};
}

// Where f and the pdf are non-zero: wi on wo's side of the actual surface (reflection only)
// and above the shading hemisphere.
template <class V>
inline auto lambertian_reflects(const SidedNormals<V>& n, const V& wi) {
  using namespace lane;
  const auto zero = splat<decltype(wi.x)>(0.0f);
  return !(dot(wi, n.geometric) <= zero) && !(dot(wi, n.shading) <= zero);
}

// A cosine-weighted direction about the sided shading normal, its density cosθ/π, and
// whether it is a sample: above the geometric surface, with a non-zero density.
template <class F>
inline DirectionSample<F> lambertian_sample(F u0, F u1, const SidedNormals<lane::Vec3Of<F>>& n) {
  using namespace lane;
  using V = Vec3Of<F>;
  const V local = sampling::cosine_hemisphere(u0, u1);
  const V wi = BasicFrame<V>(n.shading).to_world(local);
  const F pdf = sampling::cosine_hemisphere_pdf(local.z);
  const F zero = splat<F>(0.0f);
  return {wi, pdf, !(dot(wi, n.geometric) <= zero) && !(pdf <= zero)};
}

}  // namespace gibench
