#include "common/sphere_geometry.h"

#include <cmath>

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

// gibench only issues single rays (rtcIntersect1 / rtcOccluded1), so N is 1 here.
void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
  if (args->N != 1 || args->valid[0] == 0) return;
  const auto* sphere = static_cast<const Sphere*>(args->geometryUserPtr);
  RTCRayHit* rayhit = reinterpret_cast<RTCRayHit*>(args->rayhit);
  RTCRay& ray = rayhit->ray;
  const vec3 origin(ray.org_x, ray.org_y, ray.org_z);
  const vec3 direction(ray.dir_x, ray.dir_y, ray.dir_z);
  const auto roots = intersect_sphere(*sphere, origin, direction);
  if (!roots) return;
  double t = roots->t0;
  if (t <= ray.tnear || t >= ray.tfar) t = roots->t1;
  if (t <= ray.tnear || t >= ray.tfar) return;
  ray.tfar = static_cast<float>(t);
  RTCHit& hit = rayhit->hit;
  const glm::dvec3 p = glm::dvec3(origin) + t * glm::dvec3(direction);
  const glm::dvec3 n = p - glm::dvec3(sphere->center);
  hit.Ng_x = static_cast<float>(n.x);
  hit.Ng_y = static_cast<float>(n.y);
  hit.Ng_z = static_cast<float>(n.z);
  hit.u = 0.0f;
  hit.v = 0.0f;
  hit.primID = args->primID;
  hit.geomID = args->geomID;
  // User geometry must record the instance it was reached through itself.
  for (unsigned level = 0; level < RTC_MAX_INSTANCE_LEVEL_COUNT; ++level)
    hit.instID[level] = args->context->instID[level];
}

void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
  if (args->N != 1 || args->valid[0] == 0) return;
  const auto* sphere = static_cast<const Sphere*>(args->geometryUserPtr);
  RTCRay* ray = reinterpret_cast<RTCRay*>(args->ray);
  const vec3 origin(ray->org_x, ray->org_y, ray->org_z);
  const vec3 direction(ray->dir_x, ray->dir_y, ray->dir_z);
  const auto roots = intersect_sphere(*sphere, origin, direction);
  if (!roots) return;
  const bool hit0 = roots->t0 > ray->tnear && roots->t0 < ray->tfar;
  const bool hit1 = roots->t1 > ray->tnear && roots->t1 < ray->tfar;
  if (hit0 || hit1) ray->tfar = -kInfinity;  // Embree's convention for "occluded"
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
