#include "algorithms/photon/photon_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "algorithms/photon/photon_memory.h"
#include "common/input_error.h"

#include "common/bsdf.h"
#include "common/tile_renderer.h"

namespace gibench {

namespace {

// Photons per work item: results are kept per chunk and joined in chunk order.
constexpr uint64_t kChunk = 4096;

void trace_one(const SceneView& view, const EmittedPhoton& emitted, Sampler& sampler,
               const PhotonTraceOptions& options, std::vector<Photon>& out, uint64_t& rays) {
  Ray ray = emitted.ray;
  Color power = emitted.power;
  bool diffuse_before = false, specular_before = false;
  for (int64_t bounces = 0;; ++bounces) {
    SurfaceHit hit;
    ++rays;
    if (!view.intersect(ray, hit)) return;
    const vec3 wo = -ray.direction;  // back towards where the photon came from
    if (!is_specular(*hit.material)) {
      const PhotonPath path = diffuse_before    ? PhotonPath::Indirect
                              : specular_before ? PhotonPath::Caustic
                                                : PhotonPath::Direct;
      switch (options.storage) {
        case PhotonStorage::Global:
          out.push_back(Photon::make(hit.position, power, wo, path));
          break;
        case PhotonStorage::Caustic:
          // Only L S+ D paths belong in the caustic map, and nothing after them can.
          if (path == PhotonPath::Caustic)
            out.push_back(Photon::make(hit.position, power, wo, path));
          return;
        case PhotonStorage::Bounced:
          if (path != PhotonPath::Direct)
            out.push_back(Photon::make(hit.position, power, wo, path));
          break;
      }
    }
    if (options.max_bounces >= 0 && bounces >= options.max_bounces) return;

    const float u_lobe = sampler.next_1d();
    const vec2 u_direction = sampler.next_2d();
    BsdfSample scattered;
    if (!bsdf_sample(hit, wo, u_lobe, u_direction, scattered, TransportMode::Importance)) return;
    // Flux transport (file comment): the adjoint's weight, with no radiance scaling.
    const Color weight = scattered.weight;
    const float q = std::min(1.0f, max_component(weight));
    if (!(q > 0.0f) || !(sampler.next_1d() < q)) return;
    power *= weight / q;
    if (is_specular(*hit.material)) {
      specular_before = true;
    } else {
      diffuse_before = true;
    }
    view.spawn_ray(hit, scattered.wi, ray);
  }
}

}  // namespace

TracedPhotons trace_photons(const SceneView& view, const PhotonSource& source,
                            const PhotonTraceOptions& options) {
  const uint64_t count = source.photon_count();
  // A path may store a photon at every diffuse hit, so the map can outgrow the emitted
  // count (by 1/(1 − ρ) in a furnace): past the memory limit, tracing stops with an
  // InputError instead of the OS killing the process (photon_memory.h).
  const uint64_t storage_limit = photon_storage_limit();
  std::atomic<uint64_t> stored{0};
  const uint64_t chunks = (count + kChunk - 1) / kChunk;
  std::vector<std::vector<Photon>> per_chunk(chunks);
  std::vector<uint64_t> rays(chunks, 0);
  tbb::parallel_for(
      tbb::blocked_range<uint64_t>(0, chunks, 1), [&](const tbb::blocked_range<uint64_t>& range) {
        FlushDenormalsGuard guard;
        for (uint64_t c = range.begin(); c != range.end(); ++c) {
          const uint64_t end = std::min(count, (c + 1) * kChunk);
          for (uint64_t i = c * kChunk; i < end; ++i) {
            Sampler sampler(options.seed, i, options.pass, options.stream);
            EmittedPhoton emitted;
            if (!source.emit(i, sampler, emitted)) continue;
            trace_one(view, emitted, sampler, options, per_chunk[c], rays[c]);
          }
          const uint64_t total = stored += per_chunk[c].size();
          if (total > storage_limit)
            throw InputError("photon tracing", "",
                             "more than " + std::to_string(storage_limit) +
                                 " photons stored (each needs up to " +
                                 std::to_string(kPhotonPeakBytes) +
                                 " bytes while the map is built): more than the available "
                                 "memory; emit fewer photons or limit max_bounces");
        }
      });
  TracedPhotons out;
  out.emitted = count;
  size_t total = 0;
  for (const auto& chunk : per_chunk) total += chunk.size();
  out.photons.reserve(total);
  for (uint64_t c = 0; c < chunks; ++c) {
    out.photons.insert(out.photons.end(), per_chunk[c].begin(), per_chunk[c].end());
    out.rays += rays[c];
  }
  return out;
}

}  // namespace gibench
