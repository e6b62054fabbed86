// The path tracer's most common vertex, four at a time: a diffuse surface whose light sample
// falls on an emitting triangle or on a sphere seen from outside. `sample_light` and
// `scatter` (path_tracer.cpp) for this case, on four lanes of SSE registers: the light
// sample, ray offsets, Lambertian sides and sampling, frame and MIS factor are the very
// template bodies the scalar code runs (light_sample_geometry.h, ray_spawn.h, lambertian.h,
// sampling.h, frame.h, instantiated here for simd4's F4 and V3 instead of float and vec3;
// lane_math.h), so each lane gives the scalar code's bits. What is left here is the glue of
// sample_light and scatter (the estimate's product, Russian roulette), each branch that
// skips or ends a step a lane mask with the scalar condition's NaN behaviour. The test
// PathTracer.TileWavefrontEqualsTracingEachPathAlone compares every pixel with `radiance`,
// which runs only the scalar code.
//
// Why: the scalar steps are chains of square roots and divisions, each waiting on the last,
// one path after another (docs/performance.md's profile); four independent paths per
// instruction fill those waits.
#include "algorithms/path/path_tracer.h"
#include "common/lambertian.h"
#include "common/light_sample_geometry.h"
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

I4 is_black_x4(const V3& c) {
  return (c.x == kZero) & (c.y == kZero) & (c.z == kZero);
}

