// Next-event estimation: choosing a light and a point on it from a shading point.
//
// The lights are every emitting primitive of the scene (emissive triangles and spheres,
// instances resolved to world space), every point light and every directional light. One is
// chosen with probability proportional to its emitted power, then a point on it:
//   triangles: uniform by area, converted to solid angle by dist² / |cos θ_light|;
//   spheres:   uniformly inside the cone the sphere subtends when the shading point is
//              outside (pbrt-v4 §6.2.4), uniformly by area when it is on or inside it
//              (light_sample_geometry.h);
//   point and directional lights: their single direction (Dirac deltas).
// The constant background is not sampled here; paths that escape collect it.
#pragma once

#include <vector>

#include "common/accel.h"

namespace gibench {

struct LightSample {
  vec3 wi{0.0f};           // unit direction from the shading point towards the light
  vec3 point{0.0f};        // the sampled point (for directional lights: far along wi)
  vec3 normal{0.0f};       // surface normal at the point (zero for delta lights)
  vec3 point_error{0.0f};  // rounding bound of `point` (ray_spawn.h)
  bool at_infinity = false;
  Color radiance{0.0f};  // incident radiance (area) or irradiance at the point (delta)
  float pdf = 0.0f;      // solid-angle density times selection probability; for delta
                         // lights the selection probability alone
  bool is_delta = false;
};

class LightSampler {
 public:
  explicit LightSampler(const SceneView& view);

  bool empty() const { return lights_.empty(); }
  size_t count() const { return lights_.size(); }

  // Picks a light with u_select and a point on it with u; false when the sample carries no
  // light (back face of a one-sided emitter, degenerate geometry).
  bool sample(const vec3& from, float u_select, vec2 u, LightSample& out) const;

  // Solid-angle density (times selection probability) with which `sample` would have chosen
  // the point `hit` on emitter `emitter` from `from` — the light side of MIS.
  float pdf(const vec3& from, int32_t emitter, const vec3& point, const vec3& normal) const;

  // Probability of choosing each light (for tests).
  float selection_probability(size_t light) const;
  // The light that `sample` uses for u_select ∈ [0, 1): the one whose interval of the
  // cumulative selection probabilities holds it (std::upper_bound on them).
  size_t pick(float u_select) const;
  // What light `light` (from `pick`) is: an emitter (index into SceneView::emitters()), a
  // point light or a directional light (index into the scene's lists).
  enum class Kind { Emitter, Point, Directional };
  struct Entry {
    Kind kind;
    size_t index;  // into emitters / point_lights / directional_lights
  };
  const Entry& light(size_t light) const { return lights_[light]; }
  // The light that emitter `emitter` is, or -1 when it emits nothing (black).
  int32_t light_of_emitter(int32_t emitter) const {
    return emitter < 0 ? -1 : emitter_to_light_[static_cast<size_t>(emitter)];
  }
  // The cumulative selection probabilities, one per light, the last exactly 1.
  const std::vector<float>& cumulative_probabilities() const { return cdf_; }
  // The emitter that light `light` (from `pick`) is, when `sample` samples it from `from`
  // by one of the bodies in light_sample_geometry.h that the path tracer's lane kernel
  // shares: a triangle (by area), or a sphere that `from` is outside of (by its cone).
  // nullptr for every other light, and for a sphere seen from on or inside it.
  const Emitter* lane_emitter(size_t light, const vec3& from) const {
    const Entry& entry = lights_[light];
    if (entry.kind != Kind::Emitter) return nullptr;
    const Emitter& e = view_.emitters()[entry.index];
    if (e.kind == Emitter::Kind::Triangle) return &e;
    return sphere_sampled_by_cone(e, from) ? &e : nullptr;
  }

 private:
  // sphere_cone_applies (light_sample_geometry.h) for emitter `e`.
  static bool sphere_sampled_by_cone(const Emitter& e, const vec3& from);
  float sphere_pdf(const Emitter& e, const vec3& from, const vec3& point, const vec3& normal) const;

  const SceneView& view_;
  std::vector<Entry> lights_;
  std::vector<float> cdf_;          // cumulative selection probability, cdf_.back() == 1
  std::vector<float> probability_;  // per light
  std::vector<int32_t> emitter_to_light_;
};

}  // namespace gibench
