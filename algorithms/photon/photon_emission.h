// Photon emission: every light sends photons in proportion to its power, and the photons of
// one light carry that light's power split evenly, so their powers sum exactly to it
// (Jensen 2001, ch. 5).
//
// A light with power Φ_l (mean over channels, as the light sampler measures it) out of the
// total Φ gets n_l = max(1, round(N Φ_l / Φ)) of the N photons asked for — at least one,
// so no light is dropped — and each of its photons carries Φ_l / n_l (per channel). The
// photons of a pass are numbered 0 … total − 1, light by light, so photon i's light and its
// random stream depend only on i.
//
// Each photon's ray comes from the shared emission sampler (common/light_emission.h):
//   area light (triangle, sphere): Φ = π A L, doubled when two-sided
//   point light: Φ = 4π I
//   directional light: Φ = π R² E over the disc of the scene's bounding radius R — the
//     same disc the light sampler uses for selection (lights.cpp)
// The photon carries Φ_l / n_l rather than the sample's L |cos θ| / (p_A p_ω), which is the
// same in expectation; the even split makes the photons of one light sum exactly to Φ_l.
#pragma once

#include <cstdint>
#include <vector>

#include "common/accel.h"
#include "common/ray.h"
#include "common/rng.h"

namespace gibench {

struct EmittedPhoton {
  Ray ray;
  Color power{0.0f};
};

class PhotonSource {
 public:
  PhotonSource(const SceneView& view, uint64_t photons_requested);

  uint64_t photon_count() const { return first_photon_.empty() ? 0 : first_photon_.back(); }
  size_t light_count() const { return lights_.size(); }
  Color light_power(size_t light) const { return lights_[light].power; }
  uint64_t photons_of_light(size_t light) const {
    return first_photon_[light + 1] - first_photon_[light];
  }
  size_t light_of_photon(uint64_t photon) const;

  // Photon `photon` (in [0, photon_count())), drawing from `sampler`; false when the light
  // cannot emit it (degenerate geometry).
  bool emit(uint64_t photon, Sampler& sampler, EmittedPhoton& out) const;

 private:
  enum class Kind { Emitter, Point, Directional };
  struct Light {
    Kind kind;
    size_t index;
    Color power;  // total Φ per channel
  };
  const SceneView& view_;
  std::vector<Light> lights_;
  std::vector<uint64_t> first_photon_;  // light l owns [first_photon_[l], first_photon_[l+1])
};

}  // namespace gibench
