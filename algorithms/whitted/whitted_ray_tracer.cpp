// Whitted-style recursive ray tracing (Whitted 1980; the lecture's RayTrace, Shade and
// termination criteria); see whitted_ray_tracer.h.
#include "algorithms/whitted/whitted_ray_tracer.h"

#include <string>

#include "algorithms/whitted/specular_branches.h"
#include "common/input_error.h"
#include "common/tile_loop.h"

namespace gibench {

using whitted::LightSampling;

namespace {
constexpr uint64_t kCameraStream = 0;  // the Sampler stream (rng.h) of every camera sample
}  // namespace

AlgorithmInfo WhittedRayTracer::info() {
  AlgorithmInfo info;
  info.name = "whitted";
  info.description =
      "Whitted-style ray tracing: mirror and glass branches traced with exact Fresnel, direct "
      "light by shadow rays, area lights integrated over grid/random/stratified points; no "
      "indirect diffuse light or caustics (biased).";
  info.supported = {
      Feature::DiffuseMaterial,   Feature::MirrorMaterial, Feature::DielectricMaterial,
      Feature::AreaLight,         Feature::PointLight,     Feature::DirectionalLight,
      Feature::BackgroundLight,   Feature::TriangleMesh,   Feature::AnalyticSphere,
      Feature::AnalyticTorus,     Feature::Instancing,     Feature::ShadingNormals,
      Feature::DeltaLightCaustics};
  info.settings = {
      SettingSpec::integer("max_depth", 16, 0, 1000000,
                           "most specular bounces (reflections and refractions) along a branch "
                           "of the ray tree; 0 traces camera rays only"),
      SettingSpec::real("min_contribution", 1e-3, 0.0, 1.0,
                        "a reflected or refracted ray whose accumulated weight (the max channel "
                        "of the product of the reflectance and Fresnel factors above it) is "
                        "below this, or zero, is not traced"),
      SettingSpec::choice("light_sampling", "stratified", {"grid", "random", "stratified"},
                          "the points on each area emitter: grid = centres of k×k cells, the "
                          "same every pass; random = independent uniform points; stratified = "
                          "one uniform point per k×k cell, fresh every pass"),
      SettingSpec::integer("light_samples", 4, 1, 65536,
                           "points per area emitter per shading point; must be a perfect square "
                           "k² for grid and stratified (any other value is an error naming the "
                           "nearest squares)"),
      SettingSpec::real("ambient", 0.0, 0.0, 1e6,
                        "non-physical stand-in for indirect light: a diffuse surface of albedo "
                        "ρ adds ambient·ρ (radiance)"),
  };
  info.pass_unit = "sample per pixel";
  info.pass_is_sample_per_pixel = true;
  info.stress_budget.passes = 16;
  return info;
}

void WhittedRayTracer::RayCounters::add(const RayCounters& o) {
  camera_rays += o.camera_rays;
  reflected_rays += o.reflected_rays;
  refracted_rays += o.refracted_rays;
  escaped += o.escaped;
  diffuse_surface += o.diffuse_surface;
  specular_surface += o.specular_surface;
  secondary_proposed += o.secondary_proposed;
  below_min_contribution += o.below_min_contribution;
  max_depth += o.max_depth;
  below_surface += o.below_surface;
  direct.add(o.direct);
}

void WhittedRayTracer::prepare(const SceneView& view, const Settings& settings, uint64_t seed) {
  const std::string& sampling_name = settings.choice("light_sampling");
  const LightSampling sampling = *whitted::light_sampling_from_name(sampling_name);
  const int64_t samples = settings.integer("light_samples");
  if (whitted::uses_square_grid(sampling) && !whitted::exact_square_root(samples)) {
    const auto below = static_cast<int64_t>(std::sqrt(static_cast<double>(samples)));
    throw InputError("settings of 'whitted'", "light_samples",
                     "light_sampling=" + sampling_name +
                         " arranges the points on each emitter as k×k cells, so light_samples "
                         "must be a perfect square (1, 4, 9, 16, ...); got " +
                         std::to_string(samples) + " (nearest: " + std::to_string(below * below) +
                         " or " + std::to_string((below + 1) * (below + 1)) +
                         "), or use light_sampling=random");
  }
  view_ = &view;
  camera_.emplace(view.scene().camera);
  direct_.emplace(view, sampling, static_cast<int>(samples));
  seed_ = seed;
  max_depth_ = settings.integer("max_depth");
  min_contribution_ = static_cast<float>(settings.real("min_contribution"));
  ambient_ = static_cast<float>(settings.real("ambient"));
  passes_done_ = 0;
  totals_ = {};
}

Color WhittedRayTracer::radiance(const Ray& camera_ray, Sampler& sampler,
                                 RayCounters& counters) const {
  std::vector<PendingRay> pending;
  return trace(camera_ray, sampler, counters, pending);
}

Color WhittedRayTracer::trace(const Ray& camera_ray, Sampler& sampler, RayCounters& counters,
                              std::vector<PendingRay>& pending) const {
  const SceneView& view = *view_;
  const Color background = view.scene().background;
  Color radiance(0.0f);
  pending.clear();
  pending.push_back({camera_ray, Color(1.0f), 0});
  ++counters.camera_rays;

  while (!pending.empty()) {
    const PendingRay current = pending.back();
    pending.pop_back();

    // Termination criterion 1: no intersection.
    SurfaceHit hit;
    if (!view.intersect(current.ray, hit, current.depth == 0)) {
      radiance += current.weight * background;
      ++counters.escaped;
      continue;
    }
    const vec3 towards_viewer = -current.ray.direction;
    if (hit.emitter >= 0)
      radiance += current.weight * hit.emitted_radiance(towards_viewer, view.emitters());

    const Material& material = *hit.material;
    if (material.kind == MaterialKind::Diffuse) {
      // Lambert: L = (ρ/π) E, plus the ambient stand-in for everything indirect. Mirrors and
      // glass get no direct term: their BSDFs are Dirac deltas, which a shadow ray towards a
      // light of any size hits with probability zero.
      ++counters.diffuse_surface;
      const Color irradiance = direct_->irradiance(hit, towards_viewer, sampler, counters.direct);
      radiance += current.weight * material.albedo * (irradiance * kInvPi + Color(ambient_));
      continue;
    }

    ++counters.specular_surface;
    const whitted::SpecularBranches branches = whitted::specular_branches(hit, towards_viewer);
    for (const auto* branch : {&branches.refracted, &branches.reflected}) {
      if (!branch->has_value()) continue;
      ++counters.secondary_proposed;
      const whitted::SpecularBranch& b = **branch;
      if (!b.leaves_correct_side) {
        ++counters.below_surface;
        continue;
      }
      // Termination criterion 3, then 2 (a ray meeting both is counted once, as max_depth).
      if (current.depth + 1 > max_depth_) {
        ++counters.max_depth;
        continue;
      }
      const Color weight = current.weight * b.weight;
      const float attenuation = max_component(weight);
      if (!(attenuation > 0.0f) || attenuation < min_contribution_) {
        ++counters.below_min_contribution;
        continue;
      }
      if (branch == &branches.reflected) {
        ++counters.reflected_rays;
      } else {
        ++counters.refracted_rays;
      }
      pending.push_back({view.spawn_ray(hit, b.direction), weight, current.depth + 1});
    }
  }
  return radiance;
}

void WhittedRayTracer::advance(Film& film, int passes) {
  // After the camera jitter, each sample's numbers place random or stratified points on
  // the emitters in the order the ray tree reaches diffuse surfaces.
  totals_.add(for_each_camera_sample_counted<RayCounters, std::vector<PendingRay>>(
      film.width(), film.height(), *camera_,
      {seed_, kCameraStream, passes_done_, static_cast<uint64_t>(passes)},
      [&](int x, int y, uint64_t, const Ray& ray, Sampler& sampler, RayCounters& counters,
          std::vector<PendingRay>& pending) {
        film.add_sample(x, y, trace(ray, sampler, counters, pending));
      }));
  passes_done_ += static_cast<uint64_t>(passes);
}

nlohmann::json WhittedRayTracer::stats() const {
  const RayCounters& c = totals_;
  return {
      {"samples_per_pixel", passes_done_},
      {"rays_cast", c.traced() + c.direct.shadow_rays},
      {"rays_traced", c.traced()},
      {"camera_rays", c.camera_rays},
      {"reflected_rays", c.reflected_rays},
      {"refracted_rays", c.refracted_rays},
      {"shadow_rays", c.direct.shadow_rays},
      {"shadow_rays_blocked", c.direct.shadow_rays_blocked},
      {"lights_culled", c.direct.lights_culled},
      // rays_traced = escaped + diffuse_surface + specular_surface (each traced ray ends at
      // the background or a diffuse surface, or continues from a specular one), and
      // secondary_rays_proposed = reflected_rays + refracted_rays + below_min_contribution +
      // max_depth + below_surface (each proposed ray is traced or stopped by one criterion).
      {"rays_ended",
       {{"escaped", c.escaped},
        {"diffuse_surface", c.diffuse_surface},
        {"below_min_contribution", c.below_min_contribution},
        {"max_depth", c.max_depth},
        {"below_surface", c.below_surface}}},
      {"rays_continued", c.specular_surface},
      {"secondary_rays_proposed", c.secondary_proposed},
      {"lights", direct_ ? direct_->light_count() : 0},
  };
}

}  // namespace gibench
