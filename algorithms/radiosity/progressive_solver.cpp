#include "algorithms/radiosity/progressive_solver.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "common/tile_renderer.h"

namespace gibench::radiosity {

namespace {
// Random-stream ids under the run's seed (rng.h): one per independent use.
constexpr uint64_t kShootingStream = 0x5348;  // hemisphere rays of a shot

double channel_sum(const Color& c) {
  return static_cast<double>(c.r) + static_cast<double>(c.g) + static_cast<double>(c.b);
}
}  // namespace

ProgressiveSolver::ProgressiveSolver(const SceneView& view, const PatchHierarchy& hierarchy,
                                     const PatchLocator& locator, const Options& options)
    : view_(view), hierarchy_(hierarchy), locator_(locator), options_(options) {
  options_.rays_per_shot = std::max<uint64_t>(options_.rays_per_shot, 1);
  const size_t n = hierarchy.patch_count();
  radiosity_.assign(n, Color(0.0f));
  direct_.assign(n, Color(0.0f));
  unshot_emitted_.assign(n, Color(0.0f));
  unshot_reflected_.assign(n, Color(0.0f));
  received_.assign(n, 0);
  const std::vector<Color> from_points = reflected_point_light_radiosity(
      view, hierarchy, options_.point_light_samples, options_.seed, counters_);
  for (size_t p = 0; p < n; ++p) {
    const Color emitted =
        options_.emission.empty() ? hierarchy.patch_emission(p) : options_.emission.at(p);
    radiosity_[p] = emitted + from_points[p];
    direct_[p] = from_points[p];
    unshot_emitted_[p] = emitted;
    unshot_reflected_[p] = from_points[p];
    received_[p] = is_black(from_points[p]) ? 0 : 1;
  }
  for (size_t p = 0; p < n; ++p)
    initial_residual_ += channel_sum(unshot_emitted_[p] + unshot_reflected_[p]) *
                         static_cast<double>(hierarchy_.patch_area(p));
  residual_ = initial_residual_;
}

size_t ProgressiveSolver::next_shooter() const {
  size_t best = 0;
  double best_power = -1.0;
  for (size_t p = 0; p < radiosity_.size(); ++p) {
    const double power = channel_sum(unshot_emitted_[p] + unshot_reflected_[p]) *
                         static_cast<double>(hierarchy_.patch_area(p));
    if (power > best_power) {
      best_power = power;
      best = p;
    }
  }
  return best;
}

void ProgressiveSolver::shoot(uint64_t steps) {
  ray_targets_.resize(options_.rays_per_shot);
  hit_counts_.assign(radiosity_.size(), 0);
  const double stop = options_.convergence_threshold * initial_residual_;
  for (uint64_t step = 0; step < steps && !radiosity_.empty() && residual_ > stop; ++step) {
    const size_t shooter = next_shooter();
    const Color emitted = unshot_emitted_[shooter], reflected = unshot_reflected_[shooter];
    const double shot_power =
        channel_sum(emitted + reflected) * static_cast<double>(hierarchy_.patch_area(shooter));
    if (shot_power <= 0.0) break;
    unshot_emitted_[shooter] = Color(0.0f);
    unshot_reflected_[shooter] = Color(0.0f);
    const Element& from = hierarchy_.patch(shooter);
    const uint64_t shot = shots_;
    // Every ray has its own random stream (shot, ray), so the row estimate does not depend
    // on how TBB splits the rays over threads. Each chunk counts its rays in counters of
    // its own and adds them once: one shared atomic incremented per ray by every thread
    // bounced its cache line between the cores and held two threads to 1.5× one.
    tbb::parallel_for(
        tbb::blocked_range<uint64_t>(0, options_.rays_per_shot, 256),
        [&](const tbb::blocked_range<uint64_t>& r) {
          FlushDenormalsGuard guard;
          FormFactorCounters chunk;
          for (uint64_t ray = r.begin(); ray != r.end(); ++ray) {
            Sampler sampler(options_.seed, shot, ray, kShootingStream);
            const vec2 a = sampler.next_2d(), b = sampler.next_2d();
            ray_targets_[ray] =
                shoot_hemisphere_ray(view_, hierarchy_, locator_, from, vec4(a, b), chunk).patch;
          }
          counters_.rays.fetch_add(chunk.rays.load(std::memory_order_relaxed),
                                   std::memory_order_relaxed);
          counters_.unlocated_hits.fetch_add(chunk.unlocated_hits.load(std::memory_order_relaxed),
                                             std::memory_order_relaxed);
        });
    // Each ray carries 1/N of the shooter's power: ΔB_j += ρ_j ΔB_i (A_i / A_j) / N per hit,
    // the hit-count estimate of F_ij A_i / A_j = F_ji (Cohen et al. 1988, eq. 5). The hits
    // are counted first and each receiver updated once: adding one ray's share at a time
    // was a serial 11 ns per ray, 3% of a shot's time beside the parallel rays.
    for (int32_t target : ray_targets_)
      if (target >= 0) ++hit_counts_[static_cast<size_t>(target)];
    const float per_ray =
        hierarchy_.patch_area(shooter) / static_cast<float>(options_.rays_per_shot);
    double kept_power = 0.0;
    for (size_t j = 0; j < hit_counts_.size(); ++j) {
      if (hit_counts_[j] == 0) continue;
      const float share = static_cast<float>(hit_counts_[j]) * per_ray;
      hit_counts_[j] = 0;
      const Color gain = hierarchy_.patch_albedo(j) * (share / hierarchy_.patch_area(j));
      const Color received = gain * (emitted + reflected);
      radiosity_[j] += received;
      direct_[j] += gain * emitted;
      unshot_reflected_[j] += received;
      received_[j] = 1;
      kept_power += channel_sum(received) * static_cast<double>(hierarchy_.patch_area(j));
    }
    residual_ += kept_power - shot_power;
    ++shots_;
  }
}

std::vector<Color> ProgressiveSolver::ambient_correction() const {
  // Cohen et al. average over the whole environment. Here every surface has two sides, and
  // a side no light has reached (the outside of a closed room, the outside of an emitting
  // sphere, whose emission leaves into nothing) is not part of the environment the unshot
  // light will spread over: only patches that have received light count, and only they get
  // the term (progressive_solver.h).
  dvec3 unshot(0.0), reflectance(0.0);
  double area = 0.0;
  for (size_t p = 0; p < radiosity_.size(); ++p) {
    if (!received_[p]) continue;
    const double a = static_cast<double>(hierarchy_.patch_area(p));
    unshot += a * dvec3(unshot_emitted_[p] + unshot_reflected_[p]);
    reflectance += a * dvec3(hierarchy_.patch_albedo(p));
    area += a;
  }
  std::vector<Color> out(radiosity_.size(), Color(0.0f));
  if (area <= 0.0) return out;
  // R = 1/(1 − ρ_avg) sums the interreflections of the not-yet-shot light (eq. 7). A scene of
  // albedo 1 has no finite R; the ambient term is then left out rather than made up.
  const dvec3 one_minus_reflectance = dvec3(1.0) - reflectance / area;
  if (glm::any(glm::lessThanEqual(one_minus_reflectance, dvec3(0.0)))) return out;
  const dvec3 ambient = (unshot / area) / one_minus_reflectance;
  for (size_t p = 0; p < out.size(); ++p)
    if (received_[p]) out[p] = hierarchy_.patch_albedo(p) * Color(ambient);
  return out;
}

std::vector<Color> ProgressiveSolver::patch_radiosity() const {
  if (!options_.ambient_correction) return radiosity_;
  std::vector<Color> out = ambient_correction();
  for (size_t p = 0; p < out.size(); ++p) out[p] += radiosity_[p];
  return out;
}

nlohmann::json ProgressiveSolver::stats() const {
  return {{"shots", shots_},
          {"rays_per_shot", options_.rays_per_shot},
          {"shots_per_pass", options_.shots_per_pass},
          {"form_factor_rays", counters_.rays.load()},
          {"unlocated_hits", counters_.unlocated_hits.load()},
          {"ambient_correction", options_.ambient_correction}};
}

size_t ProgressiveSolver::bytes() const {
  return (radiosity_.capacity() + direct_.capacity() + unshot_emitted_.capacity() +
          unshot_reflected_.capacity()) *
             sizeof(Color) +
         ray_targets_.capacity() * sizeof(int32_t) + hit_counts_.capacity() * sizeof(uint32_t) +
         received_.capacity();
}

}  // namespace gibench::radiosity
