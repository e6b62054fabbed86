// A photon map: photons in a kd-tree (nanoflann, Blanco & Rai 2014) with the two queries
// photon mapping needs — the k nearest photons within a maximum radius (Jensen 2001, ch. 6)
// and every photon within a fixed radius (SPPM's gather, Hachisuka & Jensen 2009) — and
// the radiance estimate built on the first.
//
// Radiance estimate (Jensen 2001, ch. 7), with the k nearest photons p inside the disc of
// radius r around x:
//     L(x, ω) ≈ Σ_p f(x, ω_p, ω) Φ_p w_p / (c π r²)
// where r is the distance to the k-th photon, or the maximum radius when fewer than k lie
// inside it (that whole disc was searched, so its area is the right denominator).
// Filter kernels (Jensen 2001, ch. 7):
//   box:  w_p = 1,                      c = 1
//   cone: w_p = 1 − d_p / (κ r), κ = 1, c = 1 − 2/(3κ) = 1/3   (sharpens caustics)
// No cosine appears: the photons' density per unit area already is the irradiance, which
// holds cos θ. Photons arriving from the other side of the surface than ω get f = 0
// (bsdf_evaluate checks both sides), so light on the back of a wall does not leak through.
// With shading normals each photon carries |ω_p·n_s| / |ω_p·n_g|: its density is
// irradiance on the geometric surface, while the reflection integral uses the shading
// cosine (Veach 1997, §5.3).
#pragma once

#include <memory>
#include <type_traits>
#include <vector>

#include "algorithms/photon/photon.h"
#include "common/accel.h"

namespace gibench {

enum class PhotonFilter { Box, Cone };

struct EstimateSettings {
  size_t k = 50;
  float max_radius = 1.0f;
  PhotonFilter filter = PhotonFilter::Cone;
  uint32_t paths = kAllPhotonPaths;  // which PhotonPath kinds count
};

// Per-thread working memory of kNN queries, reused across calls.
struct NearestScratch {
  std::vector<uint32_t> index;
  std::vector<float> distance2;
};

class PhotonMap {
 public:
  explicit PhotonMap(std::vector<Photon> photons);  // builds the tree
  ~PhotonMap();
  PhotonMap(const PhotonMap&) = delete;
  PhotonMap& operator=(const PhotonMap&) = delete;

  size_t size() const { return photons_.size(); }
  const std::vector<Photon>& photons() const { return photons_; }
  // Bytes of the photons plus the tree's nodes and index array.
  size_t bytes() const;

  // The k nearest photons within max_radius of p into scratch, as a max-heap on distance
  // (scratch.distance2[0] is the farthest of them); returns how many were found.
  size_t nearest(const vec3& p, size_t k, float max_radius, NearestScratch& scratch) const;

  // Calls visit(photon, distance²) for every photon strictly within `radius` of p.
  template <class Visit>
  void for_each_within(const vec3& p, float radius, Visit&& visit) const;

  // Reflected radiance at `hit` towards wo from the photons (formula in the file comment).
  Color radiance_estimate(const SurfaceHit& hit, const vec3& wo, const EstimateSettings& settings,
                          NearestScratch& scratch) const;

 private:
  struct Tree;
  void for_each_within_impl(const vec3& p, float radius, void (*visit)(void*, const Photon&, float),
                            void* context) const;
  std::vector<Photon> photons_;
  std::unique_ptr<Tree> tree_;
};

// Weight of a photon arriving from wi in a reflected-radiance sum at hit (seen from wo):
// f(wo, wi) · |wi·n_s| / |wi·n_g|; zero from the back side.
Color photon_reflection_weight(const SurfaceHit& hit, const vec3& wo, const vec3& wi);

template <class Visit>
void PhotonMap::for_each_within(const vec3& p, float radius, Visit&& visit) const {
  for_each_within_impl(
      p, radius,
      [](void* context, const Photon& photon, float distance2) {
        (*static_cast<std::remove_reference_t<Visit>*>(context))(photon, distance2);
      },
      &visit);
}

}  // namespace gibench
