#include "algorithms/mlt/metropolis_light_transport.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "algorithms/bdpt/bidirectional_path_tracer.h"
#include "common/primary_samples.h"
#include "common/splat_pass.h"
#include "common/tile_renderer.h"

namespace gibench {

namespace {

// Sampler streams of one pass: the bootstrap states' initial numbers, the chains' choices
// (start state, acceptance) and the chains' mutations.
constexpr uint64_t kStateStream = 10, kChainStream = 12, kMutationStream = 13;
constexpr int kStreams = 3;  // camera subpath, light subpath, connections

float luminance(const Color& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// What a state u maps to: its pixel contributions and their total luminance y(u).
struct State {
  std::vector<std::pair<uint32_t, Color>> contributions;
  float y = 0.0f;
  size_t bytes() const { return contributions.capacity() * sizeof(contributions[0]); }
};

struct Scratch {
  bdpt::SampleScratch sample;
  State state;
  size_t chain_bytes = 0;  // the largest chain's primary samples and two states
};

void evaluate(const bdpt::SubpathSampler& paths, const bdpt::StrategySelection& selection,
              int width, int height, PrimarySamples& u, bdpt::SampleScratch& scratch, State& out) {
  out.contributions.clear();
  out.y = 0.0f;
  PrimarySamples::Stream camera = u.stream(0), light = u.stream(1), connection = u.stream(2);
  const float x = static_cast<float>(width) * camera.next_1d();
  const float y = static_cast<float>(height) * camera.next_1d();
  auto pixel_of = [&](float px, float py) {
    const int ix = std::min(static_cast<int>(px), width - 1);
    const int iy = std::min(static_cast<int>(py), height - 1);
    return static_cast<uint32_t>(iy) * static_cast<uint32_t>(width) + static_cast<uint32_t>(ix);
  };
  const uint32_t own = pixel_of(x, y);
  bdpt::bidirectional_sample(paths, x, y, camera, light, connection, selection, scratch,
                             [&](const bdpt::Contribution& c, bool splat) {
                               out.contributions.emplace_back(
                                   splat ? pixel_of(c.raster.x, c.raster.y) : own, c.value);
                               out.y += luminance(c.value);
                             });
}

}  // namespace

AlgorithmInfo MetropolisLightTransport::info() {
  AlgorithmInfo info;
  info.name = "mlt";
  info.description =
      "Metropolis light transport in primary sample space (Kelemen et al. 2002) over the "
      "bidirectional estimator; unbiased per pass, b re-estimated by each pass's bootstrap.";
  // What the bidirectional estimator models, and nothing else.
  info.supported = BidirectionalPathTracer::info().supported;
  info.settings = bdpt::subpath_settings();
  const std::vector<SettingSpec> chains = {
      SettingSpec::integer("chains_per_pass", 16, 1, 65536,
                           "independent Markov chains per pass, started from the pass's "
                           "bootstrap in proportion to their luminance; the pass's one "
                           "mutation per pixel is split between them"),
      SettingSpec::real("large_step_probability", 0.3, 0.0, 1.0,
                        "probability that a mutation replaces every coordinate of the state "
                        "by a fresh uniform number (Kelemen et al. 2002)"),
      SettingSpec::real("sigma", 0.01, 1e-6, 1.0,
                        "standard deviation of a small step of one primary-sample "
                        "coordinate (a normal perturbation, wrapped into [0, 1))"),
  };
  info.settings.insert(info.settings.end(), chains.begin(), chains.end());
  info.pass_unit = "mutation per pixel";
  info.pass_is_sample_per_pixel = false;
  info.stress_budget.settings = {{"max_bounces", "16"}};
  info.stress_budget.passes = 128;
  return info;
}

void MetropolisLightTransport::prepare(const SceneView& view, const Settings& settings,
                                       uint64_t seed) {
  view_ = &view;
  camera_.emplace(view.scene().camera);
  lights_ = std::make_unique<LightSampler>(view);
  subpaths_.emplace(view, *camera_, *lights_, settings);
  selection_ = {};
  selection_.max_bounces = settings.integer("max_bounces");
  seed_ = seed;
  chains_per_pass_ = static_cast<int>(settings.integer("chains_per_pass"));
  large_step_probability_ = static_cast<float>(settings.real("large_step_probability"));
  sigma_ = static_cast<float>(settings.real("sigma"));
  passes_done_ = 0;
  totals_ = {};
  rays_ = {};
  peak_bytes_ = 0;
}

void MetropolisLightTransport::advance(Film& film, int passes) {
  for (int pass = 0; pass < passes; ++pass)
    run_pass(film, passes_done_ + static_cast<uint64_t>(pass));
  passes_done_ += static_cast<uint64_t>(passes);
}

void MetropolisLightTransport::run_pass(Film& film, uint64_t pass) {
  const bdpt::SubpathSampler& paths = *subpaths_;
  const int width = film.width(), height = film.height();
  const uint64_t pixels = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
  tbb::enumerable_thread_specific<Scratch> scratches;

  // Bootstrap: y of N_pixels independent states, whose mean estimates b.
  std::vector<double> cumulative(pixels);
  tbb::parallel_for(tbb::blocked_range<uint64_t>(0, pixels, 64),
                    [&](const tbb::blocked_range<uint64_t>& range) {
                      FlushDenormalsGuard guard;
                      Scratch& s = scratches.local();
                      for (uint64_t i = range.begin(); i != range.end(); ++i) {
                        PrimarySamples u(kStreams, Sampler(seed_, i, pass, kStateStream),
                                         Sampler(seed_, i, pass, kMutationStream), sigma_,
                                         large_step_probability_);
                        evaluate(paths, selection_, width, height, u, s.sample, s.state);
                        cumulative[i] = static_cast<double>(s.state.y);
                      }
                    });
  for (uint64_t i = 1; i < pixels; ++i) cumulative[i] += cumulative[i - 1];
  const double total = cumulative.back();
  const double b = total / static_cast<double>(pixels);
  totals_.bootstrap_samples += pixels;
  totals_.b_sum += b;

  const size_t chains = static_cast<size_t>(chains_per_pass_);
  SplatPass splats(width, height, chains);
  splats.begin();
  std::vector<Counters> chain_counters(chains);
  if (total > 0.0 && std::isfinite(total)) {
    // The pass's N_pixels mutations, split between the chains; each contribution carries
    // b · N_pixels / M = b (file comment).
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, chains, 1), [&](const tbb::blocked_range<size_t>& range) {
          FlushDenormalsGuard guard;
          Scratch& s = scratches.local();
          State proposed;
          for (size_t c = range.begin(); c != range.end(); ++c) {
            Counters& counters = chain_counters[c];
            Sampler chain(seed_, c, pass, kChainStream);
            // A bootstrap state chosen in proportion to its y.
            // 48 random bits, so every bootstrap state can be chosen.
            const double u_pick = static_cast<double>(chain.next_1d()) +
                                  static_cast<double>(chain.next_1d()) * 0x1p-24;
            const double pick = u_pick * total;
            const uint64_t start = static_cast<uint64_t>(
                std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
            const uint64_t state_index = std::min(start, pixels - 1);
            PrimarySamples u(kStreams, Sampler(seed_, state_index, pass, kStateStream),
                             Sampler(seed_, c, pass, kMutationStream), sigma_,
                             large_step_probability_);
            State current;
            evaluate(paths, selection_, width, height, u, s.sample, current);
            const uint64_t mutations = pixels / chains + (c < pixels % chains ? 1 : 0);
            const float scale = static_cast<float>(b);
            for (uint64_t m = 0; m < mutations; ++m) {
              u.start_iteration();
              evaluate(paths, selection_, width, height, u, s.sample, proposed);
              const float accept = current.y > 0.0f ? std::min(1.0f, proposed.y / current.y) : 1.0f;
              // Expected-value splatting: both states, weighted by their chance to be next.
              if (proposed.y > 0.0f)
                for (const auto& [pixel, value] : proposed.contributions)
                  splats.splat(c, static_cast<int>(pixel % static_cast<uint32_t>(width)),
                               static_cast<int>(pixel / static_cast<uint32_t>(width)),
                               value * (scale * accept / proposed.y));
              if (current.y > 0.0f && accept < 1.0f)
                for (const auto& [pixel, value] : current.contributions)
                  splats.splat(c, static_cast<int>(pixel % static_cast<uint32_t>(width)),
                               static_cast<int>(pixel / static_cast<uint32_t>(width)),
                               value * (scale * (1.0f - accept) / current.y));
              ++counters.mutations;
              if (u.large_step()) ++counters.large_steps;
              if (chain.next_1d() < accept) {
                std::swap(current, proposed);
                u.accept();
                ++counters.accepted;
                if (u.large_step()) ++counters.large_steps_accepted;
              } else {
                u.reject();
              }
            }
            s.chain_bytes = std::max(s.chain_bytes, u.bytes() + current.bytes() + proposed.bytes());
          }
        });
  } else {
    ++totals_.passes_without_light;
  }
  splats.finish(film);
  for (const Counters& c : chain_counters) {
    totals_.mutations += c.mutations;
    totals_.accepted += c.accepted;
    totals_.large_steps += c.large_steps;
    totals_.large_steps_accepted += c.large_steps_accepted;
  }
  size_t bytes = cumulative.capacity() * sizeof(double) + splats.bytes() +
                 chain_counters.capacity() * sizeof(Counters);
  for (Scratch& s : scratches) {
    bytes += s.sample.bytes() + s.state.bytes() + s.chain_bytes;
    rays_.add(s.sample.counters);
    s.sample.counters = {};
  }
  peak_bytes_ = std::max(peak_bytes_, bytes);
}

nlohmann::json MetropolisLightTransport::stats() const {
  const Counters& c = totals_;
  const bdpt::WalkCounters& r = rays_;
  auto ratio = [](uint64_t a, uint64_t b) {
    return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
  };
  return {
      {"passes", passes_done_},
      {"mutations", c.mutations},
      {"acceptance_rate", ratio(c.accepted, c.mutations)},
      {"large_steps", c.large_steps},
      {"large_step_acceptance_rate", ratio(c.large_steps_accepted, c.large_steps)},
      {"small_step_acceptance_rate",
       ratio(c.accepted - c.large_steps_accepted, c.mutations - c.large_steps)},
      {"bootstrap_samples", c.bootstrap_samples},
      {"b_mean_over_passes", passes_done_ ? c.b_sum / static_cast<double>(passes_done_) : 0.0},
      {"passes_without_light", c.passes_without_light},
      {"chains_per_pass", chains_per_pass_},
      {"rays_cast", r.camera_rays + r.light_rays + r.extension_rays + r.shadow_rays},
      {"camera_rays", r.camera_rays},
      {"light_rays", r.light_rays},
      {"extension_rays", r.extension_rays},
      {"shadow_rays", r.shadow_rays},
      {"peak_bytes", peak_bytes_},
  };
}

}  // namespace gibench
