// The path tracer's most common vertex, four or eight at a time: a diffuse surface whose
// light sample falls on an emitting triangle or on a sphere seen from outside. `sample_light`
// and `scatter` (path_tracer.cpp) for this case, on W lanes of SIMD registers: the light
// sample, ray offsets, Lambertian sides and sampling, frame and MIS factor are the very
// template bodies the scalar code runs (light_sample_geometry.h, ray_spawn.h, lambertian.h,
// sampling.h, frame.h, instantiated here for simd.h's lanes instead of float and vec3;
// lane_math.h), so each lane gives the scalar code's bits. What is left here is the glue of
// sample_light and scatter (the estimate's product, Russian roulette), each branch that
// skips or ends a step a lane mask with the scalar condition's NaN behaviour. The test
// PathTracer.TileWavefrontEqualsTracingEachPathAlone compares every pixel with `radiance`,
// which runs only the scalar code.
//
// Why: the scalar steps are chains of square roots and divisions, each waiting on the last,
// one path after another (docs/performance.md's profile); independent paths in the lanes of
// one instruction fill those waits.
//
// One body, `shade_diffuse_lanes<W>`, serves both widths: four lanes in SSE registers (x86-64's
// baseline), and eight in AVX registers, compiled for AVX2 by a target attribute on
// `shade_diffuse_x8` alone, which inlines the whole body into itself (`flatten`). Every
// out-of-line function it calls keeps the baseline target, so no AVX instruction reaches a
// CPU without it: the path tracer calls `shade_diffuse_x8` only where the CPU has AVX2.
// Neither target enables FMA, so no product and sum are fused and the bits stay the scalar
// code's.
#include "algorithms/path/path_tracer.h"
#include "common/lambertian.h"
#include "common/light_sample_geometry.h"
#include "common/ray_spawn.h"
#include "common/sampling.h"
#include "common/simd.h"

