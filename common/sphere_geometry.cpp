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

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* sphere = static_cast<const Sphere*>(args->geometryUserPtr);
  RTCBounds* out = args->bounds_o;
  out->lower_x = sphere->center.x - sphere->radius;
  out->lower_y = sphere->center.y - sphere->radius;
  out->lower_z = sphere->center.z - sphere->radius;
  out->upper_x = sphere->center.x + sphere->radius;
  out->upper_y = sphere->center.y + sphere->radius;
  out->upper_z = sphere->center.z + sphere->radius;
}

void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* sphere = static_cast<const Sphere*>(args->geometryUserPtr);
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const UserRayLane ray = user_ray_lane(rays, args->N, i);
    const auto roots = intersect_sphere(*sphere, ray.origin, ray.direction);
    if (!roots) continue;
    double t = roots->t0;
    if (t <= ray.t_near || t >= ray.t_far) t = roots->t1;
    if (t <= ray.t_near || t >= ray.t_far) continue;
    const glm::dvec3 p = glm::dvec3(ray.origin) + t * glm::dvec3(ray.direction);
    const glm::dvec3 n = p - glm::dvec3(sphere->center);
    write_user_hit(args, i, static_cast<float>(t), vec3(n), 0.0f, 0.0f);
  }
}

void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* sphere = static_cast<const Sphere*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const UserRayLane ray = user_ray_lane(args->ray, args->N, i);
    const auto roots = intersect_sphere(*sphere, ray.origin, ray.direction);
    if (!roots) continue;
    const bool hit0 = roots->t0 > ray.t_near && roots->t0 < ray.t_far;
    const bool hit1 = roots->t1 > ray.t_near && roots->t1 < ray.t_far;
    if (hit0 || hit1) mark_occluded(args, i);
  }
}

}  // namespace

RTCGeometry create_sphere_geometry(RTCDevice device, const Sphere* sphere) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry, 1);
  rtcSetGeometryUserData(geometry, const_cast<Sphere*>(sphere));
  rtcSetGeometryBoundsFunction(geometry, sphere_bounds, nullptr);
  rtcSetGeometryIntersectFunction(geometry, sphere_intersect);
  rtcSetGeometryOccludedFunction(geometry, sphere_occluded);
  return geometry;
}

}  // namespace gibench
