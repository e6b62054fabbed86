#include "common/light_emission.h"

#include <algorithm>

#include "common/ray_spawn.h"
#include "common/sampling.h"

namespace gibench {

bool sample_emitter_emission(const Emitter& e, vec2 u_position, vec2 u_direction, float u_side,
                             EmissionSample& out) {
  if (e.kind == Emitter::Kind::Triangle) {
    const vec3 b = sampling::uniform_triangle_barycentrics(u_position);
    out.point = b.x * e.p0 + b.y * e.p1 + b.z * e.p2;
    out.point_error = barycentric_point_error(b, e.p0, e.p1, e.p2);
    out.normal = e.normal;
  } else {
    out.normal = sampling::uniform_sphere(u_position);
    out.point = e.center + e.radius * out.normal;
    out.point_error = sphere_point_error(out.point);
  }
  vec3 side = out.normal;
  if (e.two_sided && u_side < 0.5f) side = -out.normal;
  const vec3 local = sampling::cosine_hemisphere(u_direction);
  out.direction = Frame(side).to_world(local);
  out.radiance = e.radiance;
  out.pdf_position = emitter_position_pdf(e);
  out.pdf_direction = sampling::cosine_hemisphere_pdf(local.z) * (e.two_sided ? 0.5f : 1.0f);
  out.delta_position = out.delta_direction = false;
  return is_finite(out.point) && is_finite(out.direction) && out.pdf_direction > 0.0f;
}

float emitter_direction_pdf(const Emitter& e, const vec3& normal, const vec3& direction) {
  const float cos_theta = glm::dot(normal, direction);
  if (e.two_sided) return 0.5f * sampling::cosine_hemisphere_pdf(std::fabs(cos_theta));
  return cos_theta > 0.0f ? sampling::cosine_hemisphere_pdf(cos_theta) : 0.0f;
}

EmissionSample point_light_emission(const PointLight& light, vec2 u_direction) {
  EmissionSample out;
  out.point = light.position;
  out.direction = sampling::uniform_sphere(u_direction);
  out.radiance = light.intensity;
  out.pdf_position = 1.0f;
  out.pdf_direction = point_light_direction_pdf();
  out.delta_position = true;
  return out;
}

EmissionSample directional_light_emission(const SceneView& view, const DirectionalLight& light,
                                          vec2 u_position) {
  EmissionSample out;
  const vec3 d = light.direction;
  const float radius = std::max(view.bounds_radius(), 1e-30f);
  const Frame frame(d);
  const vec2 disc = sampling::uniform_disk_concentric(u_position) * radius;
  // Twice the radius behind the centre: outside the bounding sphere, so the disc's rays
  // reach every surface the light can.
  out.point = view.bounds_center() - 2.0f * radius * d + disc.x * frame.s + disc.y * frame.t;
  out.direction = d;
  out.radiance = light.irradiance;
  out.pdf_position = 1.0f / (kPi * radius * radius);
  out.pdf_direction = 1.0f;
  out.delta_direction = true;
  return out;
}

SurfaceHit emission_surface(const EmissionSample& sample) {
  SurfaceHit at;
  at.position = sample.point;
  at.position_error = sample.point_error;
  at.geometric_normal = sample.normal;
  at.shading_normal = sample.normal;
  return at;
}

Ray emission_ray(const SceneView& view, const EmissionSample& sample) {
  // Point and directional lights lie on no surface: their rays start at the point itself.
  if (sample.delta_position || sample.delta_direction)
    return Ray{sample.point, sample.direction, 0.0f, kInfinity};
  return view.spawn_ray(emission_surface(sample), sample.direction);
}

}  // namespace gibench
