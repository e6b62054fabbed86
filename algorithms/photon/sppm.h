// Stochastic progressive photon mapping (Hachisuka & Jensen, "Stochastic Progressive Photon
// Mapping", SIGGRAPH Asia 2009; building on Hachisuka, Ogaki & Jensen, "Progressive Photon
// Mapping", SIGGRAPH Asia 2008). Consistent: its error keeps falling as passes grow.
//
// | setting           | default | meaning                                                  |
// |-------------------|---------|----------------------------------------------------------|
// | photons_per_pass  | 100000  | photons emitted per pass                                 |
// | initial_radius    | 0.01    | starting gather radius, as a fraction of the scene's     |
// |                   |         | bounding-sphere radius                                   |
// | alpha             | 0.666667| fraction of new photons kept per pass (radius shrink)    |
// | max_bounces       | 64      | scattering events per photon path and camera specular    |
// |                   |         | chain; −1 = unlimited                                    |
//
// One pass (one `advance` pass):
//  1. Each pixel traces one jittered camera path through specular surfaces to a visible
//     point x (visible_point.h); emission seen on the way and one next-event estimate of
//     direct light at x are added to the pixel's direct sum L_d.
//  2. photons_per_pass photons are traced (photon_tracer.h); those that scattered at least
//     once before landing on a diffuse surface are kept (direct light is in L_d already) and
//     put in a kd-tree.
//  3. Each visible point gathers the M photons within its pixel's radius r:
//     Φ_new = β Σ f(x, ω_p, ω) Φ_p (β: camera path weight), and the pixel statistics shrink
//     (the radius reduction and flux correction of progressive photon mapping,
//     Hachisuka, Ogaki & Jensen 2008, kept per pixel):
//         N' = N + α M,   r' = r sqrt(N' / (N + M)),   τ' = (τ + Φ_new) · r'² / r²
//     A gather sphere that reaches another surface would take that surface's photons for
//     its own: a diffuse shell 4e-5 outside an emitting sphere, lit on its outside by
//     nothing, gathered the photons that landed on the emitter inside (docs/stress.md,
//     "concentric-spheres"). So each visible point measures its clearance: the distances
//     c₊ and c₋ to the nearest surface along +n and −n (two probe rays, at most r long;
//     n the geometric normal). A photon at height h = (p − x)·n is gathered only when
//     −c₋/2 ≤ h ≤ c₊/2, i.e. when it lies nearer x's tangent plane than the other surface.
//     Nothing is rejected where no surface lies within r along the normal; on a curved
//     surface the photon's own sag h ≈ d²/2R falls with r, so the estimate stays consistent.
// After n passes the pixel estimate is  L = L_d / n + τ / (n π r²)  (each pass's photon
// powers sum to the lights' power once, so τ is divided by the pass count).
//
// Film: a pass refines one per-pixel estimate rather than adding an independent sample, so
// advance overwrites each pixel's accumulator: samples = n and sum = n·L, so Film::mean is
// the current SPPM estimate. sum_of_squares holds the squares of each pass's own estimate
// (its direct sample plus its photons through that pass's radius), so Film::sample_variance
// shows how much single passes scatter; those passes are not independent (they share the
// shrinking radius and the statistics), so variance_of_mean is only a rough noise figure,
// not a confidence interval.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "algorithms/photon/photon_emission.h"
#include "algorithms/photon/visible_point.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"

namespace gibench {

class StochasticProgressivePhotonMapper final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

 private:
  struct PixelState {
    double photons = 0.0;  // N
    float radius = 0.0f;   // r
    dvec3 flux{0.0};       // τ
    dvec3 direct{0.0};     // Σ L_d over passes
    dvec3 pass_squares{0.0};
    uint64_t nonfinite = 0;
  };
  void run_pass(int width, int height);

  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  std::unique_ptr<PhotonSource> source_;
  uint64_t seed_ = 0;
  float alpha_ = 2.0f / 3.0f;
  float initial_radius_ = 0.0f;
  int64_t max_bounces_ = 64;
  uint64_t passes_done_ = 0;
  std::vector<PixelState> pixels_;
  std::vector<VisiblePoint> visible_;
  CameraRayCounters camera_counters_;
  uint64_t clearance_rays_ = 0;
  uint64_t photon_rays_ = 0, photons_emitted_ = 0, photons_stored_ = 0, photons_gathered_ = 0;
  size_t peak_map_bytes_ = 0;
};

}  // namespace gibench
