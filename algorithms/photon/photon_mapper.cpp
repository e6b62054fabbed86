#include "algorithms/photon/photon_mapper.h"

#include "algorithms/photon/photon_memory.h"
#include "algorithms/photon/photon_tracer.h"
#include "common/bsdf.h"
#include "common/direct_light.h"
#include "common/stopwatch.h"
#include "common/tile_loop.h"

namespace gibench {

namespace {

// Random streams under one seed: camera samples, global photons, caustic photons.
constexpr uint64_t kCameraStream = 0, kGlobalStream = 1, kCausticStream = 2;

}  // namespace

AlgorithmInfo PhotonMapper::info() {
  AlgorithmInfo info;
  info.name = "photon";
  info.description =
      "Classic two-pass photon mapping (Jensen): global and caustic maps, direct light by "
      "next-event estimation, final gathering; biased (density estimation).";
  // Not glossy_material: photons would be stored and gathered at glossy hits like at diffuse
  // ones, a density estimate that blurs a narrow lobe and that no test here covers, so the
  // algorithm refuses such scenes (docs/algorithms.md, "Material model").
  info.supported = {Feature::DiffuseMaterial, Feature::MirrorMaterial, Feature::DielectricMaterial,
                    Feature::AreaLight,       Feature::PointLight,     Feature::DirectionalLight,
                    Feature::TriangleMesh,    Feature::AnalyticSphere, Feature::AnalyticTorus,
                    Feature::Instancing,      Feature::ShadingNormals, Feature::DeltaLightCaustics};
  info.settings = {
      SettingSpec::integer("global_photons", 200000, 1, 1000000000000,
                           "photons emitted for the global map (stored at every diffuse hit)"),
      SettingSpec::integer("caustic_photons", 200000, 1, 1000000000000,
                           "photons emitted for the caustic map (stored only on light → "
                           "specular⁺ → diffuse paths)"),
      SettingSpec::integer("k", 50, 1, 10000, "photons per radiance estimate (k nearest)"),
      SettingSpec::real("max_radius", 0.05, 1e-6, 1.0,
                        "largest estimate radius, as a fraction of the scene's bounding-sphere "
                        "radius (unit-free)"),
      SettingSpec::choice("filter", "cone", {"cone", "box"},
                          "density-estimation kernel: cone (Jensen 2001, k = 1) or box"),
      SettingSpec::integer("gather_rays", 8, 0, 4096,
                           "final-gather rays per camera sample for indirect diffuse light; 0 = "
                           "read the global map directly"),
      max_bounces_setting("photon path and per camera specular chain"),
  };
  info.pass_unit = "sample per pixel";
  info.pass_is_sample_per_pixel = true;
  info.stress_budget = {
      {{"global_photons", "20000"}, {"caustic_photons", "20000"}, {"gather_rays", "4"}}, 16};
  return info;
}

void PhotonMapper::prepare(const SceneView& view, const Settings& settings, uint64_t seed) {
  view_ = &view;
  camera_.emplace(view.scene().camera);
  lights_ = std::make_unique<LightSampler>(view);
  seed_ = seed;
  gather_rays_ = settings.integer("gather_rays");
  max_bounces_ = settings.integer("max_bounces");
  estimate_.k = static_cast<size_t>(settings.integer("k"));
  estimate_.max_radius =
      static_cast<float>(settings.real("max_radius")) * std::max(view.bounds_radius(), 1e-30f);
  estimate_.filter = settings.choice("filter") == "box" ? PhotonFilter::Box : PhotonFilter::Cone;
  passes_done_ = 0;
  totals_ = {};

  // Each emitted photon is stored at least once in a closed scene: refuse up front what
  // cannot fit (photon_memory.h). Caustic photons are stored only where a specular surface
  // exists to make L S+ D paths; without one they cost nothing.
  const FeatureSet features = required_features(view.scene());
  const bool has_specular =
      features.has(Feature::MirrorMaterial) || features.has(Feature::DielectricMaterial);
  const uint64_t global_count = static_cast<uint64_t>(settings.integer("global_photons"));
  const uint64_t caustic_count =
      has_specular ? static_cast<uint64_t>(settings.integer("caustic_photons")) : 0;
  check_photon_memory(global_count + caustic_count, has_specular
                                                        ? "photon: global_photons + caustic_photons"
                                                        : "photon: global_photons");
  Stopwatch stopwatch;
  const PhotonSource global_source(view, static_cast<uint64_t>(settings.integer("global_photons")));
  const PhotonSource caustic_source(view,
                                    static_cast<uint64_t>(settings.integer("caustic_photons")));
  TracedPhotons global = trace_photons(
      view, global_source, {PhotonStorage::Global, max_bounces_, seed, 0, kGlobalStream});
  TracedPhotons caustic = trace_photons(
      view, caustic_source, {PhotonStorage::Caustic, max_bounces_, seed, 0, kCausticStream});
  trace_seconds_ = stopwatch.seconds();
  global_emitted_ = global.emitted;
  caustic_emitted_ = caustic.emitted;
  photon_rays_ = global.rays + caustic.rays;

  stopwatch.restart();
  global_ = std::make_unique<PhotonMap>(std::move(global.photons));
  caustic_ = std::make_unique<PhotonMap>(std::move(caustic.photons));
  build_seconds_ = stopwatch.seconds();
}

Color PhotonMapper::final_gather(const VisiblePoint& vp, Sampler& sampler, NearestScratch& scratch,
                                 Counters& counters) const {
  // The gather chain may use the scattering events the camera chain left (one is the
  // gather bounce itself).
  const int64_t remaining = max_bounces_ < 0 ? -1 : max_bounces_ - vp.bounces - 1;
  if (max_bounces_ >= 0 && remaining < 0) return Color(0.0f);
  Color sum(0.0f);
  for (int64_t g = 0; g < gather_rays_; ++g) {
    const float u_lobe = sampler.next_1d();
    const vec2 u_direction = sampler.next_2d();
    BsdfSample scattered;
    if (!bsdf_sample(vp.hit, vp.wo, u_lobe, u_direction, scattered)) continue;
    const VisiblePoint gathered = trace_to_diffuse(*view_, view_->spawn_ray(vp.hit, scattered.wi),
                                                   sampler, remaining, false, counters.gather);
    if (!gathered.found) continue;
    ++counters.estimates;
    // All photon paths: at the gathered point the map holds everything that arrives there.
    EstimateSettings all = estimate_;
    all.paths = kAllPhotonPaths;
    sum += scattered.weight * gathered.throughput *
           global_->radiance_estimate(gathered.hit, gathered.wo, all, scratch);
  }
  return sum / static_cast<float>(gather_rays_);
}

Color PhotonMapper::radiance(const Ray& ray, Sampler& sampler, NearestScratch& scratch,
                             Counters& counters) const {
  const VisiblePoint vp =
      trace_to_diffuse(*view_, ray, sampler, max_bounces_, true, counters.camera);
  Color radiance = vp.emitted;
  if (!vp.found) return radiance;
  Color reflected =
      sample_direct_light(*view_, *lights_, vp.hit, vp.wo, sampler, counters.camera.shadow_rays);
  EstimateSettings caustic = estimate_;
  caustic.paths = photon_path_bit(PhotonPath::Caustic);
  reflected += caustic_->radiance_estimate(vp.hit, vp.wo, caustic, scratch);
  ++counters.estimates;
  if (gather_rays_ > 0) {
    reflected += final_gather(vp, sampler, scratch, counters);
  } else {
    EstimateSettings indirect = estimate_;
    indirect.paths = photon_path_bit(PhotonPath::Indirect);
    reflected += global_->radiance_estimate(vp.hit, vp.wo, indirect, scratch);
    ++counters.estimates;
  }
  return radiance + vp.throughput * reflected;
}

void PhotonMapper::advance(Film& film, int passes) {
  totals_.add(for_each_camera_sample_counted<Counters, NearestScratch>(
      film.width(), film.height(), *camera_,
      {seed_, kCameraStream, passes_done_, static_cast<uint64_t>(passes)},
      [&](int x, int y, uint64_t, const Ray& ray, Sampler& sampler, Counters& counters,
          NearestScratch& scratch) {
        film.add_sample(x, y, radiance(ray, sampler, scratch, counters));
      }));
  passes_done_ += static_cast<uint64_t>(passes);
}

nlohmann::json PhotonMapper::stats() const {
  const Counters& c = totals_;
  const uint64_t camera_side =
      c.camera.camera_rays + c.camera.specular_rays + c.camera.shadow_rays + c.gather.specular_rays;
  const size_t map_bytes = (global_ ? global_->bytes() : 0) + (caustic_ ? caustic_->bytes() : 0);
  return {
      {"samples_per_pixel", passes_done_},
      {"rays_cast", camera_side + photon_rays_},
      {"camera_rays", c.camera.camera_rays},
      {"specular_rays", c.camera.specular_rays},
      {"shadow_rays", c.camera.shadow_rays},
      {"gather_rays", c.gather.specular_rays},
      {"photon_rays", photon_rays_},
      {"photons_emitted", {{"global", global_emitted_}, {"caustic", caustic_emitted_}}},
      {"photons_stored",
       {{"global", global_ ? global_->size() : 0}, {"caustic", caustic_ ? caustic_->size() : 0}}},
      {"radiance_estimates", c.estimates},
      {"photon_bytes", sizeof(Photon)},
      {"peak_bytes", map_bytes},
      {"photon_trace_seconds", trace_seconds_},
      {"tree_build_seconds", build_seconds_},
  };
}

}  // namespace gibench
