#include "algorithms/photon/photon_emission.h"

#include <algorithm>
#include <cmath>

#include "common/ray_spawn.h"
#include "common/sampling.h"

namespace gibench {

namespace {

float channel_mean(const Color& c) {
  return (c.r + c.g + c.b) / 3.0f;
}

// A ray leaving a point on an emitter, offset off the surface as every other spawned ray.
Ray leave_surface(const SceneView& view, const vec3& point, const vec3& error, const vec3& normal,
                  const vec3& direction) {
  SurfaceHit at;
  at.position = point;
  at.position_error = error;
  at.geometric_normal = normal;
  at.shading_normal = normal;
  return view.spawn_ray(at, direction);
}

}  // namespace

PhotonSource::PhotonSource(const SceneView& view, uint64_t photons_requested) : view_(view) {
  for (size_t i = 0; i < view.emitters().size(); ++i) {
    const Emitter& e = view.emitters()[i];
    const Color power = kPi * e.area * e.radiance * (e.two_sided ? 2.0f : 1.0f);
    if (channel_mean(power) > 0.0f) lights_.push_back({Kind::Emitter, i, power});
  }
  const Scene& scene = view.scene();
  for (size_t i = 0; i < scene.point_lights.size(); ++i) {
    const Color power = 4.0f * kPi * scene.point_lights[i].intensity;
    if (channel_mean(power) > 0.0f) lights_.push_back({Kind::Point, i, power});
  }
  const float radius = std::max(view.bounds_radius(), 1e-30f);
  for (size_t i = 0; i < scene.directional_lights.size(); ++i) {
    const Color power = kPi * radius * radius * scene.directional_lights[i].irradiance;
    if (channel_mean(power) > 0.0f) lights_.push_back({Kind::Directional, i, power});
  }
  double total = 0.0;
  for (const Light& l : lights_) total += channel_mean(l.power);
  first_photon_.assign(1, 0);
  for (const Light& l : lights_) {
    const double share = static_cast<double>(photons_requested) * channel_mean(l.power) / total;
    const uint64_t n = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(share)));
    first_photon_.push_back(first_photon_.back() + n);
  }
}

size_t PhotonSource::light_of_photon(uint64_t photon) const {
  // The last l with first_photon_[l] <= photon.
  const auto it = std::upper_bound(first_photon_.begin(), first_photon_.end(), photon);
  return static_cast<size_t>(it - first_photon_.begin()) - 1;
}

bool PhotonSource::emit(uint64_t photon, Sampler& sampler, EmittedPhoton& out) const {
  const size_t l = light_of_photon(photon);
  const Light& light = lights_[l];
  out.power = light.power / static_cast<float>(photons_of_light(l));
  const vec2 u_position = sampler.next_2d();
  const vec2 u_direction = sampler.next_2d();
  const Scene& scene = view_.scene();
  switch (light.kind) {
    case Kind::Point: {
      out.ray = Ray{scene.point_lights[light.index].position, sampling::uniform_sphere(u_direction),
                    0.0f, kInfinity};
      return true;
    }
    case Kind::Directional: {
      const vec3 d = scene.directional_lights[light.index].direction;
      const float radius = std::max(view_.bounds_radius(), 1e-30f);
      const Frame frame(d);
      const vec2 disc = sampling::uniform_disk_concentric(u_position) * radius;
      // Twice the radius behind the centre: outside the bounding sphere, so the disc's
      // rays reach every surface the light can.
      const vec3 origin =
          view_.bounds_center() - 2.0f * radius * d + disc.x * frame.s + disc.y * frame.t;
      out.ray = Ray{origin, d, 0.0f, kInfinity};
      return true;
    }
    case Kind::Emitter:
      break;
  }
  const Emitter& e = view_.emitters()[light.index];
  vec3 point, error, normal;
  if (e.kind == Emitter::Kind::Triangle) {
    const vec3 b = sampling::uniform_triangle_barycentrics(u_position);
    point = b.x * e.p0 + b.y * e.p1 + b.z * e.p2;
    error = barycentric_point_error(b, e.p0, e.p1, e.p2);
    normal = e.normal;
  } else {
    normal = sampling::uniform_sphere(u_position);
    point = e.center + e.radius * normal;
    error = sphere_point_error(point);
  }
  vec3 side = normal;
  if (e.two_sided && sampler.next_1d() < 0.5f) side = -normal;
  const vec3 direction = Frame(side).to_world(sampling::cosine_hemisphere(u_direction));
  out.ray = leave_surface(view_, point, error, normal, direction);
  return is_finite(out.ray.origin) && is_finite(direction);
}

}  // namespace gibench
