#include "algorithms/bdpt/bidirectional_path_tracer.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <vector>

#include "algorithms/bdpt/bidirectional_sample.h"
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
  info.supported = {Feature::DiffuseMaterial, Feature::MirrorMaterial, Feature::DielectricMaterial,
                    Feature::GlossyMaterial,  Feature::AreaLight,      Feature::PointLight,
                    Feature::TriangleMesh,    Feature::AnalyticSphere, Feature::AnalyticTorus,
                    Feature::Instancing,      Feature::ShadingNormals, Feature::DeltaLightCaustics};
  info.settings = bdpt::subpath_settings();
  const std::vector<SettingSpec> debugging = {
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
  info.settings.insert(info.settings.end(), debugging.begin(), debugging.end());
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
  subpaths_.emplace(view, *camera_, *lights_, settings);
  seed_ = seed;
  max_bounces_ = settings.integer("max_bounces");
  strategy_s_ = static_cast<int>(s);
  strategy_t_ = static_cast<int>(t);
  mis_ = settings.boolean("mis");
  passes_done_ = 0;
  totals_ = {};
  splats_ = connections_ = 0;
  peak_bytes_ = 0;
}

void BidirectionalPathTracer::advance(Film& film, int passes) {
  const bdpt::SubpathSampler& subpaths = *subpaths_;
  const int width = film.width();
  bdpt::StrategySelection selection;
  selection.max_bounces = max_bounces_;
  selection.only_s = strategy_s_;
  selection.only_t = strategy_t_;
  selection.mis = mis_;
  tbb::enumerable_thread_specific<bdpt::SampleScratch> scratches;
  SplatPass splats(width, film.height(), SplatPass::tile_lists(width, film.height()));
  for (int pass = 0; pass < passes; ++pass) {
    const uint64_t sample = passes_done_ + static_cast<uint64_t>(pass);
    splats.begin();
    for_each_tile(width, film.height(), [&](const Tile& tile) {
      bdpt::SampleScratch& scratch = scratches.local();
      const size_t list = SplatPass::tile_list(tile, width);
      for (int y = tile.y0; y < tile.y1; ++y) {
        for (int x = tile.x0; x < tile.x1; ++x) {
          const uint64_t pixel =
              static_cast<uint64_t>(y) * static_cast<uint64_t>(width) + static_cast<uint64_t>(x);
          Sampler camera_sampler(seed_, pixel, sample, 0);
          const vec2 jitter = camera_sampler.next_2d();
          Sampler light_sampler(seed_, pixel, sample, 1);
          Sampler connection_sampler(seed_, pixel, sample, 2);
          Color own(0.0f);
          bdpt::bidirectional_sample(subpaths, static_cast<float>(x) + jitter.x,
                                     static_cast<float>(y) + jitter.y, camera_sampler,
                                     light_sampler, connection_sampler, selection, scratch,
                                     [&](const bdpt::Contribution& c, bool splat) {
                                       if (splat) {
                                         splats.splat(list, static_cast<int>(c.raster.x),
                                                      static_cast<int>(c.raster.y), c.value);
                                       } else {
                                         own += c.value;
                                       }
                                     });
          splats.own(x, y) = own;
        }
      }
    });
    splats_ += splats.splats_this_pass();
    splats.finish(film);
  }
  size_t bytes = splats.bytes();
  for (bdpt::SampleScratch& s : scratches) {
    bytes += s.bytes();
    totals_.add(s.counters);
    connections_ += s.connections;
    s.counters = {};
    s.connections = 0;
  }
  peak_bytes_ = std::max(peak_bytes_, bytes);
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
      {"peak_bytes", peak_bytes_},
  };
}

}  // namespace gibench
