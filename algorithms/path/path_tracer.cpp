#include "algorithms/path/path_tracer.h"

#include <stdexcept>
#include <string>

#include "common/bsdf.h"
#include "common/sampling.h"
#include "common/tile_loop.h"

namespace gibench {

AlgorithmInfo PathTracer::info() {
  AlgorithmInfo info;
  info.name = "path";
  info.description =
      "Unidirectional path tracing with next-event estimation and MIS (power heuristic); "
      "unbiased, the default reference.";
  info.supported = {
      Feature::DiffuseMaterial,  Feature::MirrorMaterial,  Feature::DielectricMaterial,
      Feature::GlossyMaterial,   Feature::AreaLight,       Feature::PointLight,
      Feature::DirectionalLight, Feature::BackgroundLight, Feature::TriangleMesh,
      Feature::AnalyticSphere,   Feature::AnalyticTorus,   Feature::Instancing,
      Feature::ShadingNormals};
  info.settings = {
      max_bounces_setting("path", "Russian roulette alone ends paths"),
      SettingSpec::boolean("russian_roulette", true,
                           "end paths with survival probability q = min(1, max throughput "
                           "channel, radiance's 1/eta² at refractions left out), surviving "
                           "paths weighted 1/q (unbiased)"),
      SettingSpec::integer("rr_start_bounce", 3, 1, 1000000,
                           "first bounce at which Russian roulette may end a path"),
  };
  info.pass_unit = "sample per pixel";
  info.pass_is_sample_per_pixel = true;
  return info;
}

PathTracer::PathTracer() : lane_width_(cpu_runs_eight_lanes() ? 8 : 4) {}

bool PathTracer::cpu_runs_eight_lanes() {
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

void PathTracer::set_lane_width(size_t width) {
  if (width != 4 && width != 8)
    throw std::invalid_argument("path tracer lanes: 4 or 8, not " + std::to_string(width));
  if (width == 8 && !cpu_runs_eight_lanes())
    throw std::invalid_argument("path tracer lanes: 8 needs a CPU with AVX2");
  lane_width_ = width;
}

void PathTracer::PathCounters::add(const PathCounters& o) {
  camera_rays += o.camera_rays;
  extension_rays += o.extension_rays;
  shadow_rays += o.shadow_rays;
  ended_escaped += o.ended_escaped;
  ended_max_bounces += o.ended_max_bounces;
  ended_roulette += o.ended_roulette;
  ended_absorbed += o.ended_absorbed;
}

void PathTracer::prepare(const SceneView& view, const Settings& settings, uint64_t seed) {
  view_ = &view;
  camera_.emplace(view.scene().camera);
  lights_ = std::make_unique<LightSampler>(view);
  seed_ = seed;
  max_bounces_ = settings.integer("max_bounces");
  russian_roulette_ = settings.boolean("russian_roulette");
  rr_start_bounce_ = settings.integer("rr_start_bounce");
  passes_done_ = 0;
  totals_ = {};
}

bool PathTracer::trace(const PathState& path, const Ray& ray, SurfaceHit& hit,
                       PathCounters& counters) const {
  const bool camera_ray = path.bounces == 0;
  if (camera_ray) {
    ++counters.camera_rays;
  } else {
    ++counters.extension_rays;
  }
  return view_->intersect(ray, hit, camera_ray);
}

bool PathTracer::add_emission(PathState& path, const vec3& wo, const SurfaceHit* hit,
                              PathCounters& counters) const {
  const SceneView& view = *view_;
  if (!hit) {
    path.radiance += path.throughput * view.scene().background;
    ++counters.ended_escaped;
    return false;
  }
  // Emission reached by the BSDF sample (or seen directly), MIS-weighted against the light
  // sample that could have produced the same path.
  if (hit->emitter >= 0) {
    const Color emitted = hit->emitted_radiance(wo, view.emitters());
    if (!is_black(emitted)) {
      float weight = 1.0f;
      if (!path.previous_specular) {
        const float light_pdf = lights_->pdf(path.previous_position, hit->emitter, hit->position,
                                             hit->geometric_normal);
        weight = sampling::power_heuristic(path.previous_bsdf_pdf, light_pdf);
      }
      path.radiance += path.throughput * emitted * weight;
    }
  }
  if (max_bounces_ >= 0 && path.bounces >= max_bounces_) {
    ++counters.ended_max_bounces;
    return false;
  }
  return true;
}

bool PathTracer::sample_light(PathState& path, const vec3& wo, const SurfaceHit& hit,
                              Ray& shadow_ray, PathCounters& counters) const {
  // Next-event estimation at non-specular vertices; the shadow ray is answered before the
  // path's next vertex adds anything. Not common/direct_light.h: the light sample is
  // MIS-weighted against the BSDF sample, and its shadow ray goes into the batch's stream.
  if (is_specular(*hit.material) || lights_->empty()) return false;
  Sampler& sampler = path.sampler;
  const float u_select = sampler.next_1d();
  const vec2 u_light = sampler.next_2d();
  LightSample light;
  if (!lights_->sample(hit.position, u_select, u_light, light)) return false;
  const Color f = bsdf_evaluate(hit, wo, light.wi);
  if (is_black(f)) return false;
  const SceneView& view = *view_;
  if (light.at_infinity) {
    view.spawn_ray(hit, light.wi, shadow_ray);
  } else if (light.is_delta) {
    view.spawn_ray_to(hit, light.point, shadow_ray);
  } else {
    view.spawn_ray_to(hit, light.point, light.normal, light.point_error, shadow_ray);
  }
  ++counters.shadow_rays;
  const float cos_theta = std::fabs(glm::dot(light.wi, hit.shading_normal));
  // The estimate f L cosθ w / p_light, the power heuristic's w folded in (sampling.h).
  const float scale = light.is_delta ? cos_theta / light.pdf
                                     : sampling::light_sample_mis_factor(
                                           cos_theta, light.pdf, bsdf_pdf(hit, wo, light.wi));
  path.shadow_contribution = path.throughput * f * light.radiance * scale;
  return true;
}

bool PathTracer::scatter(PathState& path, const vec3& wo, const SurfaceHit& hit, Ray& next_ray,
                         PathCounters& counters) const {
  Sampler& sampler = path.sampler;
  const float u_lobe = sampler.next_1d();
  const vec2 u_direction = sampler.next_2d();
  BsdfSample scattered;
  if (!bsdf_sample(hit, wo, u_lobe, u_direction, scattered)) {
    ++counters.ended_absorbed;
    return false;
  }
  Color& throughput = path.throughput;
  throughput *= scattered.weight;
  path.previous_specular = scattered.specular;
  path.previous_bsdf_pdf = scattered.pdf;
  path.previous_position = hit.position;
  path.eta_scale *= scattered.eta * scattered.eta;

  // Russian roulette (Arvo & Kirk 1990): continue with probability q and divide by q, so
  // the expected contribution is unchanged. q follows the throughput, which stays near 1
  // after the division, so survival tracks the surfaces' albedo; radiance's 1/eta² at
  // refractions is left out (eta_scale), since it says nothing about what the path carries.
  if (russian_roulette_ && path.bounces + 1 >= rr_start_bounce_) {
    const float q = std::min(1.0f, max_component(throughput) * path.eta_scale);
    if (!(sampler.next_1d() < q)) {
      ++counters.ended_roulette;
      return false;
    }
    throughput /= q;
  }
  view_->spawn_ray(hit, scattered.wi, next_ray);
  ++path.bounces;
  return true;
}

Color PathTracer::radiance(Ray ray, Sampler& sampler, PathCounters& counters) const {
  PathState path(sampler);
  SurfaceHit hit;
  Ray shadow_ray;
  for (;;) {
    const bool found = trace(path, ray, hit, counters);
    const vec3 wo = -ray.direction;
    if (!add_emission(path, wo, found ? &hit : nullptr, counters)) break;
    const bool shadow_pending = sample_light(path, wo, hit, shadow_ray, counters);
    // scatter changes the throughput, but the light sample's contribution already holds this
    // vertex's; it adds nothing to the radiance, so the sum's order is unchanged.
    const bool going_on = scatter(path, wo, hit, ray, counters);
    if (shadow_pending && !view_->occluded(shadow_ray)) path.radiance += path.shadow_contribution;
    if (!going_on) break;
  }
  sampler = path.sampler;
  return path.radiance;
}

bool PathTracer::take_diffuse_lane(PathState& path, const SurfaceHit& hit, const vec3& wo,
                                   DiffuseLane& lane) const {
  if (hit.material->kind != MaterialKind::Diffuse || lights_->empty()) return false;
  // The draws of sample_light (u_select, u_light) and scatter (u_lobe, u_direction, then the
  // roulette's), on a copy until the light is known to be one the lanes sample.
  Sampler sampler = path.sampler;
  const size_t light = lights_->pick(sampler.next_1d());
  lane.light = lights_->lane_emitter(light, hit.position);
  if (!lane.light) return false;
  lane.light_probability = lights_->selection_probability(light);
  lane.u_light = sampler.next_2d();
  sampler.next_1d();  // u_lobe: a diffuse surface has one lobe
  lane.u_direction = sampler.next_2d();
  // scatter draws this only when the BSDF sample succeeds; when it fails the path ends, and
  // its sampler with it.
  lane.roulette = russian_roulette_ && path.bounces + 1 >= rr_start_bounce_;
  if (lane.roulette) lane.u_roulette = sampler.next_1d();
  lane.eta_scale = path.eta_scale;
  path.sampler = sampler;
  lane.hit = &hit;
  lane.wo = wo;
  return true;
}

void PathTracer::trace_batch(PathBatch& batch, Film& film, PathCounters& counters) const {
  const SceneView& view = *view_;
  std::vector<uint32_t>& active = batch.active;
  const size_t count = batch.paths.size();
  active.resize(count);
  for (uint32_t i = 0; i < count; ++i) active[i] = i;
  // Sized once: a step never has more rays than the batch has paths.
  batch.hits.resize(count);
  batch.found.resize(count);
  batch.shadow_rays.resize(count);
  batch.shadow_paths.resize(count);
  batch.blocked.resize(count);
  batch.ended.clear();
  bool camera_rays = true;
  size_t n = count;
  while (n > 0) {
    // Intersect: one stream call for every path in flight. The first call holds the tile's
    // camera rays, which travel together, and is marked coherent so Embree traces them as
    // packets.
    if (camera_rays) {
      counters.camera_rays += n;
    } else {
      counters.extension_rays += n;
    }
    view.intersect_stream(batch.rays.data(), n, camera_rays, batch.ray_scratch, batch.hits.data(),
                          batch.found.data());
    camera_rays = false;

    // Shade: emission, the light sample (its contribution computed now, with the throughput
    // of this vertex, and added once its shadow ray is answered) and the BSDF sample. A path
    // that goes on writes its next ray into slot `still_active` ≤ k, which this step has
    // already read.
    // Diffuse vertices lit by emitting triangles or spheres wait in lanes and are shaded
    // lane_width_ at a time (shade_diffuse); their next rays also go to slots ≤ k, as each
    // keeps its wo.
    StepOutput out;
    for (size_t k = 0; k < n; ++k) {
      const uint32_t i = active[k];
      PathState& path = batch.paths[i];
      const SurfaceHit* hit = batch.found[k] ? &batch.hits[k] : nullptr;
      const vec3 wo = -batch.rays[k].direction;
      bool going_on = add_emission(path, wo, hit, counters);
      if (going_on) {
        // The lane's slot does not depend on the light, so its stores need not wait for the
        // light's kind to load.
        DiffuseLane& lane = batch.lanes[batch.waiting];
        if (take_diffuse_lane(path, *hit, wo, lane)) {
          lane.path = i;
          if (++batch.waiting == lane_width_) shade_diffuse(batch, out, counters);
          continue;
        }
        if (sample_light(path, wo, *hit, batch.shadow_rays[out.shadows], counters))
          batch.shadow_paths[out.shadows++] = i;
        going_on = scatter(path, wo, *hit, batch.rays[out.still_active], counters);
      }
      if (going_on) {
        active[out.still_active++] = i;
      } else {
        batch.ended.push_back(i);
      }
    }
    if (batch.waiting > 0) shade_diffuse(batch, out, counters);
    const size_t shadows = out.shadows;

    // Shadow test: one stream call for every light sample of this step.
    view.occluded_stream(batch.shadow_rays.data(), shadows, batch.shadow_scratch,
                         batch.blocked.data());
    for (size_t j = 0; j < shadows; ++j) {
      PathState& path = batch.paths[batch.shadow_paths[j]];
      if (!batch.blocked[j]) path.radiance += path.shadow_contribution;
    }

    // Paths that ended go to the film, the rest stay in flight.
    for (const uint32_t i : batch.ended)
      film.add_sample(batch.pixels[i].first, batch.pixels[i].second, batch.paths[i].radiance);
    batch.ended.clear();
    n = out.still_active;
  }
}

void PathTracer::advance(Film& film, int passes) {
  const Camera& camera = *camera_;
  const uint64_t first = passes_done_;
  const uint64_t width = static_cast<uint64_t>(film.width());
  // Each worker thread's batch is reused for its tiles: its buffers are sized by the first
  // tile, so no later tile allocates.
  totals_.add(for_each_tile_counted<PathCounters, PathBatch>(
      film.width(), film.height(),
      [&](const Tile& tile, PathCounters& tile_counters, PathBatch& batch) {
        // Sample indices in order, so every pixel receives its samples in the same order as
        // when each pixel's samples were traced one after another.
        for (uint64_t s = first; s < first + static_cast<uint64_t>(passes); ++s) {
          batch.paths.clear();
          batch.pixels.clear();
          batch.rays.clear();
          for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x = tile.x0; x < tile.x1; ++x) {
              const uint64_t pixel = static_cast<uint64_t>(y) * width + static_cast<uint64_t>(x);
              // camera_sample in place: the sampler and the ray built where the batch keeps
              // them, not copied there (a copy's loads wait for its narrower stores).
              PathState& path = batch.paths.emplace_back(seed_, pixel, s);
              start_camera_sample(camera, x, y, path.sampler, batch.rays.emplace_back());
              batch.pixels.emplace_back(x, y);
            }
          }
          trace_batch(batch, film, tile_counters);
        }
      }));
  passes_done_ += static_cast<uint64_t>(passes);
}

nlohmann::json PathTracer::stats() const {
  const PathCounters& c = totals_;
  return {
      {"samples_per_pixel", passes_done_},
      {"rays_cast", c.camera_rays + c.extension_rays + c.shadow_rays},
      {"camera_rays", c.camera_rays},
      {"extension_rays", c.extension_rays},
      {"shadow_rays", c.shadow_rays},
      {"paths_ended",
       {{"escaped", c.ended_escaped},
        {"max_bounces", c.ended_max_bounces},
        {"russian_roulette", c.ended_roulette},
        {"absorbed", c.ended_absorbed}}},
      {"lights", lights_ ? lights_->count() : 0},
  };
}

}  // namespace gibench