vec3 lane_of(const V3& v, size_t l) {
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

  const SidedNormals<V3> sided = normals_towards(wo, geometric, shading);
  const V3 f = albedo * splat(kInvPi);  // bsdf_evaluate's Lambertian ρ/π

  // ---- sample_light: LightSampler::sample's triangle or sphere-cone branch.
  const V3 light_radiance = gather3([](const DiffuseLane& l) { return l.light->radiance; });
  const F4 light_probability = gather([](const DiffuseLane& l) { return l.light_probability; });
  const I4 two_sided = gather_mask([](const DiffuseLane& l) { return l.light->two_sided; });
  const F4 u0 = gather([](const DiffuseLane& l) { return l.u_light.x; });
  const F4 u1 = gather([](const DiffuseLane& l) { return l.u_light.y; });
  // Each lane's light is a triangle or a sphere; a scene lit by one kind runs one branch,
  // lanes of both kinds run both and take each lane's own.
  const I4 is_triangle =
      gather_mask([](const DiffuseLane& l) { return l.light->kind == Emitter::Kind::Triangle; });
  const bool any_triangle =
      (is_triangle[0] | is_triangle[1] | is_triangle[2] | is_triangle[3]) != 0;
  const bool any_sphere = (is_triangle[0] & is_triangle[1] & is_triangle[2] & is_triangle[3]) == 0;
  LightPoint<F4> at;
  DirectionSample<F4> light;
  if (any_triangle) {
    const V3 p0 = gather3([](const DiffuseLane& l) { return l.light->p0; });
    const V3 p1 = gather3([](const DiffuseLane& l) { return l.light->p1; });
    const V3 p2 = gather3([](const DiffuseLane& l) { return l.light->p2; });
    const V3 light_normal = gather3([](const DiffuseLane& l) { return l.light->normal; });
    const F4 light_area = gather([](const DiffuseLane& l) { return l.light->area; });
    at = triangle_point(u0, u1, p0, p1, p2, light_normal);
    light = area_sample_direction(position, at, two_sided, light_area, light_probability);
  }
  if (any_sphere) {
    const V3 center = gather3([](const DiffuseLane& l) { return l.light->center; });
    const F4 radius = gather([](const DiffuseLane& l) { return l.light->radius; });
    const ConeSample<F4> cone =
        sphere_cone_sample(u0, u1, position, center, radius, two_sided, light_probability);
    if (any_triangle) {
      at = {simd4::select(is_triangle, at.point, cone.at.point),
            simd4::select(is_triangle, at.error, cone.at.error),
            simd4::select(is_triangle, at.normal, cone.at.normal)};
      light = {simd4::select(is_triangle, light.wi, cone.direction.wi),
               simd4::select(is_triangle, light.pdf, cone.direction.pdf),
               simd4::select(is_triangle, light.valid, cone.direction.valid)};
    } else {
      at = cone.at;
      light = cone.direction;
    }
  }
  const V3 wi = light.wi;
  const F4 light_pdf = light.pdf;
  I4 shadow = light.valid;
  // bsdf_evaluate: zero unless wi is above both sided normals, and for a black albedo.
  shadow &= lambertian_reflects(sided, wi) & ~is_black_x4(f);
  // spawn_ray_to(hit, point, normal, error) and ray_between: each end offset towards the other.
  const V3 shadow_origin =
      offset_ray_origin(position, position_error, geometric, at.point - position);
  const V3 pulled = offset_ray_origin(at.point, at.error, at.normal, position - at.point);
  const Segment<V3> segment = segment_between(shadow_origin, pulled);
  // The power-heuristic-weighted estimate, as in sample_light.
  const F4 cos_theta = simd4::abs(simd4::dot(wi, shading));
  const F4 pdf_bsdf = sampling::cosine_hemisphere_pdf(simd4::dot(wi, sided.shading));
  const F4 scale = sampling::light_sample_mis_factor(cos_theta, light_pdf, pdf_bsdf);
  const V3 contribution = throughput * f * light_radiance * scale;

  // ---- scatter: bsdf_sample's diffuse branch, then Russian roulette.
  const F4 v0 = gather([](const DiffuseLane& l) { return l.u_direction.x; });
  const F4 v1 = gather([](const DiffuseLane& l) { return l.u_direction.y; });
  const DirectionSample<F4> bounce = lambertian_sample(v0, v1, sided);
  const V3 next_direction = bounce.wi;
  const F4 bsdf_pdf = bounce.pdf;
  const I4 scattered = bounce.valid & ~is_black_x4(albedo);
  const V3 weighted = throughput * albedo;
  const I4 roulette = gather_mask([](const DiffuseLane& l) { return l.roulette; });
  const F4 u_roulette = gather([](const DiffuseLane& l) { return l.u_roulette; });
  const F4 eta_scale = gather([](const DiffuseLane& l) { return l.eta_scale; });
  const F4 q = simd4::min(kOne, simd4::max_component(weighted) * eta_scale);
  const I4 survives = ~roulette | (u_roulette < q);
  const V3 next_throughput = simd4::select(roulette, weighted / q, weighted);
  const V3 next_origin = offset_ray_origin(position, position_error, geometric, next_direction);

  for (size_t l = 0; l < count; ++l) {
    const DiffuseLane& lane_in = lanes[l];
    PathState& path = batch.paths[lane_in.path];
    if (shadow[l]) {
      Ray& ray = batch.shadow_rays[out.shadows];
      ray.origin = lane_of(shadow_origin, l);
      ray.direction = lane_of(segment.direction, l);
      ray.t_min = 0.0f;
      ray.t_max = segment.t_max[l];
      path.shadow_contribution = lane_of(contribution, l);
      batch.shadow_paths[out.shadows++] = lane_in.path;
      ++counters.shadow_rays;
    }
    if (!scattered[l]) {
      ++counters.ended_absorbed;
      batch.ended.push_back(lane_in.path);
      continue;
    }
    path.throughput = lane_of(next_throughput, l);
    path.previous_specular = false;
    path.previous_bsdf_pdf = bsdf_pdf[l];
    path.previous_position = lane_in.hit->position;
    if (!survives[l]) {
      ++counters.ended_roulette;
      batch.ended.push_back(lane_in.path);
      continue;
    }
    Ray& next = batch.rays[out.still_active];
    next.origin = lane_of(next_origin, l);
    next.direction = lane_of(next_direction, l);
    next.t_min = 0.0f;
    next.t_max = kInfinity;
    ++path.bounces;
    batch.active[out.still_active++] = lane_in.path;
  }
}

}  // namespace gibench
