#include "algorithms/photon/sppm.h"

#include <tbb/parallel_for.h>

#include <array>
#include <memory>

#include "algorithms/photon/photon_map.h"
#include "algorithms/photon/photon_memory.h"
#include "algorithms/photon/photon_tracer.h"
#include "common/direct_light.h"
#include "common/tile_loop.h"

namespace gibench {

namespace {
constexpr uint64_t kCameraStream = 0, kPhotonStream = 1;
}  // namespace

AlgorithmInfo StochasticProgressivePhotonMapper::info() {
  AlgorithmInfo info;
  info.name = "sppm";
  info.description =
      "Stochastic progressive photon mapping (Hachisuka & Jensen 2009): per-pixel shrinking "
      "radii; consistent, the reference for caustics from point lights.";
  // Not glossy_material: photons would be stored and gathered at glossy hits like at diffuse
  // ones, a density estimate that blurs a narrow lobe and that no test here covers, so the
  // algorithm refuses such scenes (docs/algorithms.md, "Material model").
  info.supported = {Feature::DiffuseMaterial, Feature::MirrorMaterial, Feature::DielectricMaterial,
                    Feature::AreaLight,       Feature::PointLight,     Feature::DirectionalLight,
                    Feature::TriangleMesh,    Feature::AnalyticSphere, Feature::AnalyticTorus,
                    Feature::Instancing,      Feature::ShadingNormals, Feature::DeltaLightCaustics};
  info.settings = {
      SettingSpec::integer("photons_per_pass", 100000, 1, 1000000000000,
                           "photons emitted per pass"),
      SettingSpec::real("initial_radius", 0.01, 1e-7, 1.0,
                        "starting gather radius, as a fraction of the scene's bounding-sphere "
                        "radius"),
      SettingSpec::real("alpha", 2.0 / 3.0, 0.01, 0.99,
                        "fraction of each pass's photons kept: r' = r sqrt((N + alpha M) / "
                        "(N + M))"),
      max_bounces_setting("photon path and per camera specular chain"),
  };
  info.pass_unit = "pass (visible points and a photon pass)";
  info.stress_budget = {{{"photons_per_pass", "5000"}}, 32};
  return info;
}

void StochasticProgressivePhotonMapper::prepare(const SceneView& view, const Settings& settings,
                                                uint64_t seed) {
  view_ = &view;
  camera_.emplace(view.scene().camera);
  lights_ = std::make_unique<LightSampler>(view);
  check_photon_memory(static_cast<uint64_t>(settings.integer("photons_per_pass")),
                      "sppm: photons_per_pass");
  source_ = std::make_unique<PhotonSource>(
      view, static_cast<uint64_t>(settings.integer("photons_per_pass")));
  seed_ = seed;
  alpha_ = static_cast<float>(settings.real("alpha"));
  initial_radius_ =
      static_cast<float>(settings.real("initial_radius")) * std::max(view.bounds_radius(), 1e-30f);
  max_bounces_ = settings.integer("max_bounces");
  passes_done_ = 0;
  pixels_.clear();
  visible_.clear();
  camera_counters_ = {};
  photon_rays_ = photons_emitted_ = photons_stored_ = photons_gathered_ = clearance_rays_ = 0;
  peak_map_bytes_ = 0;
}

namespace {

// nanoflann builds a kd-tree on one thread; one tree per pass made that build a serial fifth
// of the pass and held two threads to about 1.6× the speed of one. So a pass's photons go
// into kMapChunks maps built in parallel, and the fixed-radius gather visits all of them:
// exactly the photons one map would give. The count is fixed rather than the thread count,
// so an image stays bit-identical for any number of threads.
constexpr size_t kMapChunks = 4;

// Takes the photons by value so that the pass's traced copy is freed once the maps hold them.
std::vector<std::unique_ptr<PhotonMap>> build_chunked_maps(std::vector<Photon> photons) {
  std::vector<std::unique_ptr<PhotonMap>> maps(kMapChunks);
  tbb::parallel_for(size_t{0}, kMapChunks, [&](size_t c) {
    const size_t begin = photons.size() * c / kMapChunks;
    const size_t end = photons.size() * (c + 1) / kMapChunks;
    maps[c] = std::make_unique<PhotonMap>(
        std::vector<Photon>(photons.begin() + static_cast<std::ptrdiff_t>(begin),
                            photons.begin() + static_cast<std::ptrdiff_t>(end)));
  });
  return maps;
}

}  // namespace

void StochasticProgressivePhotonMapper::run_pass(int width, int height) {
  const uint64_t pass = passes_done_;
  const Camera& camera = *camera_;
  const uint64_t w = static_cast<uint64_t>(width);
  std::vector<Color> pass_direct(pixels_.size(), Color(0.0f));
  // c₊ and c₋ of each visible point (sppm.h).
  std::vector<std::array<float, 2>> pass_clearance(pixels_.size(), {kInfinity, kInfinity});

  // 1. Visible points, their direct light and their clearance (sppm.h).
  struct VisiblePointCounters {
    CameraRayCounters camera;
    uint64_t clearance_rays = 0;
    void add(const VisiblePointCounters& o) {
      camera.add(o.camera);
      clearance_rays += o.clearance_rays;
    }
  };
  const VisiblePointCounters visible_counters =
      for_each_camera_sample_counted<VisiblePointCounters>(
          width, height, camera, {seed_, kCameraStream, pass, 1},
          [&](int, int, uint64_t pixel, const Ray& ray, Sampler& sampler,
              VisiblePointCounters& counters, NoScratch&) {
            VisiblePoint vp =
                trace_to_diffuse(*view_, ray, sampler, max_bounces_, true, counters.camera);
            Color direct = vp.emitted;
            if (vp.found) {
              direct += vp.throughput * sample_direct_light(*view_, *lights_, vp.hit, vp.wo,
                                                            sampler, counters.camera.shadow_rays);
              for (int side = 0; side < 2; ++side) {
                Ray probe = view_->spawn_ray(
                    vp.hit, side == 0 ? vp.hit.geometric_normal : -vp.hit.geometric_normal);
                probe.t_max = pixels_[pixel].radius;
                pass_clearance[pixel][side] = view_->nearest_hit_distance(probe);
                ++counters.clearance_rays;
              }
            }
            pass_direct[pixel] = direct;
            visible_[pixel] = vp;
          });
  camera_counters_.add(visible_counters.camera);
  clearance_rays_ += visible_counters.clearance_rays;

  // 2. The photon pass.
  TracedPhotons traced = trace_photons(
      *view_, *source_, {PhotonStorage::Bounced, max_bounces_, seed_, pass, kPhotonStream});
  photon_rays_ += traced.rays;
  photons_emitted_ += traced.emitted;
  photons_stored_ += traced.photons.size();
  const std::vector<std::unique_ptr<PhotonMap>> maps =
      build_chunked_maps(std::move(traced.photons));
  size_t map_bytes = 0;
  for (const auto& map : maps) map_bytes += map->bytes();
  peak_map_bytes_ = std::max(peak_map_bytes_, map_bytes);

  // 3. Gather and shrink (sppm.h: N' = N + αM, r' = r sqrt(N'/(N + M)), τ' = (τ + Φ) r'²/r²).
  photons_gathered_ += for_each_tile_counted<uint64_t>(
      width, height, [&](const Tile& tile, uint64_t& gathered, NoScratch&) {
        for (int y = tile.y0; y < tile.y1; ++y) {
          for (int x = tile.x0; x < tile.x1; ++x) {
            const uint64_t pixel = static_cast<uint64_t>(y) * w + static_cast<uint64_t>(x);
            PixelState& state = pixels_[pixel];
            const VisiblePoint& vp = visible_[pixel];
            Color flux(0.0f);
            uint64_t count = 0;
            if (vp.found) {
              const float highest = 0.5f * pass_clearance[pixel][0];
              const float lowest = -0.5f * pass_clearance[pixel][1];
              const vec3& normal = vp.hit.geometric_normal;
              for (const auto& map : maps) {
                map->for_each_within(
                    vp.hit.position, state.radius, [&](const Photon& photon, float) {
                      const float lift = dot(photon.point() - vp.hit.position, normal);
                      if (lift > highest || lift < lowest) return;  // another surface's photon
                      flux += photon_reflection_weight(vp.hit, vp.wo, photon.incident_direction()) *
                              photon.flux();
                      ++count;
                    });
              }
              flux *= vp.throughput;
            }
            const Color direct = pass_direct[pixel];
            const float area = kPi * state.radius * state.radius;
            const Color pass_estimate = direct + flux / area;
            if (!is_finite(pass_estimate)) {
              ++state.nonfinite;  // kept out of the statistics, and counted so the run fails
              continue;
            }
            state.direct += dvec3(direct);
            state.pass_squares += dvec3(pass_estimate) * dvec3(pass_estimate);
            gathered += count;
            if (count == 0) continue;
            const double m = static_cast<double>(count);
            const double n_new = state.photons + static_cast<double>(alpha_) * m;
            const double shrink2 = n_new / (state.photons + m);  // r'² / r²
            state.flux = (state.flux + dvec3(flux)) * shrink2;
            state.radius =
                static_cast<float>(static_cast<double>(state.radius) * std::sqrt(shrink2));
            state.photons = n_new;
          }
        }
      });
  ++passes_done_;
}

void StochasticProgressivePhotonMapper::advance(Film& film, int passes) {
  const size_t count = film.pixel_count();
  if (pixels_.size() != count) {
    pixels_.assign(count, PixelState{});
    for (PixelState& p : pixels_) p.radius = initial_radius_;
    visible_.assign(count, VisiblePoint{});
  }
  for (int p = 0; p < passes; ++p) run_pass(film.width(), film.height());

  // The film holds the current estimate of every pixel (file comment of sppm.h).
  const double n = static_cast<double>(passes_done_);
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const PixelState& state = pixels_[static_cast<size_t>(y) * static_cast<size_t>(film.width()) +
                                        static_cast<size_t>(x)];
      PixelAccumulator& out = film.pixel(x, y);
      const double area = static_cast<double>(kPi) * state.radius * state.radius;
      const uint64_t finite_passes = passes_done_ - state.nonfinite;
      const dvec3 estimate = state.direct / n + state.flux / (n * area);
      for (int c = 0; c < 3; ++c) {
        out.sum[c] = estimate[c] * static_cast<double>(finite_passes);
        out.sum_of_squares[c] = state.pass_squares[c];
      }
      out.samples = finite_passes;
      out.nonfinite_samples = state.nonfinite;
    }
  }
}

nlohmann::json StochasticProgressivePhotonMapper::stats() const {
  const CameraRayCounters& c = camera_counters_;
  const size_t state_bytes =
      pixels_.size() * sizeof(PixelState) + visible_.size() * sizeof(VisiblePoint);
  return {
      {"passes", passes_done_},
      {"rays_cast",
       c.camera_rays + c.specular_rays + c.shadow_rays + photon_rays_ + clearance_rays_},
      {"camera_rays", c.camera_rays},
      {"specular_rays", c.specular_rays},
      {"shadow_rays", c.shadow_rays},
      {"photon_rays", photon_rays_},
      {"clearance_rays", clearance_rays_},
      {"photons_emitted", photons_emitted_},
      {"photons_stored", photons_stored_},
      {"photons_gathered", photons_gathered_},
      {"photon_bytes", sizeof(Photon)},
      {"peak_bytes", state_bytes + peak_map_bytes_},
  };
}

}  // namespace gibench
