#include "algorithms/bdpt/bidirectional_path_tracer.h"

#include <tbb/enumerable_thread_specific.h>

#include <vector>

#include "algorithms/bdpt/connection.h"
#include "common/input_error.h"
#include "common/splat_pass.h"
#include "common/tile_renderer.h"

namespace gibench {

AlgorithmInfo BidirectionalPathTracer::info() {
  AlgorithmInfo info;
  info.name = "bdpt";
  info.description =
      "Bidirectional path tracing: camera and light subpaths joined by every strategy, "
      "combined by MIS (power heuristic); unbiased, renders caustics from point lights.";
  info.supported = {
      Feature::DiffuseMaterial, Feature::MirrorMaterial,    Feature::DielectricMaterial,
      Feature::AreaLight,       Feature::PointLight,        Feature::TriangleMesh,
      Feature::AnalyticSphere,  Feature::AnalyticTorus,     Feature::Instancing,
      Feature::ShadingNormals,  Feature::DeltaLightCaustics};
  info.settings = {
      max_bounces_setting("path", "Russian roulette alone ends subpaths"),
      SettingSpec::boolean("russian_roulette", true,
                           "end subpaths with survival probability q = min(1, max channel of "
                           "the scattering weight), surviving subpaths weighted 1/q (unbiased)"),
      SettingSpec::integer("rr_start_bounce", 3, 1, 1000000,
                           "first scattering at which Russian roulette may end a subpath"),
      SettingSpec::integer("strategy_s", -1, -1, 1000000,
                           "with strategy_t: render only the strategy with s light-subpath "
                           "vertices, unweighted (a debugging view); -1 = all strategies"),
      SettingSpec::integer("strategy_t", -1, -1, 1000000,
                           "with strategy_s: the strategy's camera-subpath vertices (t >= 1, "
                           "s + t >= 2); -1 = all strategies"),
      SettingSpec::boolean("mis", true,
                           "false: add every strategy with weight 1, a deliberately wrong sum "
                           "that counts each path once per strategy able to make it (shows "
                           "what the MIS weights do; the tests' broken input)"),
  };
  info.pass_unit = "sample per pixel";
  info.pass_is_sample_per_pixel = true;
  // Subpaths of every length are joined pairwise (quadratic in their lengths): the stress
  // cases' closed high-albedo scenes would run for minutes with unlimited bounces.
  info.stress_budget.settings = {{"max_bounces", "16"}};
  info.stress_budget.passes = 32;
  return info;
}

void BidirectionalPathTracer::prepare(const SceneView& view, const Settings& settings,
                                      uint64_t seed) {
  const int64_t s = settings.integer("strategy_s"), t = settings.integer("strategy_t");
  if ((s < 0) != (t < 0))
    throw InputError("settings of 'bdpt'", s < 0 ? "strategy_t" : "strategy_s",
                     "strategy_s and strategy_t select one strategy together: set both (t >= 1, "
                     "s + t >= 2) or neither");
  if (s >= 0 && (t < 1 || s + t < 2))
    throw InputError("settings of 'bdpt'", "strategy_t",
                     "a pinhole camera needs t >= 1, and a path has s + t >= 2 vertices; got s = " +
                         std::to_string(s) + ", t = " + std::to_string(t));
  view_ = &view;
  camera_.emplace(view.scene().camera);
  lights_ = std::make_unique<LightSampler>(view);
  subpaths_.emplace(view, *camera_, *lights_, settings.boolean("russian_roulette"),
                    settings.integer("rr_start_bounce"));
  seed_ = seed;
  max_bounces_ = settings.integer("max_bounces");
  strategy_s_ = static_cast<int>(s);
  strategy_t_ = static_cast<int>(t);
  mis_ = settings.boolean("mis");
  passes_done_ = 0;
  totals_ = {};
  splats_ = connections_ = 0;
}

void BidirectionalPathTracer::advance(Film& film, int passes) {
  const bdpt::SubpathSampler& subpaths = *subpaths_;
  const uint64_t width = static_cast<uint64_t>(film.width());
  // Vertex budgets: a path of max_bounces scatterings has max_bounces + 2 vertices, all but
  // the light's on the camera subpath at most, all but the camera's on the light subpath.
  const int64_t max_camera = max_bounces_ < 0 ? -1 : max_bounces_ + 2;
  const int64_t max_light = max_bounces_ < 0 ? -1 : max_bounces_ + 1;
  const bool single = strategy_s_ >= 0;
  struct Buffers {
    std::vector<bdpt::PathVertex> camera, light;
    bdpt::WalkCounters counters;
    uint64_t connections = 0;
  };
  tbb::enumerable_thread_specific<Buffers> buffers;
  SplatPass splats(film.width(), film.height());
  for (int pass = 0; pass < passes; ++pass) {
    const uint64_t sample = passes_done_ + static_cast<uint64_t>(pass);
    splats.begin();
    for_each_tile(film.width(), film.height(), [&](const Tile& tile) {
      Buffers& b = buffers.local();
      for (int y = tile.y0; y < tile.y1; ++y) {
        for (int x = tile.x0; x < tile.x1; ++x) {
          const uint64_t pixel = static_cast<uint64_t>(y) * width + static_cast<uint64_t>(x);
          Sampler camera_sampler(seed_, pixel, sample, 0);
          const vec2 jitter = camera_sampler.next_2d();
          subpaths.camera_subpath(static_cast<float>(x) + jitter.x,
                                  static_cast<float>(y) + jitter.y, camera_sampler, b.camera,
                                  max_camera, b.counters);
          Sampler light_sampler(seed_, pixel, sample, 1);
          subpaths.light_subpath(light_sampler, b.light, max_light, b.counters);
          Sampler connection_sampler(seed_, pixel, sample, 2);
          const int camera_count = static_cast<int>(b.camera.size());
          const int light_count = static_cast<int>(b.light.size());
          Color own(0.0f);
          for (int t = 1; t <= camera_count; ++t) {
            for (int s = 0; s <= light_count; ++s) {
              const int64_t bounces = static_cast<int64_t>(s) + t - 2;
              if (bounces < 0 || (max_bounces_ >= 0 && bounces > max_bounces_)) continue;
              if (single && (s != strategy_s_ || t != strategy_t_)) continue;
              bdpt::Contribution c;
              ++b.connections;
              if (!bdpt::connect(subpaths, b.light.data(), s, b.camera.data(), t,
                                 connection_sampler, mis_ && !single, c, b.counters))
                continue;
              if (t == 1) {
                splats.splat(tile, static_cast<int>(c.raster.x), static_cast<int>(c.raster.y),
                             c.value);
              } else {
                own += c.value;
              }
            }
          }
          splats.own(x, y) = own;
        }
      }
    });
    splats_ += splats.splats_this_pass();
    splats.finish(film);
  }
  for (Buffers& b : buffers) {
    totals_.add(b.counters);
    connections_ += b.connections;
  }
  passes_done_ += static_cast<uint64_t>(passes);
}

nlohmann::json BidirectionalPathTracer::stats() const {
  const bdpt::WalkCounters& c = totals_;
  return {
      {"samples_per_pixel", passes_done_},
      {"rays_cast", c.camera_rays + c.light_rays + c.extension_rays + c.shadow_rays},
      {"camera_rays", c.camera_rays},
      {"light_rays", c.light_rays},
      {"extension_rays", c.extension_rays},
      {"shadow_rays", c.shadow_rays},
      {"strategies_evaluated", connections_},
      {"splats", splats_},
      {"lights", lights_ ? lights_->count() : 0},
  };
}

}  // namespace gibench
