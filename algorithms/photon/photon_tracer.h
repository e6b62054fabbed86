// Photon tracing (Jensen 2001, ch. 5): photons leave the lights (photon_emission.h),
// follow specular surfaces as the material scatters them, are stored at every diffuse
// surface they reach, and go on from there by Russian roulette on the albedo.
//
// Photons carry flux, not radiance, so they scatter with TransportMode::Importance
// (common/bsdf.h): refraction splits a photon's power by Fresnel but never scales it by η²
// (Veach 1997, §5.2), and shading normals carry the adjoint's factor (Veach 1997, §5.3).
// Since bsdf_sample picks each dielectric lobe with its Fresnel probability, a photon
// crossing glass keeps its power.
// Russian roulette continues with q = min(1, max channel of the scattering weight) and
// divides by q (Arvo & Kirk 1990): unbiased, and the stored powers stay near their emitted
// value instead of decaying (Jensen 2001, ch. 5).
//
// Photon i of a pass draws only from Sampler(seed, i, pass, stream), and traced photons are
// stored in photon order, so the maps are identical for any thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "algorithms/photon/photon.h"
#include "algorithms/photon/photon_emission.h"
#include "common/accel.h"

namespace gibench {

enum class PhotonStorage {
  Global,   // every diffuse hit, tagged with its PhotonPath (the global map)
  Caustic,  // only light → specular+ → diffuse hits; the path ends there (the caustic map)
  Bounced,  // every diffuse hit except the first when it is direct (SPPM: direct light
            // comes from next-event estimation at the visible points)
};

struct PhotonTraceOptions {
  PhotonStorage storage = PhotonStorage::Global;
  int64_t max_bounces = 64;  // scattering events per photon path; -1 = unlimited
  uint64_t seed = 0, pass = 0, stream = 1;
};

struct TracedPhotons {
  std::vector<Photon> photons;
  uint64_t emitted = 0;
  uint64_t rays = 0;
};

TracedPhotons trace_photons(const SceneView& view, const PhotonSource& source,
                            const PhotonTraceOptions& options);

}  // namespace gibench
