// Emission sampling: a ray leaving a light, with the densities of its origin and direction,
// for the methods that trace paths from the lights (photon mapping, bidirectional path
// tracing). The light itself is chosen elsewhere (LightSampler::pick, or in proportion to
// power by the photon source); these routines sample one given light.
//
//   area light (triangle, sphere): origin uniform by area, p_A = 1/A; direction
//     cosine-distributed about the emitting side's normal, p_ω = cos θ / π, halved and the
//     side chosen with probability ½ when the emitter is two-sided (Lambertian emitter)
//   point light: origin fixed (a Dirac delta in position), direction uniform on the sphere,
//     p_ω = 1/(4π)
//   directional light: direction fixed (a delta in direction), origin uniform on a disc of
//     the scene's bounding radius R perpendicular to it, outside the bounding sphere,
//     p_A = 1/(π R²)
//
// Radiance leaving the point is `radiance` for area lights, the intensity for point lights
// and the irradiance for directional lights, so that radiance · |cos θ| / (p_A p_ω) is the
// power the ray carries, each density read as 1 where it is a delta (pbrt-v4 §12.2, the
// lights' SampleLe).
#pragma once

#include "common/accel.h"
#include "common/ray.h"

namespace gibench {

struct EmissionSample {
  vec3 point{0.0f};
  vec3 point_error{0.0f};      // rounding bound of `point` (ray_spawn.h)
  vec3 normal{0.0f};           // the emitting surface's normal (zero for point lights)
  vec3 direction{0.0f};        // unit, away from the light
  Color radiance{0.0f};        // see the file comment
  float pdf_position = 1.0f;   // area density of `point`; 1 for a point light
  float pdf_direction = 1.0f;  // solid-angle density of `direction`; 1 for directional
  bool delta_position = false;
  bool delta_direction = false;
};

// Area emitters. `u_side` picks the side of a two-sided emitter and is not read otherwise.
bool sample_emitter_emission(const Emitter& e, vec2 u_position, vec2 u_direction, float u_side,
                             EmissionSample& out);
// The densities with which sample_emitter_emission picks `point` (any point of the
// emitter) and `direction` from it with normal `normal`.
inline float emitter_position_pdf(const Emitter& e) {
  return 1.0f / e.area;
}
float emitter_direction_pdf(const Emitter& e, const vec3& normal, const vec3& direction);

EmissionSample point_light_emission(const PointLight& light, vec2 u_direction);
inline float point_light_direction_pdf() {
  return 1.0f / (4.0f * kPi);
}

EmissionSample directional_light_emission(const SceneView& view, const DirectionalLight& light,
                                          vec2 u_position);

// The ray the sample describes, its origin moved off the emitting surface as every spawned
// ray is (SceneView::spawn_ray).
Ray emission_ray(const SceneView& view, const EmissionSample& sample);
// The emitting point as a surface, to spawn rays from it (connections to the camera).
SurfaceHit emission_surface(const EmissionSample& sample);

}  // namespace gibench
