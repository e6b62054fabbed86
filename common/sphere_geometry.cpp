#include "common/sphere_geometry.h"

#include <cmath>

#include "common/ray_sphere.h"
#include "common/user_geometry.h"

namespace gibench {

std::optional<SphereRoots> intersect_sphere(const Sphere& sphere, const vec3& origin,
                                            const vec3& direction) {
  const RaySphereQuadratic<float> quadratic =
      ray_sphere_quadratic(sphere.center, sphere.radius, origin, direction);
  if (!quadratic.hit) return std::nullopt;
  const RaySphereRoots<float> roots = ray_sphere_roots(quadratic);
  return SphereRoots{roots.t0, roots.t1};
}

namespace {

struct SphereTraits {
  using Primitive = Sphere;
  static void bounds(const Sphere& sphere, vec3& lower, vec3& upper) {
    lower = sphere.center - vec3(sphere.radius);
    upper = sphere.center + vec3(sphere.radius);
  }
  static std::optional<double> nearest_root(const Sphere& sphere, const UserRayLane& ray) {
    const auto roots = intersect_sphere(sphere, ray.origin, ray.direction);
    if (!roots) return std::nullopt;
    for (const double t : {roots->t0, roots->t1})
      if (t > ray.t_near && t < ray.t_far) return t;
    return std::nullopt;
  }
  // The unnormalised outward normal p − c, in double.
  static UserSurfacePoint surface_point(const Sphere& sphere, const UserRayLane& ray, double t) {
    const glm::dvec3 p = glm::dvec3(ray.origin) + t * glm::dvec3(ray.direction);
    return {vec3(p - glm::dvec3(sphere.center)), 0.0f, 0.0f};
  }
};

}  // namespace

RTCGeometry create_sphere_geometry(RTCDevice device, const Sphere* sphere) {
  return create_user_geometry<SphereTraits>(device, sphere);
}

}  // namespace gibench
