#include "common/lights.h"

#include <algorithm>

#include "common/ray_spawn.h"
#include "common/sampling.h"
#include "common/sphere_geometry.h"

namespace gibench {

namespace {

// Mean of the channels: a power measure that, unlike luminance, never gives zero to a
// coloured light that does emit (a pure blue light still gets chosen).
float channel_mean(const Color& c) {
  return (c.r + c.g + c.b) / 3.0f;
}

// Points closer to a sphere's centre than this (relative to r²) sample it by area: from on
// or inside the sphere, the cone construction is undefined.
constexpr float kSphereInsideTolerance = 1e-4f;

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
  if (e.kind == Emitter::Kind::Triangle) {
    const vec3 b = sampling::uniform_triangle_barycentrics(u);
    out.point = b.x * e.p0 + b.y * e.p1 + b.z * e.p2;
    out.point_error = barycentric_point_error(b, e.p0, e.p1, e.p2);
    out.normal = e.normal;
  } else {
    const vec3 to_center = e.center - from;
    const float distance2 = glm::dot(to_center, to_center);
    const float radius2 = e.radius * e.radius;
    if (distance2 <= radius2 * (1.0f + kSphereInsideTolerance)) {
      out.normal = sampling::uniform_sphere(u);
      out.point = e.center + e.radius * out.normal;
      out.point_error = sphere_point_error(out.point);
    } else {
      // Uniform in the cone of directions that hit the sphere; the point is where that
      // direction first meets it.
      const float sin2_theta_max = radius2 / distance2;
      const float cos_theta_max = safe_sqrt(1.0f - sin2_theta_max);
      const float distance = std::sqrt(distance2);
      const vec3 axis = to_center / distance;
      const vec3 wi = Frame(axis).to_world(sampling::uniform_cone(u, cos_theta_max));
      const Sphere sphere{e.center, e.radius};
      const auto roots = intersect_sphere(sphere, from, wi);
      // A direction at the cone's rim can miss by rounding; the tangent point is then the
      // closest point of the ray to the centre.
      const float t = roots ? static_cast<float>(roots->t0) : glm::dot(to_center, wi);
      out.point = from + t * wi;
      out.normal = glm::normalize(out.point - e.center);
      out.point = e.center + e.radius * out.normal;
      out.point_error = sphere_point_error(out.point);
      out.wi = wi;
      out.radiance = e.radiance;
      if (!e.two_sided && glm::dot(-wi, out.normal) <= 0.0f) return false;
      out.pdf = select * sampling::uniform_cone_pdf(cos_theta_max);
      return out.pdf > 0.0f;
    }
  }
  const vec3 d = out.point - from;
  const float distance2 = glm::dot(d, d);
  // −d·n = |d| cos θ_light, computed beside |d|² rather than from the unit direction after
  // the square root, so that the square root and the division below are the only links in
  // the chain from the point to the density.
  const float d_cos_light = -glm::dot(d, out.normal);
  if (!(distance2 > 0.0f)) return false;
  if (!e.two_sided && d_cos_light <= 0.0f) return false;
  if (d_cos_light == 0.0f) return false;
  const float distance = std::sqrt(distance2);
  out.wi = d * (1.0f / distance);
  out.radiance = e.radiance;
  // Area density 1/A converted to solid angle (pbrt-v4 eq. 4.13):
  // dist² / (A |cos θ_light|) = dist³ / (A |−d·n|).
  out.pdf = select * distance2 * distance / (e.area * std::fabs(d_cos_light));
  return std::isfinite(out.pdf) && out.pdf > 0.0f;
}

float LightSampler::sphere_pdf(const Emitter& e, const vec3& from, const vec3& point,
                               const vec3& normal) const {
  const vec3 to_center = e.center - from;
  const float distance2 = glm::dot(to_center, to_center);
  const float radius2 = e.radius * e.radius;
  if (distance2 <= radius2 * (1.0f + kSphereInsideTolerance)) {
    const vec3 d = point - from;
    const float cos_light = std::fabs(glm::dot(glm::normalize(d), normal));
    return cos_light > 0.0f ? glm::dot(d, d) / (e.area * cos_light) : 0.0f;
  }
  const float cos_theta_max = safe_sqrt(1.0f - radius2 / distance2);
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
