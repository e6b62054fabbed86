#include "algorithms/mlt/metropolis_light_transport.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "algorithms/bdpt/bidirectional_path_tracer.h"
#include "algorithms/mlt/one_strategy_sample.h"
#include "common/primary_samples.h"
#include "common/tile_renderer.h"

namespace gibench {

namespace {

// Sampler streams: the bootstrap states' initial numbers, the chains' choices (start state,
// acceptance), the chains' mutations and the multiplexed kernel's pilot.
constexpr uint64_t kStateStream = 10, kChainStream = 12, kMutationStream = 13, kPilotStream = 14;
// camera subpath, light subpath, connections, and the multiplexed kernel's depth and strategy
constexpr int kStreams = 4;
constexpr int kSelectionStream = 3;
// Each chain's own bootstrap: N_pixels / chains states, and never fewer than this, so that a
// chain of a small image still starts from a choice among many states.
constexpr uint64_t kMinBootstrapPerChain = 64;
// The multiplexed kernel's pilot: N_pixels / 8 bidirectional samples, at least this many, in
// blocks of a fixed size so that its sums do not depend on the thread count.
constexpr uint64_t kMinPilotSamples = 4096, kPilotBlock = 64;

using State = MetropolisLightTransport::State;

uint32_t pixel_of(float px, float py, int width, int height) {
  const int ix = std::min(static_cast<int>(px), width - 1);
  const int iy = std::min(static_cast<int>(py), height - 1);
  return static_cast<uint32_t>(iy) * static_cast<uint32_t>(width) + static_cast<uint32_t>(ix);
}

// Every strategy of one bidirectional sample (strategies_per_mutation = all).
// Asks for the histogram entry of the state's own pixel as soon as it is known: the
// chains' histograms together are far larger than the caches, and record() would otherwise
// wait for it after the paths are traced (docs/performance.md, "Against pbrt-v4").
void prefetch_pixel(const dvec3* histogram, uint32_t pixel) {
  if (histogram) __builtin_prefetch(histogram + pixel, 1);
}

void evaluate_all_strategies(const bdpt::SubpathSampler& paths,
                             const bdpt::StrategySelection& selection, int width, int height,
                             PrimarySamples& u, bdpt::SampleScratch& scratch,
                             const dvec3* histogram, State& out) {
  PrimarySamples::Stream camera = u.stream(0), light = u.stream(1), connection = u.stream(2);
  const float x = static_cast<float>(width) * camera.next_1d();
  const float y = static_cast<float>(height) * camera.next_1d();
  const uint32_t own = pixel_of(x, y, width, height);
  prefetch_pixel(histogram, own);
  bdpt::bidirectional_sample(paths, x, y, camera, light, connection, selection, scratch,
                             [&](const bdpt::Contribution& c, bool splat) {
                               out.contributions.emplace_back(
                                   splat ? pixel_of(c.raster.x, c.raster.y, width, height) : own,
                                   c.value);
                               out.y += luminance(c.value);
                             });
}

// One strategy of one depth (strategies_per_mutation = one; Hachisuka et al. 2014, §4): the
// depth d with probability p(d), the strategy s uniformly among the d + 2, and the
// contribution divided by the probability of that choice, p(d) / (d + 2).
void evaluate_one_strategy(const bdpt::SubpathSampler& paths, const PathDepthDistribution& depths,
                           int width, int height, PrimarySamples& u, bdpt::SampleScratch& scratch,
                           const dvec3* histogram, State& out) {
  PrimarySamples::Stream choice = u.stream(kSelectionStream), camera = u.stream(0),
                         light = u.stream(1), connection = u.stream(2);
  const PathDepthDistribution::Choice depth = depths.sample(choice.next_1d());
  const int strategies = static_cast<int>(depth.depth) + 2;
  const int s =
      std::min(static_cast<int>(choice.next_1d() * static_cast<float>(strategies)), strategies - 1);
  const int t = strategies - s;
  const float x = static_cast<float>(width) * camera.next_1d();
  const float y = static_cast<float>(height) * camera.next_1d();
  if (t > 1) prefetch_pixel(histogram, pixel_of(x, y, width, height));
  bdpt::Contribution c;
  if (!mlt::one_strategy_sample(paths, x, y, s, t, camera, light, connection, scratch, c)) return;
  const Color value =
      c.value * static_cast<float>(static_cast<double>(strategies) / depth.probability);
  out.contributions.emplace_back(
      t == 1 ? pixel_of(c.raster.x, c.raster.y, width, height) : pixel_of(x, y, width, height),
      value);
  out.y = luminance(value);
}

// Adds a state's contributions, each divided by y and scaled by `weight`, to a histogram.
void record(const State& s, float weight, std::vector<dvec3>& histogram) {
  const float scale = weight / s.y;
  for (const auto& [pixel, value] : s.contributions)
    histogram[pixel] += dvec3(value.r * scale, value.g * scale, value.b * scale);
}

}  // namespace

AlgorithmInfo MetropolisLightTransport::info() {
  AlgorithmInfo info;
  info.name = "mlt";
  info.description =
      "Metropolis light transport in primary sample space (Kelemen et al. 2002) over the "
      "bidirectional estimator, every strategy per mutation or, multiplexed, one (Hachisuka "
      "et al. 2014); independent chains kept for the whole run, b refined by their large "
      "steps.";
  // What the bidirectional estimator models, and nothing else.
  info.supported = BidirectionalPathTracer::info().supported;
  info.settings = bdpt::subpath_settings();
  const std::vector<SettingSpec> chains = {
      SettingSpec::choice(
          "strategies_per_mutation", "all", {"all", "one"},
          "all: a state is a whole bidirectional sample, every strategy of every depth; one: "
          "multiplexed MLT (Hachisuka et al. 2014), a state selects a path depth (by a "
          "pilot's per-depth luminance) and one of its strategies, and contributes that "
          "strategy alone, MIS-weighted, over its selection probability"),
      SettingSpec::integer("chains", 16, 2, 1024,
                           "independent Markov chains, each with its own bootstrap and b, "
                           "kept for the whole run; every pass's one mutation per pixel is "
                           "split between them, and the film's variance is over them"),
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
  multiplexed_ = settings.choice("strategies_per_mutation") == "one";
  depths_ = PathDepthDistribution({}, selection_.max_bounces);
  pilot_samples_ = 0;
  seed_ = seed;
  chain_count_ = static_cast<int>(settings.integer("chains"));
  large_step_probability_ = static_cast<float>(settings.real("large_step_probability"));
  sigma_ = static_cast<float>(settings.real("sigma"));
  passes_done_ = 0;
  chains_.clear();
  rays_ = {};
  peak_bytes_ = 0;
}

double MetropolisLightTransport::Chain::b() const {
  return y_count ? y_sum / static_cast<double>(y_count) : 0.0;
}

void MetropolisLightTransport::evaluate(int width, int height, PrimarySamples& u,
                                        bdpt::SampleScratch& scratch, State& out,
                                        const dvec3* histogram) const {
  out.contributions.clear();
  out.y = 0.0f;
  if (multiplexed_) {
    evaluate_one_strategy(*subpaths_, depths_, width, height, u, scratch, histogram, out);
  } else {
    evaluate_all_strategies(*subpaths_, selection_, width, height, u, scratch, histogram, out);
  }
}

void MetropolisLightTransport::estimate_depth_distribution(int width, int height) {
  const uint64_t pixels = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
  const uint64_t blocks = (std::max(kMinPilotSamples, pixels / 8) + kPilotBlock - 1) / kPilotBlock;
  pilot_samples_ = blocks * kPilotBlock;
  // Per block, the luminance of its samples' contributions by depth s + t − 2.
  std::vector<std::vector<double>> by_block(blocks);
  tbb::enumerable_thread_specific<bdpt::SampleScratch> scratches;
  tbb::parallel_for(
      tbb::blocked_range<uint64_t>(0, blocks, 1), [&](const tbb::blocked_range<uint64_t>& range) {
        FlushDenormalsGuard guard;
        bdpt::SampleScratch& scratch = scratches.local();
        for (uint64_t block = range.begin(); block != range.end(); ++block) {
          std::vector<double>& sums = by_block[block];
          for (uint64_t i = block * kPilotBlock; i != (block + 1) * kPilotBlock; ++i) {
            Sampler random(seed_, i, 0, kPilotStream);
            const float x = static_cast<float>(width) * random.next_1d();
            const float y = static_cast<float>(height) * random.next_1d();
            bdpt::bidirectional_sample(*subpaths_, x, y, random, random, random, selection_,
                                       scratch, [&](const bdpt::Contribution& c, bool) {
                                         const size_t depth = static_cast<size_t>(c.s + c.t - 2);
                                         if (sums.size() <= depth) sums.resize(depth + 1, 0.0);
                                         sums[depth] += static_cast<double>(luminance(c.value));
                                       });
          }
        }
      });
  std::vector<double> luminance_by_depth;
  for (const std::vector<double>& sums : by_block) {
    if (luminance_by_depth.size() < sums.size()) luminance_by_depth.resize(sums.size(), 0.0);
    for (size_t d = 0; d < sums.size(); ++d) luminance_by_depth[d] += sums[d];
  }
  depths_ = PathDepthDistribution(std::move(luminance_by_depth), selection_.max_bounces);
  for (bdpt::SampleScratch& scratch : scratches) rays_.add(scratch.counters);
}

void MetropolisLightTransport::start_chains(int width, int height) {
  if (multiplexed_) estimate_depth_distribution(width, height);
  const uint64_t pixels = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
  const size_t count = static_cast<size_t>(chain_count_);
  const uint64_t per_chain =
      std::max(kMinBootstrapPerChain, (pixels + count - 1) / static_cast<uint64_t>(count));
  chains_.assign(count, Chain{});
  // Every chain's bootstrap states, evaluated in parallel; state i of chain c is global
  // index c · per_chain + i, so a chain started there reproduces it exactly.
  std::vector<double> y(count * per_chain);
  tbb::enumerable_thread_specific<bdpt::SampleScratch> scratches;
  tbb::enumerable_thread_specific<State> states;
  tbb::parallel_for(tbb::blocked_range<uint64_t>(0, y.size(), 64),
                    [&](const tbb::blocked_range<uint64_t>& range) {
                      FlushDenormalsGuard guard;
                      bdpt::SampleScratch& scratch = scratches.local();
                      State& state = states.local();
                      for (uint64_t i = range.begin(); i != range.end(); ++i) {
                        PrimarySamples u(kStreams, Sampler(seed_, i, 0, kStateStream),
                                         Sampler(seed_, i, 0, kMutationStream), sigma_,
                                         large_step_probability_);
                        evaluate(width, height, u, scratch, state);
                        y[i] = static_cast<double>(state.y);
                      }
                    });
  for (size_t c = 0; c < count; ++c) {
    Chain& chain = chains_[c];
    double* group = y.data() + c * per_chain;
    chain.acceptance = Sampler(seed_, c, 0, kChainStream);
    chain.bootstrap_samples = per_chain;
    chain.y_count = per_chain;
    for (uint64_t i = 1; i < per_chain; ++i) group[i] += group[i - 1];
    const double total = group[per_chain - 1];
    chain.y_sum = total;
    // The start state, chosen in proportion to y (48 random bits, so every state can be
    // chosen); with no light in the bootstrap, its first state: the chain then accepts every
    // proposal until one carries light (docs/algorithms.md, "mlt").
    chain.found_light = total > 0.0;
    uint64_t start = 0;
    if (chain.found_light) {
      const double u_pick = static_cast<double>(chain.acceptance.next_1d()) +
                            static_cast<double>(chain.acceptance.next_1d()) * 0x1p-24;
      start =
          static_cast<uint64_t>(std::upper_bound(group, group + per_chain, u_pick * total) - group);
      start = std::min(start, per_chain - 1);
    }
    chain.u.emplace(kStreams, Sampler(seed_, c * per_chain + start, 0, kStateStream),
                    Sampler(seed_, c, 0, kMutationStream), sigma_, large_step_probability_);
    chain.histogram.assign(pixels, dvec3(0.0));
  }
  // The start states themselves, in parallel over the chains.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1),
                    [&](const tbb::blocked_range<size_t>& range) {
                      FlushDenormalsGuard guard;
                      bdpt::SampleScratch& scratch = scratches.local();
                      for (size_t c = range.begin(); c != range.end(); ++c)
                        evaluate(width, height, *chains_[c].u, scratch, chains_[c].current);
                    });
  size_t bytes = y.capacity() * sizeof(double);
  for (bdpt::SampleScratch& s : scratches) {
    rays_.add(s.counters);
    bytes += s.bytes();
  }
  for (const State& s : states) bytes += s.bytes();
  peak_bytes_ = std::max(peak_bytes_, bytes);
}

void MetropolisLightTransport::run_chain(Chain& chain, uint64_t mutations, int width, int height,
                                         bdpt::SampleScratch& scratch) {
  PrimarySamples& u = *chain.u;
  Counters& counters = chain.counters;
  for (uint64_t m = 0; m < mutations; ++m) {
    u.start_iteration();
    evaluate(width, height, u, scratch, chain.proposed, chain.histogram.data());
    const float y_now = chain.current.y, y_new = chain.proposed.y;
    const float accept = y_now > 0.0f ? std::min(1.0f, y_new / y_now) : 1.0f;
    // Expected-value splatting: both states, weighted by their chance to be next.
    if (y_new > 0.0f) record(chain.proposed, accept, chain.histogram);
    if (y_now > 0.0f && accept < 1.0f) record(chain.current, 1.0f - accept, chain.histogram);
    ++counters.mutations;
    if (u.large_step()) {
      // An independent uniform state: one more sample of y for b̂.
      chain.y_sum += static_cast<double>(y_new);
      ++chain.y_count;
      ++counters.large_steps;
    }
    if (chain.acceptance.next_1d() < accept) {
      std::swap(chain.current, chain.proposed);
      u.accept();
      ++counters.accepted;
      if (u.large_step()) ++counters.large_steps_accepted;
    } else {
      u.reject();
    }
  }
}

void MetropolisLightTransport::advance(Film& film, int passes) {
  const int width = film.width(), height = film.height();
  if (chains_.empty()) start_chains(width, height);
  const uint64_t pixels = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
  const size_t count = chains_.size();
  tbb::enumerable_thread_specific<bdpt::SampleScratch> scratches;
  for (int pass = 0; pass < passes; ++pass) {
    // The pass's N_pixels mutations, split between the chains.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1),
                      [&](const tbb::blocked_range<size_t>& range) {
                        FlushDenormalsGuard guard;
                        bdpt::SampleScratch& scratch = scratches.local();
                        for (size_t c = range.begin(); c != range.end(); ++c)
                          run_chain(chains_[c], pixels / count + (c < pixels % count ? 1 : 0),
                                    width, height, scratch);
                      });
  }
  passes_done_ += static_cast<uint64_t>(passes);
  size_t bytes = 0;
  for (bdpt::SampleScratch& s : scratches) {
    rays_.add(s.counters);
    bytes += s.bytes();
  }
  for (const Chain& c : chains_)
    bytes += c.histogram.capacity() * sizeof(dvec3) + c.u->bytes() + c.current.bytes() +
             c.proposed.bytes();
  peak_bytes_ = std::max(peak_bytes_, bytes);
  write_film(film);
}

