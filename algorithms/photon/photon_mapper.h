// Classic two-pass photon mapping (Jensen, "Global Illumination Using Photon Maps", EGWR
// 1996; Jensen, "Realistic Image Synthesis Using Photon Mapping", 2001, ch. 9).
//
// | setting         | default | meaning                                                    |
// |-----------------|---------|------------------------------------------------------------|
// | global_photons  | 200000  | photons emitted for the global map (every diffuse hit)     |
// | caustic_photons | 200000  | photons emitted for the caustic map (L S+ D hits only)     |
// | k               | 50      | photons per radiance estimate (k nearest)                  |
// | max_radius      | 0.05    | largest estimate radius, as a fraction of the scene's      |
// |                 |         | bounding-sphere radius (so it does not depend on units)    |
// | filter          | cone    | density-estimation kernel: cone (κ = 1) or box             |
// | gather_rays     | 8       | final-gather rays per camera sample for indirect diffuse;  |
// |                 |         | 0 = read the global map directly at the first diffuse hit  |
// | max_bounces     | 64      | scattering events per photon path and per camera specular  |
// |                 |         | chain; −1 = unlimited (Russian roulette ends photon paths) |
//
// Pass 1 (`prepare`, timed): photons from the lights in proportion to their power
// (photon_emission.h) are traced into two maps (photon_tracer.h), each a kd-tree
// (photon_map.h). Pass 2 (`advance`, one sample per pixel per pass): a camera path follows
// specular surfaces to its first diffuse hit x (visible_point.h), where the light leaving x
// is split as in Jensen 2001, ch. 9:
//   L = L_e (seen along the specular chain) + L_direct (next-event estimation, as the path
//       tracer) + L_caustic (caustic-map estimate at x) + L_indirect
//   L_indirect: gather_rays > 0 — final gathering: cosine-distributed rays from x, through
//       specular surfaces, read the global map (all paths) where they land; emission they
//       hit is left out, since L_direct and L_caustic hold it. gather_rays = 0 — the global
//       map at x, counting only photons that had a diffuse bounce (direct and caustic
//       photons would count twice).
// The answer is biased (density estimation blurs): its error curve flattens as samples
// grow, which is what the benchmark measures. Deterministic for a seed.
#pragma once

#include <memory>
#include <optional>

#include "algorithms/photon/photon_map.h"
#include "algorithms/photon/visible_point.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"

namespace gibench {

class PhotonMapper final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

  // The maps built by prepare (for tests and benchmarks).
  const PhotonMap& global_map() const { return *global_; }
  const PhotonMap& caustic_map() const { return *caustic_; }
  const EstimateSettings& estimate_settings() const { return estimate_; }

 private:
  struct Counters {
    CameraRayCounters camera, gather;
    uint64_t estimates = 0;
    void add(const Counters& o) {
      camera.add(o.camera);
      gather.add(o.gather);
      estimates += o.estimates;
    }
  };
  Color radiance(const Ray& ray, Sampler& sampler, NearestScratch& scratch,
                 Counters& counters) const;
  Color final_gather(const VisiblePoint& vp, Sampler& sampler, NearestScratch& scratch,
                     Counters& counters) const;

  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  std::unique_ptr<PhotonMap> global_, caustic_;
  EstimateSettings estimate_;
  uint64_t seed_ = 0;
  int64_t gather_rays_ = 8;
  int64_t max_bounces_ = 64;
  uint64_t passes_done_ = 0;
  uint64_t global_emitted_ = 0, caustic_emitted_ = 0, photon_rays_ = 0;
  double trace_seconds_ = 0.0, build_seconds_ = 0.0;
  Counters totals_;
};

}  // namespace gibench
