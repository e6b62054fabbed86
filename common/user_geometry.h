// Lane access for Embree user-geometry callbacks (the analytic sphere and torus).
//
// Embree calls a user geometry's intersect and occluded functions with N-wide packets in
// structure-of-arrays layout: N = 1 for rtcIntersect1 / rtcOccluded1 and incoherent
// streams, N = 4, 8 or 16 when it traces a coherent stream (camera rays) as packets, with
// args->valid[i] != 0 marking the lanes to test (Embree 3 API, rtcSetGeometryIntersectFunction).
// A callback that handled lane 0 only would make packets miss the shape silently.
//
// create_user_geometry writes the bounds, intersect and occluded callbacks once; a shape
// brings only its bounding box and its root finder (sphere_geometry.cpp, torus_geometry.cpp).
#pragma once

#include <embree3/rtcore.h>

#include <optional>

#include "common/math.h"

namespace gibench {

struct UserRayLane {
  vec3 origin, direction;
  float t_near, t_far;
};

inline UserRayLane user_ray_lane(RTCRayN* rays, unsigned n, unsigned i) {
  return {vec3(RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i)),
          vec3(RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)),
          RTCRayN_tnear(rays, n, i), RTCRayN_tfar(rays, n, i)};
}

// Records a hit at distance t in lane i: the ray's new t_far, the geometric normal, the
// surface coordinates, the primitive, and the instance the ray came through (user
// geometry must record that itself).
inline void write_user_hit(const RTCIntersectFunctionNArguments* args, unsigned i, float t,
                           const vec3& normal, float u, float v) {
  const unsigned n = args->N;
  RTCRayN_tfar(RTCRayHitN_RayN(args->rayhit, n), n, i) = t;
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  RTCHitN_Ng_x(hit, n, i) = normal.x;
  RTCHitN_Ng_y(hit, n, i) = normal.y;
  RTCHitN_Ng_z(hit, n, i) = normal.z;
  RTCHitN_u(hit, n, i) = u;
  RTCHitN_v(hit, n, i) = v;
  RTCHitN_primID(hit, n, i) = args->primID;
  RTCHitN_geomID(hit, n, i) = args->geomID;
  for (unsigned level = 0; level < RTC_MAX_INSTANCE_LEVEL_COUNT; ++level)
    RTCHitN_instID(hit, n, i, level) = args->context->instID[level];
}

// Embree's convention for "occluded": t_far = −∞.
inline void mark_occluded(const RTCOccludedFunctionNArguments* args, unsigned i) {
  RTCRayN_tfar(args->ray, args->N, i) = -kInfinity;
}

// Where a ray meets a shape, as Embree's hit record wants it: the geometric normal (need not
// be unit length) and the surface coordinates.
struct UserSurfacePoint {
  vec3 normal;
  float u = 0.0f, v = 0.0f;
};

// A user geometry of one primitive, the shape `primitive` (which must outlive it), from a
// traits class of static members that says what the shape is:
//   using Primitive = ...;                         the scene's shape type (Sphere, Torus)
//   void bounds(const Primitive&, vec3& lower, vec3& upper)          its axis-aligned box
//   std::optional<double> nearest_root(const Primitive&, const UserRayLane&)
//                                                  the smallest root t in (t_near, t_far)
//   UserSurfacePoint surface_point(const Primitive&, const UserRayLane&, double t)
// A hit is the nearest root; a ray is occluded when there is any root in (t_near, t_far),
// which is the same test. Created, not committed or attached.
template <class ShapeTraits>
RTCGeometry create_user_geometry(RTCDevice device,
                                 const typename ShapeTraits::Primitive* primitive) {
  using Primitive = typename ShapeTraits::Primitive;
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry, 1);
  rtcSetGeometryUserData(geometry, const_cast<Primitive*>(primitive));
  rtcSetGeometryBoundsFunction(
      geometry,
      [](const RTCBoundsFunctionArguments* args) {
        vec3 lower, upper;
        ShapeTraits::bounds(*static_cast<const Primitive*>(args->geometryUserPtr), lower, upper);
        RTCBounds* out = args->bounds_o;
        out->lower_x = lower.x;
        out->lower_y = lower.y;
        out->lower_z = lower.z;
        out->upper_x = upper.x;
        out->upper_y = upper.y;
        out->upper_z = upper.z;
      },
      nullptr);
  rtcSetGeometryIntersectFunction(geometry, [](const RTCIntersectFunctionNArguments* args) {
    const Primitive& shape = *static_cast<const Primitive*>(args->geometryUserPtr);
    RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
      if (args->valid[i] == 0) continue;
      const UserRayLane ray = user_ray_lane(rays, args->N, i);
      const std::optional<double> t = ShapeTraits::nearest_root(shape, ray);
      if (!t) continue;
      const UserSurfacePoint point = ShapeTraits::surface_point(shape, ray, *t);
      write_user_hit(args, i, static_cast<float>(*t), point.normal, point.u, point.v);
    }
  });
  rtcSetGeometryOccludedFunction(geometry, [](const RTCOccludedFunctionNArguments* args) {
    const Primitive& shape = *static_cast<const Primitive*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
      if (args->valid[i] == 0) continue;
      if (ShapeTraits::nearest_root(shape, user_ray_lane(args->ray, args->N, i)))
        mark_occluded(args, i);
    }
  });
  return geometry;
}

}  // namespace gibench
