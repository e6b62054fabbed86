// Radiosity for diffuse scenes: mesh every surface into patches, solve for the patches'
// radiosity B (progressive refinement, Cohen et al. 1988, or hierarchical radiosity,
// Hanrahan, Salzman & Aupperle 1991), and render it: a camera ray returns the exitant
// radiance B/π of the Lambertian patch it hits.
//
// | setting              | default     | meaning                                            |
// |----------------------|-------------|----------------------------------------------------|
// | solver               | progressive | progressive (shooting) or hierarchical (links)     |
// | patches              | 256         | target patches per surface side (area-based split) |
// | samples_per_pair     | 4           | progressive: hemisphere rays per shot = this × the |
// |                      |             | patch count; hierarchical: point pairs per link    |
// | shots_per_pass       | 64          | progressive: shooting steps per pass               |
// | refinement_epsilon   | 0.05        | hierarchical: link when B·F·A < ε · mean patch power|
// | convergence_threshold| 1e-3        | the solver stops once residual ≤ this × initial   |
// | ambient_correction   | false       | progressive: add Cohen's ambient term for display  |
// | display              | flat        | flat (patch B) or interpolated (B at vertices)     |
// | direct_lighting      | false       | per-pixel direct light (light sampling) + the     |
// |                      |             | patches' indirect radiosity                        |
// | point_light_samples  | 16          | shadow rays per patch and point light              |
//
// Each `advance` pass runs one pass of solver work (a batch of shots or one iteration) and
// takes one more jittered camera sample per pixel. Film::mean is always the image of the
// current solution: while the solution still changes, each pixel's samples are kept (hit
// patch, position in it, the solution-independent part) and re-shaded after every pass;
// once it has converged they are released and later passes only add samples.
// Point lights are shot directly to the patches (a shadow-ray average per patch).
#pragma once

#include <memory>
#include <optional>

#include "algorithms/radiosity/patch_hierarchy.h"
#include "algorithms/radiosity/patch_locator.h"
#include "algorithms/radiosity/radiosity_solver.h"
#include "common/algorithm.h"
#include "common/camera.h"
#include "common/lights.h"

namespace gibench {

class Radiosity final : public Algorithm {
 public:
  static AlgorithmInfo info();

  void prepare(const SceneView& view, const Settings& settings, uint64_t seed) override;
  void advance(Film& film, int passes) override;
  nlohmann::json stats() const override;

  // For tests: the mesh and the solution per patch.
  const radiosity::PatchHierarchy& hierarchy() const { return *hierarchy_; }
  const radiosity::RadiositySolver& solver() const { return *solver_; }

 private:
  // One camera sample: what does not depend on the solution, and where it hit.
  struct SampleRecord {
    int32_t patch = -1;
    vec2 local{0.0f};
    Color fixed{0.0f};  // radiance that is not B/π: direct light and Le in direct mode
  };
  // What the camera gather counts, per tile (tile_loop.h).
  struct CameraCounters {
    uint64_t shadow_rays = 0;     // traced: none for escaped rays or failed light samples
    uint64_t unlocated_hits = 0;  // hits no patch was found for; must stay 0
    void add(const CameraCounters& o) {
      shadow_rays += o.shadow_rays;
      unlocated_hits += o.unlocated_hits;
    }
  };
  // `ray` and `sampler` are the camera sample's (camera_samples.h).
  SampleRecord take_sample(const Ray& ray, Sampler& sampler, CameraCounters& counters) const;
  // Radiance of a record under the current solution (patch or vertex values).
  Color shade(const SampleRecord& record) const;
  void update_display_values();
  bool solution_converged() const;

  const SceneView* view_ = nullptr;
  std::optional<Camera> camera_;
  std::unique_ptr<LightSampler> lights_;
  std::unique_ptr<radiosity::PatchHierarchy> hierarchy_;
  std::unique_ptr<radiosity::PatchLocator> locator_;
  std::unique_ptr<radiosity::RadiositySolver> solver_;
  uint64_t seed_ = 0;
  std::string solver_name_, display_;
  bool interpolate_ = false, direct_lighting_ = false;
  double convergence_threshold_ = 1e-3;

  std::vector<Color> display_values_;  // per patch, or per vertex when interpolating
  // While the solution changes: records_[sample][pixel], every kept sample of every pixel.
  std::vector<std::unique_ptr<SampleRecord[]>> records_;
  bool keeping_records_ = true;
  uint64_t passes_done_ = 0;
  std::vector<double> residual_history_;  // relative residual after each pass
  uint64_t camera_rays_ = 0;
  CameraCounters camera_counters_;
  size_t peak_record_bytes_ = 0;
};

}  // namespace gibench
