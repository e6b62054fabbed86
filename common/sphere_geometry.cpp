#include "common/sphere_geometry.h"

#include <cmath>

#include "common/user_geometry.h"

namespace gibench {

std::optional<SphereRoots> intersect_sphere(const Sphere& sphere, const vec3& origin,
                                            const vec3& direction) {
  const glm::dvec3 d(direction);
  const glm::dvec3 f = glm::dvec3(origin) - glm::dvec3(sphere.center);
  const double r = sphere.radius;
  const double a = glm::dot(d, d);
  const double b = -glm::dot(f, d);  // half of the usual −b
  // |f + (b/a)·d|² is the squared distance from the centre to the ray's closest point;
  // r² minus it is the discriminant divided by a, free of the catastrophic cancellation of
  // b² − a·c when the ray starts far away.
  const glm::dvec3 closest = f + (b / a) * d;
  const double discriminant = a * (r * r - glm::dot(closest, closest));
  if (discriminant < 0.0) return std::nullopt;
  const double c = glm::dot(f, f) - r * r;
  const double q = b + std::copysign(std::sqrt(discriminant), b);
  double t0, t1;
  if (q == 0.0) {
    t0 = t1 = 0.0;
  } else {
    t0 = c / q;
    t1 = q / a;
  }
  if (t0 > t1) std::swap(t0, t1);
  return SphereRoots{t0, t1};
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
