#include "common/lights.h"

#include <algorithm>

#include "common/light_sample_geometry.h"
#include "common/ray_spawn.h"
#include "common/sampling.h"

namespace gibench {

namespace {

// Mean of the channels: a power measure that, unlike luminance, never gives zero to a
// coloured light that does emit (a pure blue light still gets chosen).
float channel_mean(const Color& c) {
  return (c.r + c.g + c.b) / 3.0f;
}

}  // namespace

LightSampler::LightSampler(const SceneView& view) : view_(view) {
  std::vector<float> power;
  const auto& emitters = view.emitters();
  emitter_to_light_.assign(emitters.size(), -1);
  for (size_t i = 0; i < emitters.size(); ++i) {
    const Emitter& e = emitters[i];
    // Φ = π · A · L for a Lambertian emitter, twice that when it radiates from both sides.
    const float sides = e.two_sided ? 2.0f : 1.0f;
    const float p = kPi * e.area * channel_mean(e.radiance) * sides;
    if (!(p > 0.0f)) continue;
    emitter_to_light_[i] = static_cast<int32_t>(lights_.size());
    lights_.push_back({Kind::Emitter, i});
    power.push_back(p);
  }
  const Scene& scene = view.scene();
  for (size_t i = 0; i < scene.point_lights.size(); ++i) {
    const float p = 4.0f * kPi * channel_mean(scene.point_lights[i].intensity);
    if (!(p > 0.0f)) continue;
    lights_.push_back({Kind::Point, i});
    power.push_back(p);
  }
  for (size_t i = 0; i < scene.directional_lights.size(); ++i) {
    // The power crossing a disk that covers the scene.
    const float radius = std::max(view.bounds_radius(), 1e-30f);
    const float p = kPi * radius * radius * channel_mean(scene.directional_lights[i].irradiance);
    if (!(p > 0.0f)) continue;
    lights_.push_back({Kind::Directional, i});
    power.push_back(p);
  }
  double total = 0.0;
  for (float p : power) total += p;
  double running = 0.0;
  for (float p : power) {
    probability_.push_back(static_cast<float>(p / total));
    running += p;
    cdf_.push_back(static_cast<float>(running / total));
  }
  if (!cdf_.empty()) cdf_.back() = 1.0f;
}

float LightSampler::selection_probability(size_t light) const {
  return probability_.at(light);
}

size_t LightSampler::pick(float u_select) const {
  // std::upper_bound without branches: each halving step is a conditional move, so a random
  // u_select costs no mispredicted jumps (with two lights, the plain search mispredicted every
  // other sample). Khuong & Morin 2017, "Array Layouts for Comparison-Based Searching", §3.
  const float* base = cdf_.data();
  size_t n = cdf_.size();
  while (n > 1) {
    const size_t half = n / 2;
    base = base[half] <= u_select ? base + half : base;
    n -= half;
  }
  const size_t first_greater = static_cast<size_t>(base - cdf_.data()) + (*base <= u_select);
  return std::min(first_greater, lights_.size() - 1);
}

bool LightSampler::sphere_sampled_by_cone(const Emitter& e, const vec3& from) {
  return sphere_cone_applies(e.center, e.radius, from);
}

bool LightSampler::sample(const vec3& from, float u_select, vec2 u, LightSample& out) const {
  if (lights_.empty()) return false;
  const size_t light = pick(u_select);
  const float select = probability_[light];
  const Entry& entry = lights_[light];
  const Scene& scene = view_.scene();

  switch (entry.kind) {
    case Kind::Point: {
      const PointLight& l = scene.point_lights[entry.index];
      const vec3 d = l.position - from;
      const float distance2 = glm::dot(d, d);
      if (!(distance2 > 0.0f)) return false;
      out.wi = d / std::sqrt(distance2);
      out.point = l.position;
      out.normal = vec3(0.0f);
      out.at_infinity = false;
      out.radiance = l.intensity / distance2;  // E = I / r² (inverse-square law)
      out.pdf = select;
      out.is_delta = true;
      return true;
    }
    case Kind::Directional: {
      const DirectionalLight& l = scene.directional_lights[entry.index];
      out.wi = -l.direction;
      out.point = from + out.wi * (2.0f * view_.bounds_radius() +
                                   glm::length(from - view_.bounds_center()));
      out.normal = vec3(0.0f);
      out.at_infinity = true;
      out.radiance = l.irradiance;
      out.pdf = select;
      out.is_delta = true;
      return true;
    }
    case Kind::Emitter:
      break;
  }

  const Emitter& e = view_.emitters()[entry.index];
  out.is_delta = false;
  out.at_infinity = false;
  out.radiance = e.radiance;
  LightPoint<float> at;
  if (e.kind == Emitter::Kind::Triangle) {
    at = triangle_point(u.x, u.y, e.p0, e.p1, e.p2, e.normal);
  } else if (sphere_cone_applies(e.center, e.radius, from)) {
    const ConeSample<float> cone =
        sphere_cone_sample(u.x, u.y, from, e.center, e.radius, e.two_sided, select);
    out.point = cone.at.point;
    out.point_error = cone.at.error;
    out.normal = cone.at.normal;
    out.wi = cone.direction.wi;
    out.pdf = cone.direction.pdf;
    return cone.direction.valid;
  } else {
    at.normal = sampling::uniform_sphere(u);
    at.point = e.center + e.radius * at.normal;
    at.error = sphere_point_error(at.point);
  }
  out.point = at.point;
  out.point_error = at.error;
  out.normal = at.normal;
  const DirectionSample<float> direction =
      area_sample_direction(from, at, e.two_sided, e.area, select);
  out.wi = direction.wi;
  out.pdf = direction.pdf;
  return direction.valid;
}

float LightSampler::sphere_pdf(const Emitter& e, const vec3& from, const vec3& point,
                               const vec3& normal) const {
  if (!sphere_cone_applies(e.center, e.radius, from)) {
    const vec3 d = point - from;
    const float cos_light = std::fabs(glm::dot(glm::normalize(d), normal));
    return cos_light > 0.0f ? glm::dot(d, d) / (e.area * cos_light) : 0.0f;
  }
  const vec3 to_center = e.center - from;
  const float cos_theta_max =
      safe_sqrt(1.0f - e.radius * e.radius / glm::dot(to_center, to_center));
  return sampling::uniform_cone_pdf(cos_theta_max);
}

float LightSampler::pdf(const vec3& from, int32_t emitter, const vec3& point,
                        const vec3& normal) const {
  if (emitter < 0) return 0.0f;
  const int32_t light = emitter_to_light_[static_cast<size_t>(emitter)];
  if (light < 0) return 0.0f;
  const Emitter& e = view_.emitters()[static_cast<size_t>(emitter)];
  const float select = probability_[static_cast<size_t>(light)];
  if (e.kind == Emitter::Kind::Sphere) return select * sphere_pdf(e, from, point, normal);
  const vec3 d = point - from;
  const float distance2 = glm::dot(d, d);
  const float cos_light = std::fabs(glm::dot(d, normal)) / std::sqrt(distance2);
  if (!(cos_light > 0.0f)) return 0.0f;
  return select * distance2 / (e.area * cos_light);
}

}  // namespace gibench
