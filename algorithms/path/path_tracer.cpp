#include "algorithms/path/path_tracer.h"

#include <mutex>

#include "common/bsdf.h"
#include "common/tile_renderer.h"

namespace gibench {

namespace {

// Veach's power heuristic with β = 2 for one sample from each of two strategies.
float power_heuristic(float pdf_this, float pdf_other) {
  const float a = pdf_this * pdf_this, b = pdf_other * pdf_other;
  return a + b > 0.0f ? a / (a + b) : 0.0f;
}

}  // namespace

AlgorithmInfo PathTracer::info() {
  AlgorithmInfo info;
  info.name = "path";
  info.description =
      "Unidirectional path tracing with next-event estimation and MIS (power heuristic); "
      "unbiased, the default reference.";
  info.supported = {Feature::DiffuseMaterial, Feature::MirrorMaterial, Feature::DielectricMaterial,
                    Feature::AreaLight,       Feature::PointLight,     Feature::DirectionalLight,
                    Feature::BackgroundLight, Feature::TriangleMesh,   Feature::AnalyticSphere,
                    Feature::AnalyticTorus,   Feature::Instancing,     Feature::ShadingNormals};
  info.settings = {
      SettingSpec::integer("max_bounces", 64, -1, 1000000,
                           "scattering events per path; -1 = unlimited; 0 = emitters only, "
                           "1 = direct light"),
      SettingSpec::boolean("russian_roulette", true,
                           "end paths by unbiased Russian roulette (survival q = min(1, max "
                           "throughput), weight 1/q)"),
      SettingSpec::integer("rr_start_bounce", 3, 1, 1000000,
                           "first bounce at which Russian roulette may end a path"),
  };
  info.pass_unit = "sample per pixel";
  return info;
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

bool PathTracer::trace(const PathState& path, SurfaceHit& hit, PathCounters& counters) const {
  const bool camera_ray = path.bounces == 0;
  if (camera_ray) {
    ++counters.camera_rays;
  } else {
    ++counters.extension_rays;
  }
  return view_->intersect(path.ray, hit, camera_ray);
}

bool PathTracer::add_emission(PathState& path, const SurfaceHit* hit,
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
    const Color emitted = hit->emitted_radiance(-path.ray.direction, view.emitters());
    if (!is_black(emitted)) {
      float weight = 1.0f;
      if (!path.previous_specular) {
        const float light_pdf = lights_->pdf(path.previous_position, hit->emitter, hit->position,
                                             hit->geometric_normal);
        weight = power_heuristic(path.previous_bsdf_pdf, light_pdf);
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

void PathTracer::sample_light(PathState& path, const SurfaceHit& hit,
                              PathCounters& counters) const {
  // Next-event estimation at non-specular vertices; the shadow ray is answered by
  // resolve_shadow, before the path's next vertex adds anything.
  if (is_specular(*hit.material) || lights_->empty()) return;
  Sampler& sampler = path.sampler;
  const float u_select = sampler.next_1d();
  const vec2 u_light = sampler.next_2d();
  LightSample light;
  if (!lights_->sample(hit.position, u_select, u_light, light)) return;
  const vec3 wo = -path.ray.direction;
  const Color f = bsdf_evaluate(hit, wo, light.wi);
  if (is_black(f)) return;
  const SceneView& view = *view_;
  path.shadow_ray = light.at_infinity ? view.spawn_ray(hit, light.wi)
                    : light.is_delta
                        ? view.spawn_ray_to(hit, light.point)
                        : view.spawn_ray_to(hit, light.point, light.normal, light.point_error);
  ++counters.shadow_rays;
  const float cos_theta = std::fabs(glm::dot(light.wi, hit.shading_normal));
  const float weight =
      light.is_delta ? 1.0f : power_heuristic(light.pdf, bsdf_pdf(hit, wo, light.wi));
  path.shadow_contribution =
      path.throughput * f * light.radiance * (cos_theta * weight / light.pdf);
  path.shadow_pending = true;
}

void PathTracer::resolve_shadow(PathState& path) const {
  if (!path.shadow_pending) return;
  path.shadow_pending = false;
  if (!view_->occluded(path.shadow_ray)) path.radiance += path.shadow_contribution;
}

bool PathTracer::scatter(PathState& path, const SurfaceHit& hit, PathCounters& counters) const {
  Sampler& sampler = path.sampler;
  const float u_lobe = sampler.next_1d();
  const vec2 u_direction = sampler.next_2d();
  BsdfSample scattered;
  if (!bsdf_sample(hit, -path.ray.direction, u_lobe, u_direction, scattered)) {
    ++counters.ended_absorbed;
    return false;
  }
  Color& throughput = path.throughput;
  throughput *= scattered.weight;
  path.previous_specular = scattered.specular;
  path.previous_bsdf_pdf = scattered.pdf;
  path.previous_position = hit.position;

  // Russian roulette (Arvo & Kirk 1990): continue with probability q and divide by q, so
  // the expected contribution is unchanged. q follows the throughput, which stays near 1
  // after the division, so survival tracks the surfaces' albedo.
  if (russian_roulette_ && path.bounces + 1 >= rr_start_bounce_) {
    const float q = std::min(1.0f, max_component(throughput));
    if (!(sampler.next_1d() < q)) {
      ++counters.ended_roulette;
      return false;
    }
    throughput /= q;
  }
  path.ray = view_->spawn_ray(hit, scattered.wi);
  ++path.bounces;
  return true;
}

Color PathTracer::radiance(Ray ray, Sampler& sampler, PathCounters& counters) const {
  PathState path(sampler, ray);
  SurfaceHit hit;
  for (;;) {
    const bool found = trace(path, hit, counters);
    if (!add_emission(path, found ? &hit : nullptr, counters)) break;
    sample_light(path, hit, counters);
    // scatter changes the throughput, but the light sample's contribution already holds this
    // vertex's; it adds nothing to the radiance, so the sum's order is unchanged.
    const bool going_on = scatter(path, hit, counters);
    resolve_shadow(path);
    if (!going_on) break;
  }
  sampler = path.sampler;
  return path.radiance;
}

void PathTracer::trace_batch(PathBatch& batch, Film& film, PathCounters& counters) const {
  const SceneView& view = *view_;
  std::vector<uint32_t>& active = batch.active;
  active.resize(batch.paths.size());
  for (uint32_t i = 0; i < active.size(); ++i) active[i] = i;
  bool camera_rays = true;
  while (!active.empty()) {
    // Intersect: one stream call for every path in flight. The first call holds the tile's
    // camera rays, which travel together, and is marked coherent so Embree traces them as
    // packets.
    const size_t n = active.size();
    batch.rays.resize(n);
    batch.hits.resize(n);
    batch.going_on.resize(n);
    for (size_t k = 0; k < n; ++k) batch.rays[k] = batch.paths[active[k]].ray;
    if (camera_rays) {
      counters.camera_rays += n;
    } else {
      counters.extension_rays += n;
    }
    view.intersect_stream(batch.rays.data(), n, camera_rays, batch.ray_scratch, batch.hits.data(),
                          batch.going_on.data());
    camera_rays = false;

    // Shade: emission, the light sample (its contribution computed now, with the throughput
    // of this vertex, and added once its shadow ray is answered) and the BSDF sample.
    batch.shadow_rays.clear();
    batch.shadow_paths.clear();
    for (size_t k = 0; k < n; ++k) {
      const uint32_t i = active[k];
      PathState& path = batch.paths[i];
      const SurfaceHit* hit = batch.going_on[k] ? &batch.hits[k] : nullptr;
      bool going_on = add_emission(path, hit, counters);
      if (going_on) {
        sample_light(path, *hit, counters);
        going_on = scatter(path, *hit, counters);
      }
      batch.going_on[k] = going_on;
      if (path.shadow_pending) {
        path.shadow_pending = false;
        batch.shadow_rays.push_back(path.shadow_ray);
        batch.shadow_paths.push_back(i);
      }
    }

    // Shadow test: one stream call for every light sample of this step.
    const size_t m = batch.shadow_rays.size();
    batch.blocked.resize(m);
    view.occluded_stream(batch.shadow_rays.data(), m, batch.shadow_scratch, batch.blocked.data());
    for (size_t j = 0; j < m; ++j) {
      PathState& path = batch.paths[batch.shadow_paths[j]];
      if (!batch.blocked[j]) path.radiance += path.shadow_contribution;
    }

    // Paths that ended go to the film, the rest stay in flight.
    size_t still_active = 0;
    for (size_t k = 0; k < n; ++k) {
      const uint32_t i = active[k];
      if (batch.going_on[k]) {
        active[still_active++] = i;
      } else {
        film.add_sample(batch.pixels[i].first, batch.pixels[i].second, batch.paths[i].radiance);
      }
    }
    active.resize(still_active);
  }
}

void PathTracer::advance(Film& film, int passes) {
  const Camera& camera = *camera_;
  const uint64_t first = passes_done_;
  const uint64_t width = static_cast<uint64_t>(film.width());
  std::mutex totals_mutex;
  for_each_tile(film.width(), film.height(), [&](const Tile& tile) {
    PathCounters counters;
    PathBatch batch;
    // Sample indices in order, so every pixel receives its samples in the same order as
    // when each pixel's samples were traced one after another.
    for (uint64_t s = first; s < first + static_cast<uint64_t>(passes); ++s) {
      batch.paths.clear();
      batch.pixels.clear();
      for (int y = tile.y0; y < tile.y1; ++y) {
        for (int x = tile.x0; x < tile.x1; ++x) {
          const uint64_t pixel = static_cast<uint64_t>(y) * width + static_cast<uint64_t>(x);
          Sampler sampler(seed_, pixel, s);
          const vec2 jitter = sampler.next_2d();
          const Ray ray = camera.generate_ray(static_cast<float>(x) + jitter.x,
                                              static_cast<float>(y) + jitter.y);
          batch.paths.emplace_back(sampler, ray);
          batch.pixels.emplace_back(x, y);
        }
      }
      trace_batch(batch, film, counters);
    }
    std::lock_guard lock(totals_mutex);
    totals_.add(counters);
  });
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