void MetropolisLightTransport::write_film(Film& film) const {
  const int width = film.width();
  const double pixels = static_cast<double>(film.pixel_count());
  // Chain c's estimate of pixel j is b̂_c · N_pixels / M_c · H_cj (file comment); the film
  // holds them as the pixel's samples, summed in chain order.
  std::vector<double> scale(chains_.size(), 0.0);
  for (size_t c = 0; c < chains_.size(); ++c) {
    const uint64_t m = chains_[c].counters.mutations;
    scale[c] = m ? chains_[c].b() * pixels / static_cast<double>(m) : 0.0;
  }
  tbb::parallel_for(
      tbb::blocked_range<int>(0, film.height()), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y != rows.end(); ++y) {
          for (int x = 0; x < width; ++x) {
            const size_t j =
                static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
            PixelAccumulator out;
            for (size_t c = 0; c < chains_.size(); ++c) {
              if (!chains_[c].counters.mutations) continue;
              const dvec3 estimate = scale[c] * chains_[c].histogram[j];
              if (!std::isfinite(estimate.r + estimate.g + estimate.b)) {
                ++out.nonfinite_samples;
                continue;
              }
              for (int k = 0; k < 3; ++k) {
                out.sum[k] += estimate[k];
                out.sum_of_squares[k] += estimate[k] * estimate[k];
              }
              ++out.samples;
            }
            film.pixel(x, y) = out;
          }
        }
      });
}

