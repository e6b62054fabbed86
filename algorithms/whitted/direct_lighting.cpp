// Direct illumination with shadow rays from every light (Whitted 1980; the lecture's
// "Simulating shadows" and "Area light sources"); see direct_lighting.h.
#include "algorithms/whitted/direct_lighting.h"

#include <algorithm>

namespace gibench::whitted {

void DirectLightCounters::add(const DirectLightCounters& other) {
  shadow_rays += other.shadow_rays;
  shadow_rays_blocked += other.shadow_rays_blocked;
  lights_culled += other.lights_culled;
}

DirectLighting::DirectLighting(const SceneView& view, LightSampling sampling,
                               int samples_per_emitter)
    : view_(view),
      rule_(sampling, samples_per_emitter),
      inverse_samples_(1.0f / static_cast<float>(samples_per_emitter)) {}

size_t DirectLighting::light_count() const {
  const Scene& scene = view_.scene();
  return scene.point_lights.size() + scene.directional_lights.size() + view_.emitters().size();
}

bool DirectLighting::emitter_can_reach(const Emitter& emitter, const vec3& q,
                                       const Side& side) const {
  if (emitter.kind == Emitter::Kind::Triangle) {
    // A one-sided emitter radiates only to the side its normal faces.
    if (!emitter.two_sided && glm::dot(q - emitter.p0, emitter.normal) <= 0.0f) return false;
    // A triangle entirely on or below either tangent plane sends nothing the surface reflects
    // (the triangle is convex: if its corners are below, all of it is).
    for (const vec3& n : {side.geometric, side.shading}) {
      const float above = std::max(
          {glm::dot(emitter.p0 - q, n), glm::dot(emitter.p1 - q, n), glm::dot(emitter.p2 - q, n)});
      if (above <= 0.0f) return false;
    }
    return true;
  }
  const vec3 to_center = emitter.center - q;
  // Outward emission cannot reach a point inside the sphere.
  if (!emitter.two_sided && glm::dot(to_center, to_center) <= emitter.radius * emitter.radius)
    return false;
  // The whole sphere below a tangent plane: its highest point c·n + r is at or under it.
  for (const vec3& n : {side.geometric, side.shading})
    if (glm::dot(to_center, n) + emitter.radius <= 0.0f) return false;
  return true;
}

Color DirectLighting::emitter_irradiance(const Emitter& emitter, const SurfaceHit& hit,
                                         const Side& side, Sampler& sampler,
                                         DirectLightCounters& counters) const {
  const EmitterDomain domain(emitter, hit.position);
  Color sum(0.0f);
  for (int k = 0, column = 0, row = 0; k < rule_.count(); ++k) {
    const EmitterPoint p = domain.point(rule_.cell_point(column, row, sampler));
    if (++column == rule_.side()) {
      column = 0;
      ++row;
    }
    const vec3 d = p.position - hit.position;
    const float distance2 = glm::dot(d, d);
    if (!(distance2 > 0.0f)) continue;
    // cosθ_q cosθ_p / d² = (d·n_q / d²) (−d·n_p / d²): no square root on the way to the
    // shadow ray, and each factor stays near 1/|d|, far from float's range limits.
    const float inverse_distance2 = 1.0f / distance2;
    const float cos_surface_over_distance = glm::dot(d, side.shading) * inverse_distance2;
    if (cos_surface_over_distance <= 0.0f || glm::dot(d, side.geometric) <= 0.0f) continue;
    float cos_light_over_distance = -glm::dot(d, p.normal) * inverse_distance2;
    if (emitter.two_sided) cos_light_over_distance = std::fabs(cos_light_over_distance);
    if (cos_light_over_distance <= 0.0f) continue;
    ++counters.shadow_rays;
    if (view_.occluded(view_.spawn_ray_to(hit, p.position, p.normal, p.error))) {
      ++counters.shadow_rays_blocked;
      continue;
    }
    // One term of (A/N) Σ L cosθ_q cosθ_p / d²; A/N is applied once below.
    sum += emitter.radiance * (cos_surface_over_distance * cos_light_over_distance);
  }
  return sum * (domain.area() * inverse_samples_);
}

Color DirectLighting::irradiance(const SurfaceHit& hit, const vec3& towards_viewer,
                                 Sampler& sampler, DirectLightCounters& counters) const {
  const bool viewer_in_front = glm::dot(towards_viewer, hit.geometric_normal) >= 0.0f;
  const Side side{viewer_in_front ? hit.geometric_normal : -hit.geometric_normal,
                  viewer_in_front ? hit.shading_normal : -hit.shading_normal};
  const Scene& scene = view_.scene();
  Color irradiance(0.0f);

  // A delta light's one direction, checked against both sides before its shadow ray.
  const auto facing_cosine = [&](const vec3& wi) {
    const float cos_surface = glm::dot(wi, side.shading);
    return cos_surface > 0.0f && glm::dot(wi, side.geometric) > 0.0f ? cos_surface : 0.0f;
  };

  for (const PointLight& light : scene.point_lights) {
    const vec3 d = light.position - hit.position;
    const float distance2 = glm::dot(d, d);
    const float cos_surface = distance2 > 0.0f ? facing_cosine(d / std::sqrt(distance2)) : 0.0f;
    if (!(cos_surface > 0.0f)) {
      ++counters.lights_culled;
      continue;
    }
    ++counters.shadow_rays;
    if (view_.occluded(view_.spawn_ray_to(hit, light.position))) {
      ++counters.shadow_rays_blocked;
      continue;
    }
    irradiance += light.intensity * (cos_surface / distance2);  // inverse-square law
  }

  for (const DirectionalLight& light : scene.directional_lights) {
    const vec3 wi = -light.direction;
    const float cos_surface = facing_cosine(wi);
    if (!(cos_surface > 0.0f)) {
      ++counters.lights_culled;
      continue;
    }
    ++counters.shadow_rays;
    if (view_.occluded(view_.spawn_ray(hit, wi))) {  // unbounded: the light is at infinity
      ++counters.shadow_rays_blocked;
      continue;
    }
    irradiance += light.irradiance * cos_surface;
  }

  for (const Emitter& emitter : view_.emitters()) {
    if (!emitter_can_reach(emitter, hit.position, side)) {
      ++counters.lights_culled;
      continue;
    }
    irradiance += emitter_irradiance(emitter, hit, side, sampler, counters);
  }
  return irradiance;
}

}  // namespace gibench::whitted
