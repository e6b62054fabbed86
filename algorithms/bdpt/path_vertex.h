// One vertex of a camera or light subpath of the bidirectional path tracer, with the two
// densities its multiple-importance weights need (Veach 1997, §10.2; pbrt-v4 §13.3's layout).
//
// Densities are per unit area at the vertex (the measure of the path integral, Veach 1997,
// eq. 8.7), for the two directions in which the vertex can be sampled:
//   pdf_forward: by the subpath that holds it, from the vertex before it;
//   pdf_reverse: by the other subpath, from the vertex after it.
// Both are zero after a specular bounce, whose densities are Dirac deltas; such a vertex is
// `delta` and no strategy connects at it.
#pragma once

#include <bit>
#include <cstdint>

#include "common/accel.h"

namespace gibench::bdpt {

struct PathVertex {
  enum class Kind : uint8_t { Camera, Light, Surface };
  Kind kind = Kind::Surface;
  // The surface point (for light vertices the emitting point, its geometric normal zero for a
  // point light; for the camera only the position).
  SurfaceHit hit;
  // The subpath's throughput up to and including this vertex: for camera subpaths the
  // radiance weight of the pixel estimate, for light subpaths the power (Veach 1997,
  // eq. 10.5, the α_i).
  Color beta{0.0f};
  float pdf_forward = 0.0f;
  float pdf_reverse = 0.0f;
  bool delta = false;        // scattered by a specular BSDF
  bool delta_light = false;  // a light vertex of a point light (a delta in position)
  int32_t light = -1;        // light vertices: the light (LightSampler index)
  // The edge to the vertex before this one on its own subpath, kept because every strategy
  // that connects here needs it (link_to_before; unset on a subpath's first vertex):
  //   to_before: unit, towards that vertex (the BSDF's outgoing direction here);
  //   distance2_before: the squared edge length;
  //   cos_before_over_distance: |cos θ| at that vertex over the edge length, 1 when it lies
  //     on no surface (the camera, a point light): the factors of solid_angle_to_area
  //     that convert a density here towards it to its area measure.
  vec3 to_before{0.0f};
  float distance2_before = 0.0f;
  float cos_before_over_distance = 1.0f;
  // The part of the power heuristic's sum that the strategies cutting this subpath at or
  // before this vertex add, with this subpath's own densities (mis_weight.h,
  // accumulate_mis_sums): Σ_i Π_{k=i..j} (pdf_reverse_k / pdf_forward_k)² over the strategies
  // i ≤ j that can make the path. Set once the subpath is complete.
  float mis_sum = 0.0f;

  const vec3& position() const { return hit.position; }
  // The vertex lies on a surface: densities converted to it carry its cosine. A normal of
  // all zeros (±0) marks a point; the test is on the bits with the signs shifted out, since
  // `x != 0 || y != 0 || z != 0` branches on each component, and axis-aligned normals make
  // those branches unpredictable.
  bool on_surface() const {
    const uint32_t bits = std::bit_cast<uint32_t>(hit.geometric_normal.x) |
                          std::bit_cast<uint32_t>(hit.geometric_normal.y) |
                          std::bit_cast<uint32_t>(hit.geometric_normal.z);
    return (bits << 1) != 0u;
  }
};

// A solid-angle density at `from` for the direction towards `to`, converted to a density
// per unit area at `to`: p_A = p_ω |cos θ_to| / d² (pbrt-v4 eq. 4.13).
inline float solid_angle_to_area(float pdf_solid_angle, const vec3& from, const PathVertex& to) {
  const vec3 d = to.position() - from;
  const float distance2 = glm::dot(d, d);
  if (!(distance2 > 0.0f)) return 0.0f;
  float pdf = pdf_solid_angle / distance2;
  if (to.on_surface())
    pdf *= std::fabs(glm::dot(to.hit.geometric_normal, d)) / std::sqrt(distance2);
  return pdf;
}

// Fills v's edge to `before`, its predecessor on its subpath (PathVertex::to_before). The
// values are those solid_angle_to_area and glm::normalize compute from the two positions,
// bit for bit (negating a difference or a dot product is exact), so the cached edge changes
// no result.
inline void link_to_before(PathVertex& v, const PathVertex& before) {
  const vec3 d = before.position() - v.position();
  v.to_before = glm::normalize(d);
  v.distance2_before = glm::dot(d, d);
  v.cos_before_over_distance =
      before.on_surface()
          ? std::fabs(glm::dot(before.hit.geometric_normal, d)) / std::sqrt(v.distance2_before)
          : 1.0f;
}

// solid_angle_to_area from v to its predecessor, from the cached edge.
inline float solid_angle_to_area_before(float pdf_solid_angle, const PathVertex& v) {
  if (!(v.distance2_before > 0.0f)) return 0.0f;
  return pdf_solid_angle / v.distance2_before * v.cos_before_over_distance;
}

}  // namespace gibench::bdpt