nlohmann::json MetropolisLightTransport::stats() const {
  Counters c;
  uint64_t bootstrap = 0, b_samples = 0, without_light = 0;
  double b_sum = 0.0;
  for (const Chain& chain : chains_) {
    c.mutations += chain.counters.mutations;
    c.accepted += chain.counters.accepted;
    c.large_steps += chain.counters.large_steps;
    c.large_steps_accepted += chain.counters.large_steps_accepted;
    bootstrap += chain.bootstrap_samples;
    b_samples += chain.y_count;
    b_sum += chain.b();
    without_light += chain.found_light ? 0 : 1;
  }
  // p(d) for the depths up to the deepest the pilot saw light at (multiplexed kernel).
  std::vector<double> depth_probabilities;
  if (multiplexed_ && pilot_samples_)
    for (int64_t d = 0; d < depths_.pilot_depths(); ++d)
      depth_probabilities.push_back(depths_.probability(d));
  // The spread of b̂_c over the chains: the standard error of their mean b̂, which is also the
  // luminance of the film's image mean (each chain's is its b̂_c; docs/algorithms.md, "mlt").
  double b_standard_error = 0.0;
  if (chains_.size() > 1) {
    const double b_mean = b_sum / static_cast<double>(chains_.size());
    double squares = 0.0;
    for (const Chain& chain : chains_) squares += (chain.b() - b_mean) * (chain.b() - b_mean);
    b_standard_error = std::sqrt(squares / static_cast<double>(chains_.size() - 1) /
                                 static_cast<double>(chains_.size()));
  }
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
      {"bootstrap_samples", bootstrap},
      {"b_estimate", chains_.empty() ? 0.0 : b_sum / static_cast<double>(chains_.size())},
      {"b_standard_error", b_standard_error},
      {"b_samples", b_samples},
      {"chains_without_light_at_start", without_light},
      {"chains", chain_count_},
      {"strategies_per_mutation", multiplexed_ ? "one" : "all"},
      {"pilot_samples", pilot_samples_},
      {"depth_probabilities", depth_probabilities},
      {"rays_cast", r.camera_rays + r.light_rays + r.extension_rays + r.shadow_rays},
      {"camera_rays", r.camera_rays},
      {"light_rays", r.light_rays},
      {"extension_rays", r.extension_rays},
      {"shadow_rays", r.shadow_rays},
      {"peak_bytes", peak_bytes_},
  };
}

}  // namespace gibench