namespace gibench {

namespace {

template <class F>
lane::MaskOf<F> is_black_lanes(const simd::Lanes3<F>& c) {
  const F zero = lane::splat<F>(0.0f);
  return (c.x == zero) & (c.y == zero) & (c.z == zero);
}

template <class F>
vec3 lane_of(const simd::Lanes3<F>& v, size_t l) {
  return vec3(v.x[l], v.y[l], v.z[l]);
}

}  // namespace

template <size_t W>
void PathTracer::shade_diffuse_lanes(PathBatch& batch, StepOutput& out,
                                     PathCounters& counters) const {
  using F = typename simd::Lanes<W>::Float;
  using I = typename simd::Lanes<W>::Mask;
  using V = simd::Lanes3<F>;
  using lane::splat;
  std::array<DiffuseLane, kMaxLanes>& lanes = batch.lanes;
  const size_t count = batch.waiting;
  batch.waiting = 0;
  // Idle lanes repeat lane 0; what they compute is dropped.
  for (size_t l = count; l < W; ++l) lanes[l] = lanes[0];
  const auto gather = [&](auto get) {
    F v;
    for (size_t l = 0; l < W; ++l) v[l] = get(lanes[l]);
    return v;
  };
  const auto gather3 = [&](auto get) {
    return V{gather([&](const DiffuseLane& l) { return get(l).x; }),
             gather([&](const DiffuseLane& l) { return get(l).y; }),
             gather([&](const DiffuseLane& l) { return get(l).z; })};
  };
  const auto gather_mask = [&](auto get) {
    I m;
    for (size_t l = 0; l < W; ++l) m[l] = get(lanes[l]) ? -1 : 0;
    return m;
  };
  const V position = gather3([](const DiffuseLane& l) { return l.hit->position; });
  const V position_error = gather3([](const DiffuseLane& l) { return l.hit->position_error; });
  const V geometric = gather3([](const DiffuseLane& l) { return l.hit->geometric_normal; });
  const V shading = gather3([](const DiffuseLane& l) { return l.hit->shading_normal; });
  const V albedo = gather3([](const DiffuseLane& l) { return l.hit->material->albedo; });
  const V wo = gather3([](const DiffuseLane& l) { return l.wo; });
  const V throughput =
      gather3([&](const DiffuseLane& l) { return batch.paths[l.path].throughput; });

  const SidedNormals<V> sided = normals_towards(wo, geometric, shading);
  const V f = albedo * splat<F>(kInvPi);  // bsdf_evaluate's Lambertian ρ/π

  // ---- sample_light: LightSampler::sample's triangle or sphere-cone branch.
  const V light_radiance = gather3([](const DiffuseLane& l) { return l.light->radiance; });
  const F light_probability = gather([](const DiffuseLane& l) { return l.light_probability; });
  const I two_sided = gather_mask([](const DiffuseLane& l) { return l.light->two_sided; });
  const F u0 = gather([](const DiffuseLane& l) { return l.u_light.x; });
  const F u1 = gather([](const DiffuseLane& l) { return l.u_light.y; });
  // Each lane's light is a triangle or a sphere; a scene lit by one kind runs one branch,
  // lanes of both kinds run both and take each lane's own.
  const I is_triangle =
      gather_mask([](const DiffuseLane& l) { return l.light->kind == Emitter::Kind::Triangle; });
  int any_triangle_bits = 0, all_triangle_bits = -1;
  for (size_t l = 0; l < W; ++l) {
    any_triangle_bits |= is_triangle[l];
    all_triangle_bits &= is_triangle[l];
  }
  const bool any_triangle = any_triangle_bits != 0;
  const bool any_sphere = all_triangle_bits == 0;
  // One of the branches below writes both (every lane is a triangle or a sphere).
  LightPoint<F> at{};
  DirectionSample<F> light{};
  if (any_triangle) {
    const V p0 = gather3([](const DiffuseLane& l) { return l.light->p0; });
    const V p1 = gather3([](const DiffuseLane& l) { return l.light->p1; });
    const V p2 = gather3([](const DiffuseLane& l) { return l.light->p2; });
    const V light_normal = gather3([](const DiffuseLane& l) { return l.light->normal; });
    const F light_area = gather([](const DiffuseLane& l) { return l.light->area; });
    at = triangle_point(u0, u1, p0, p1, p2, light_normal);
    light = area_sample_direction(position, at, two_sided, light_area, light_probability);
  }
  if (any_sphere) {
    const V center = gather3([](const DiffuseLane& l) { return l.light->center; });
    const F radius = gather([](const DiffuseLane& l) { return l.light->radius; });
    const ConeSample<F> cone =
        sphere_cone_sample(u0, u1, position, center, radius, two_sided, light_probability);
    if (any_triangle) {
      at = {simd::select(is_triangle, at.point, cone.at.point),
            simd::select(is_triangle, at.error, cone.at.error),
            simd::select(is_triangle, at.normal, cone.at.normal)};
      light = {simd::select(is_triangle, light.wi, cone.direction.wi),
               simd::select(is_triangle, light.pdf, cone.direction.pdf),
               simd::select(is_triangle, light.valid, cone.direction.valid)};
    } else {
      at = cone.at;
      light = cone.direction;
    }
  }
  const V wi = light.wi;
  const F light_pdf = light.pdf;
  I shadow = light.valid;
  // bsdf_evaluate: zero unless wi is above both sided normals, and for a black albedo.
  shadow &= lambertian_reflects(sided, wi) & ~is_black_lanes(f);
  // spawn_ray_to(hit, point, normal, error) and ray_between: each end offset towards the other.
  const V shadow_origin =
      offset_ray_origin(position, position_error, geometric, at.point - position);
  const V pulled = offset_ray_origin(at.point, at.error, at.normal, position - at.point);
  const Segment<V> segment = segment_between(shadow_origin, pulled);
  // The power-heuristic-weighted estimate, as in sample_light.
  const F cos_theta = simd::abs(simd::dot(wi, shading));
  const F pdf_bsdf = sampling::cosine_hemisphere_pdf(simd::dot(wi, sided.shading));
  const F scale = sampling::light_sample_mis_factor(cos_theta, light_pdf, pdf_bsdf);
  const V contribution = throughput * f * light_radiance * scale;

  // ---- scatter: bsdf_sample's diffuse branch, then Russian roulette.
  const F v0 = gather([](const DiffuseLane& l) { return l.u_direction.x; });
  const F v1 = gather([](const DiffuseLane& l) { return l.u_direction.y; });
  const DirectionSample<F> bounce = lambertian_sample(v0, v1, sided);
  const V next_direction = bounce.wi;
  const F bsdf_pdf = bounce.pdf;
  const I scattered = bounce.valid & ~is_black_lanes(albedo);
  const V weighted = throughput * albedo;
  const I roulette = gather_mask([](const DiffuseLane& l) { return l.roulette; });
  const F u_roulette = gather([](const DiffuseLane& l) { return l.u_roulette; });
  const F eta_scale = gather([](const DiffuseLane& l) { return l.eta_scale; });
  const F q = simd::min(splat<F>(1.0f), simd::max_component(weighted) * eta_scale);
  const I survives = ~roulette | (u_roulette < q);
  const V next_throughput = simd::select(roulette, weighted / q, weighted);
  const V next_origin = offset_ray_origin(position, position_error, geometric, next_direction);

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

void PathTracer::shade_diffuse_x4(PathBatch& batch, StepOutput& out, PathCounters& counters) const {
  shade_diffuse_lanes<4>(batch, out, counters);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"), flatten))
#endif
void PathTracer::shade_diffuse_x8(PathBatch& batch, StepOutput& out, PathCounters& counters) const {
  shade_diffuse_lanes<8>(batch, out, counters);
}

}  // namespace gibench
