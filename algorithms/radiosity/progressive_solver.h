// Progressive refinement radiosity (Cohen, Chen, Wallace & Greenberg 1988, "A Progressive
// Refinement Approach to Fast Radiosity Image Generation"): instead of gathering with a
// whole form-factor matrix, the patch i with the most unshot power ΔB_i·A_i shoots it to
// every patch j,
//   ΔB_j += ρ_j ΔB_i F_ji = ρ_j ΔB_i F_ij A_i / A_j     (their eq. 5, by reciprocity),
// and its unshot radiosity ΔB_i becomes 0. Only one row of form factors is needed at a time
// (estimated by hemisphere shooting, form_factors.h) and none is stored, so memory is O(n).
// The residual Σ ΔB_i A_i (unshot power) can only fall: a shot sends ΔB_i A_i away and the
// receivers keep at most ρ_max of it, because the estimated row sums to at most 1.
//
// The ambient term (their eq. 7) estimates the light that has not been shot yet for
// display: ambient = R · Σ ΔB_i A_i / Σ A_i with R = 1 / (1 − ρ_avg), added as ρ_i·ambient.
// The sums run over the environment that exchanges light: the patches that have received
// some (from a shot or a point light). Cohen et al. assume a closed room; here every
// surface has two sides, and the outside of a closed emitting sphere emits into nothing.
// Counted in, its unshot emission would halve the term (docs/stress.md).
//
// Radiosity is tracked in two parts for the renderer's direct-lighting mode: `direct` (light
// arriving straight from an emitter or a point light) and the rest.
#pragma once

#include <vector>

#include "algorithms/radiosity/form_factors.h"
#include "algorithms/radiosity/radiosity_solver.h"

namespace gibench::radiosity {

class ProgressiveSolver final : public RadiositySolver {
 public:
  struct Options {
    uint64_t rays_per_shot = 4096;    // hemisphere rays per shooting step
    uint64_t shots_per_pass = 64;     // shooting steps per iterate()
    int point_light_samples = 16;     // shadow rays per patch and point light
    bool ambient_correction = false;  // add ρ_i·ambient to the displayed radiosity
    // Shooting stops once the residual is at most this fraction of its initial value.
    double convergence_threshold = 0.0;
    // Emitted radiosity per patch in place of the scene's (empty: the scene's). Analytic
    // tests use it to light only some patches of one sphere.
    std::vector<Color> emission;
    uint64_t seed = 0;
  };
  ProgressiveSolver(const SceneView& view, const PatchHierarchy& hierarchy,
                    const PatchLocator& locator, const Options& options);

  // Shoots `steps` times (fewer once the residual reaches the convergence threshold).
  void shoot(uint64_t steps);

  void iterate() override { shoot(options_.shots_per_pass); }
  // Unshot power Σ_i ΔB_i A_i summed over the colour channels.
  double residual() const override { return residual_; }
  // residual() before the first shot: the power emitted and reflected from point lights.
  double initial_residual() const override { return initial_residual_; }
  std::vector<Color> patch_radiosity() const override;
  std::vector<Color> patch_direct_radiosity() const override { return direct_; }
  nlohmann::json stats() const override;

  const std::vector<Color>& radiosity() const { return radiosity_; }
  const std::vector<Color>& direct_radiosity() const { return direct_; }
  // ρ_i · ambient per patch (Cohen et al. 1988, eq. 7).
  std::vector<Color> ambient_correction() const;

  uint64_t shots() const { return shots_; }
  const FormFactorCounters& counters() const { return counters_; }
  size_t bytes() const override;

 private:
  size_t next_shooter() const;

  const SceneView& view_;
  const PatchHierarchy& hierarchy_;
  const PatchLocator& locator_;
  Options options_;
  std::vector<Color> radiosity_, direct_;
  // Unshot radiosity, split by where it came from: emitted light still to be shot makes
  // direct light at its receivers, reflected light makes indirect light.
  std::vector<Color> unshot_emitted_, unshot_reflected_;
  std::vector<int32_t> ray_targets_;  // receiving patch per ray of one shot (reused)
  std::vector<uint32_t> hit_counts_;  // rays of one shot received per patch (reused, zeroed)
  std::vector<uint8_t> received_;     // 1 once a patch has received light (the ambient term)
  double initial_residual_ = 0.0;
  double residual_ = 0.0;  // kept up to date by every shot
  uint64_t shots_ = 0;
  FormFactorCounters counters_;
};

}  // namespace gibench::radiosity
