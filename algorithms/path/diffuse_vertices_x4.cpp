// The path tracer's most common vertex, four at a time: a diffuse surface whose light sample
// falls on an emitting triangle. `sample_light` and `scatter` (path_tracer.cpp), with what
// they call for this case (LightSampler::sample's triangle branch, bsdf_evaluate, bsdf_pdf,
// bsdf_sample's diffuse branch, offset_ray_origin, ray_between), are restated here on four
// lanes of SSE registers, operation for operation in the scalar code's order, so that each
// lane gives the scalar code's bits (simd4.h); each branch that skips or ends a step becomes
// a lane mask, with the scalar condition's NaN behaviour. The test
// PathTracer.TileWavefrontEqualsTracingEachPathAlone compares every pixel with `radiance`,
// which runs only the scalar code.
//
// Why: the scalar steps are chains of square roots and divisions, each waiting on the last,
// one path after another (docs/performance.md's profile); four independent paths per
// instruction fill those waits.
#include "algorithms/path/path_tracer.h"
#include "common/ray_spawn.h"
#include "common/sampling.h"
#include "common/simd4.h"

namespace gibench {

namespace {

using simd4::F4;
using simd4::I4;
using simd4::splat;
using simd4::V3;

constexpr F4 kZero = {0.0f, 0.0f, 0.0f, 0.0f};
constexpr F4 kOne = {1.0f, 1.0f, 1.0f, 1.0f};

// offset_ray_origin (ray_spawn.h).
V3 offset_ray_origin_x4(const V3& p, const V3& error, const V3& n, const V3& towards) {
  const F4 bound = simd4::max_component(error);
  const F4 d = simd4::dot(simd4::abs(n), V3{bound, bound, bound});
  V3 offset = d * n;
  offset = simd4::select(simd4::dot(towards, n) < kZero, -offset, offset);
  const V3 origin = p + offset;
  const auto step_away = [](F4 o, F4 off) {
    return simd4::select(off > kZero, simd4::next_float_up(o),
                         simd4::select(off < kZero, simd4::next_float_down(o), o));
  };
  return {step_away(origin.x, offset.x), step_away(origin.y, offset.y),
          step_away(origin.z, offset.z)};
}

// sampling::cosine_hemisphere: the concentric map (Shirley & Chiu 1997) with its quarter-turn
// polynomials, lifted onto the hemisphere (Malley's method). Both wedge cases are computed
// and the lane's chosen by the same test as the scalar branch.
V3 cosine_hemisphere_x4(F4 ux, F4 uy) {
  const F4 ox = splat(2.0f) * ux - kOne, oy = splat(2.0f) * uy - kOne;
  const I4 centre = (ox == kZero) & (oy == kZero);
  const I4 x_major = simd4::abs(ox) > simd4::abs(oy);
  const F4 major = simd4::select(x_major, ox, oy), minor = simd4::select(x_major, oy, ox);
  const F4 a = splat(kPi / 4.0f) * (minor / major);
  const F4 a2 = a * a;
  const F4 cos_a =
      kOne + a2 * (splat(-1.0f / 2.0f) +
                   a2 * (splat(1.0f / 24.0f) +
                         a2 * (splat(-1.0f / 720.0f) +
                               a2 * (splat(1.0f / 40320.0f) + a2 * splat(-1.0f / 3628800.0f)))));
  const F4 sin_a =
      a * (kOne + a2 * (splat(-1.0f / 6.0f) +
                        a2 * (splat(1.0f / 120.0f) +
                              a2 * (splat(-1.0f / 5040.0f) + a2 * splat(1.0f / 362880.0f)))));
  // Wedges around ±x: major·(cos a, sin a); around ±y: major·(sin a, cos a).
  const F4 x = simd4::select(centre, kZero, major * simd4::select(x_major, cos_a, sin_a));
  const F4 y = simd4::select(centre, kZero, major * simd4::select(x_major, sin_a, cos_a));
  const F4 radius = major;  // +0 at the centre, as the scalar code returns
  const F4 z = simd4::max(simd4::safe_sqrt(kOne - radius * radius),
                          splat(sampling::detail::kMinCosineHemisphereCos));
  return {x, y, z};
}

// Frame(n).to_world(v) (math.h): Duff et al. 2017's basis around n.
V3 to_world_x4(const V3& n, const V3& v) {
  const F4 sign = simd4::copysign_one(n.z);
  const F4 a = splat(-1.0f) / (sign + n.z);
  const F4 b = n.x * n.y * a;
  const V3 s{kOne + sign * n.x * n.x * a, sign * b, -sign * n.x};
  const V3 t{b, sign + n.y * n.y * a, -n.y};
  return s * v.x + t * v.y + n * v.z;
}

I4 is_black_x4(const V3& c) {
  return (c.x == kZero) & (c.y == kZero) & (c.z == kZero);
}

vec3 lane(const V3& v, size_t l) {
  return vec3(v.x[l], v.y[l], v.z[l]);
}

}  // namespace

void PathTracer::shade_diffuse_x4(PathBatch& batch, StepOutput& out, PathCounters& counters) const {
  std::array<DiffuseLane, kLanes>& lanes = batch.lanes;
  const size_t count = batch.waiting;
  batch.waiting = 0;
  // Idle lanes repeat lane 0; what they compute is dropped.
  for (size_t l = count; l < kLanes; ++l) lanes[l] = lanes[0];

  const auto gather = [&](auto get) {
    return F4{get(lanes[0]), get(lanes[1]), get(lanes[2]), get(lanes[3])};
  };
  const auto gather3 = [&](auto get) {
    return V3{gather([&](const DiffuseLane& l) { return get(l).x; }),
              gather([&](const DiffuseLane& l) { return get(l).y; }),
              gather([&](const DiffuseLane& l) { return get(l).z; })};
  };
  const auto gather_mask = [&](auto get) {
    return I4{get(lanes[0]) ? -1 : 0, get(lanes[1]) ? -1 : 0, get(lanes[2]) ? -1 : 0,
              get(lanes[3]) ? -1 : 0};
  };
  const V3 position = gather3([](const DiffuseLane& l) { return l.hit->position; });
  const V3 position_error = gather3([](const DiffuseLane& l) { return l.hit->position_error; });
  const V3 geometric = gather3([](const DiffuseLane& l) { return l.hit->geometric_normal; });
  const V3 shading = gather3([](const DiffuseLane& l) { return l.hit->shading_normal; });
  const V3 albedo = gather3([](const DiffuseLane& l) { return l.hit->material->albedo; });
  const V3 wo = gather3([](const DiffuseLane& l) { return l.wo; });
  const V3 throughput =
      gather3([&](const DiffuseLane& l) { return batch.paths[l.path].throughput; });

  // bsdf.cpp's normals_towards: both normals flipped to wo's side.
  const I4 front = simd4::dot(wo, geometric) >= kZero;
  const V3 sided_geometric = simd4::select(front, geometric, -geometric);
  const V3 sided_shading = simd4::select(front, shading, -shading);
  const V3 f = albedo * splat(kInvPi);  // bsdf_evaluate's Lambertian ρ/π

  // ---- sample_light: LightSampler::sample's triangle branch.
  const V3 p0 = gather3([](const DiffuseLane& l) { return l.light->p0; });
  const V3 p1 = gather3([](const DiffuseLane& l) { return l.light->p1; });
  const V3 p2 = gather3([](const DiffuseLane& l) { return l.light->p2; });
  const V3 light_normal = gather3([](const DiffuseLane& l) { return l.light->normal; });
  const V3 light_radiance = gather3([](const DiffuseLane& l) { return l.light->radiance; });
  const F4 light_area = gather([](const DiffuseLane& l) { return l.light->area; });
  const F4 light_probability = gather([](const DiffuseLane& l) { return l.light_probability; });
  const I4 two_sided = gather_mask([](const DiffuseLane& l) { return l.light->two_sided; });
  const F4 u0 = gather([](const DiffuseLane& l) { return l.u_light.x; });
  const F4 u1 = gather([](const DiffuseLane& l) { return l.u_light.y; });
  // sampling::uniform_triangle_barycentrics (Osada et al. 2002, eq. 1).
  const F4 sqrt_u0 = simd4::sqrt(u0);
  const F4 b2 = sqrt_u0 * u1;
  const F4 b1 = sqrt_u0 - b2;
  const F4 b0 = kOne - sqrt_u0;
  const V3 point = b0 * p0 + b1 * p1 + b2 * p2;
  const V3 point_error =
      splat(gamma_bound(7)) * (simd4::abs(b0 * p0) + simd4::abs(b1 * p1) + simd4::abs(b2 * p2));
  const V3 d = point - position;
  const F4 distance2 = simd4::dot(d, d);
  const F4 d_cos_light = -simd4::dot(d, light_normal);
  I4 shadow = (distance2 > kZero) & (two_sided | ~(d_cos_light <= kZero)) & ~(d_cos_light == kZero);
  const F4 distance = simd4::sqrt(distance2);
  const V3 wi = d * (kOne / distance);
  const F4 light_pdf =
      light_probability * distance2 * distance / (light_area * simd4::abs(d_cos_light));
  shadow &= simd4::is_finite(light_pdf) & (light_pdf > kZero);
  // bsdf_evaluate: zero unless wi is above both sided normals, and for a black albedo.
  const F4 cos_shading = simd4::dot(wi, sided_shading);
  shadow &= ~(simd4::dot(wi, sided_geometric) <= kZero) & ~(cos_shading <= kZero) & ~is_black_x4(f);
  // spawn_ray_to(hit, point, normal, error) and ray_between: each end offset towards the other.
  const V3 shadow_origin =
      offset_ray_origin_x4(position, position_error, geometric, point - position);
  const V3 pulled = offset_ray_origin_x4(point, point_error, light_normal, position - point);
  const V3 segment = pulled - shadow_origin;
  const F4 segment_length = simd4::sqrt(simd4::dot(segment, segment));
  const V3 shadow_direction = segment * (kOne / segment_length);
  const F4 shadow_t_max = segment_length * splat(1.0f - kShadowRayShortening);
  // The power-heuristic-weighted estimate, as in sample_light.
  const F4 cos_theta = simd4::abs(simd4::dot(wi, shading));
  const F4 pdf_bsdf = cos_shading * splat(kInvPi);
  const F4 scale = cos_theta * light_pdf / (light_pdf * light_pdf + pdf_bsdf * pdf_bsdf);
  const V3 contribution = throughput * f * light_radiance * scale;

  // ---- scatter: bsdf_sample's diffuse branch, then Russian roulette.
  const F4 v0 = gather([](const DiffuseLane& l) { return l.u_direction.x; });
  const F4 v1 = gather([](const DiffuseLane& l) { return l.u_direction.y; });
  const V3 local = cosine_hemisphere_x4(v0, v1);
  const V3 next_direction = to_world_x4(sided_shading, local);
  const F4 bsdf_pdf = local.z * splat(kInvPi);
  const I4 scattered = ~(simd4::dot(next_direction, sided_geometric) <= kZero) &
                       ~(bsdf_pdf <= kZero) & ~is_black_x4(albedo);
  const V3 weighted = throughput * albedo;
  const I4 roulette = gather_mask([](const DiffuseLane& l) { return l.roulette; });
  const F4 u_roulette = gather([](const DiffuseLane& l) { return l.u_roulette; });
  const F4 eta_scale = gather([](const DiffuseLane& l) { return l.eta_scale; });
  const F4 q = simd4::min(kOne, simd4::max_component(weighted) * eta_scale);
  const I4 survives = ~roulette | (u_roulette < q);
  const V3 next_throughput = simd4::select(roulette, weighted / q, weighted);
  const V3 next_origin = offset_ray_origin_x4(position, position_error, geometric, next_direction);

  for (size_t l = 0; l < count; ++l) {
    const DiffuseLane& lane_in = lanes[l];
    PathState& path = batch.paths[lane_in.path];
    if (shadow[l]) {
      Ray& ray = batch.shadow_rays[out.shadows];
      ray.origin = lane(shadow_origin, l);
      ray.direction = lane(shadow_direction, l);
      ray.t_min = 0.0f;
      ray.t_max = shadow_t_max[l];
      path.shadow_contribution = lane(contribution, l);
      batch.shadow_paths[out.shadows++] = lane_in.path;
      ++counters.shadow_rays;
    }
    if (!scattered[l]) {
      ++counters.ended_absorbed;
      batch.ended.push_back(lane_in.path);
      continue;
    }
    path.throughput = lane(next_throughput, l);
    path.previous_specular = false;
    path.previous_bsdf_pdf = bsdf_pdf[l];
    path.previous_position = lane_in.hit->position;
    if (!survives[l]) {
      ++counters.ended_roulette;
      batch.ended.push_back(lane_in.path);
      continue;
    }
    Ray& next = batch.rays[out.still_active];
    next.origin = lane(next_origin, l);
    next.direction = lane(next_direction, l);
    next.t_min = 0.0f;
    next.t_max = kInfinity;
    ++path.bounces;
    batch.active[out.still_active++] = lane_in.path;
  }
}

}  // namespace gibench
