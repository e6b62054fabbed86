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

Color PathTracer::radiance(Ray ray, Sampler& sampler, PathCounters& counters) const {
  const SceneView& view = *view_;
  const Color background = view.scene().background;
  Color radiance(0.0f);
  Color throughput(1.0f);
  bool previous_specular = true;  // the camera "vertex" counts as specular: no MIS on hit
  float previous_bsdf_pdf = 0.0f;
  vec3 previous_position(0.0f);

  for (int64_t bounces = 0;; ++bounces) {
    SurfaceHit hit;
    if (bounces == 0) {
      ++counters.camera_rays;
    } else {
      ++counters.extension_rays;
    }
    if (!view.intersect(ray, hit, bounces == 0)) {
      radiance += throughput * background;
      ++counters.ended_escaped;
      break;
    }
    const vec3 wo = -ray.direction;

    // Emission reached by the BSDF sample (or seen directly), MIS-weighted against the light
    // sample that could have produced the same path.
    if (hit.emitter >= 0) {
      const Color emitted = hit.emitted_radiance(wo, view.emitters());
      if (!is_black(emitted)) {
        float weight = 1.0f;
        if (!previous_specular) {
          const float light_pdf =
              lights_->pdf(previous_position, hit.emitter, hit.position, hit.geometric_normal);
          weight = power_heuristic(previous_bsdf_pdf, light_pdf);
        }
        radiance += throughput * emitted * weight;
      }
    }

    if (max_bounces_ >= 0 && bounces >= max_bounces_) {
      ++counters.ended_max_bounces;
      break;
    }

    // Next-event estimation at non-specular vertices.
    if (!is_specular(*hit.material) && !lights_->empty()) {
      const float u_select = sampler.next_1d();
      const vec2 u_light = sampler.next_2d();
      LightSample light;
      if (lights_->sample(hit.position, u_select, u_light, light)) {
        const Color f = bsdf_evaluate(hit, wo, light.wi);
        if (!is_black(f)) {
          const Ray shadow = light.at_infinity ? view.spawn_ray(hit, light.wi)
                             : light.is_delta  ? view.spawn_ray_to(hit, light.point)
                                               : view.spawn_ray_to(hit, light.point, light.normal,
                                                                   light.point_error);
          ++counters.shadow_rays;
          if (!view.occluded(shadow)) {
            const float cos_theta = std::fabs(glm::dot(light.wi, hit.shading_normal));
            const float weight =
                light.is_delta ? 1.0f : power_heuristic(light.pdf, bsdf_pdf(hit, wo, light.wi));
            radiance += throughput * f * light.radiance * (cos_theta * weight / light.pdf);
          }
        }
      }
    }

    const float u_lobe = sampler.next_1d();
    const vec2 u_direction = sampler.next_2d();
    BsdfSample scattered;
    if (!bsdf_sample(hit, wo, u_lobe, u_direction, scattered)) {
      ++counters.ended_absorbed;
      break;
    }
    throughput *= scattered.weight;
    previous_specular = scattered.specular;
    previous_bsdf_pdf = scattered.pdf;
    previous_position = hit.position;

    // Russian roulette (Arvo & Kirk 1990): continue with probability q and divide by q, so
    // the expected contribution is unchanged. q follows the throughput, which stays near 1
    // after the division, so survival tracks the surfaces' albedo.
    if (russian_roulette_ && bounces + 1 >= rr_start_bounce_) {
      const float q = std::min(1.0f, max_component(throughput));
      if (!(sampler.next_1d() < q)) {
        ++counters.ended_roulette;
        break;
      }
      throughput /= q;
    }
    ray = view.spawn_ray(hit, scattered.wi);
  }
  return radiance;
}

void PathTracer::advance(Film& film, int passes) {
  const Camera& camera = *camera_;
  const uint64_t first = passes_done_;
  const uint64_t width = static_cast<uint64_t>(film.width());
  std::mutex totals_mutex;
  for_each_tile(film.width(), film.height(), [&](const Tile& tile) {
    PathCounters counters;
    for (int y = tile.y0; y < tile.y1; ++y) {
      for (int x = tile.x0; x < tile.x1; ++x) {
        const uint64_t pixel = static_cast<uint64_t>(y) * width + static_cast<uint64_t>(x);
        for (uint64_t s = first; s < first + static_cast<uint64_t>(passes); ++s) {
          Sampler sampler(seed_, pixel, s);
          const vec2 jitter = sampler.next_2d();
          const Ray ray = camera.generate_ray(static_cast<float>(x) + jitter.x,
                                              static_cast<float>(y) + jitter.y);
          film.add_sample(x, y, radiance(ray, sampler, counters));
        }
      }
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
