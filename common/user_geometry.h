// Lane access for Embree user-geometry callbacks (the analytic sphere and torus).
//
// Embree calls a user geometry's intersect and occluded functions with N-wide packets in
// structure-of-arrays layout: N = 1 for rtcIntersect1 / rtcOccluded1 and incoherent
// streams, N = 4, 8 or 16 when it traces a coherent stream (camera rays) as packets, with
// args->valid[i] != 0 marking the lanes to test (Embree 3 API, rtcSetGeometryIntersectFunction).
// A callback that handled lane 0 only would make packets miss the shape silently.
#pragma once

#include <embree3/rtcore.h>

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

}  // namespace gibench
