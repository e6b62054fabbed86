// The camera samples of one tile, shared by the algorithms that trace each sample on its own
// (Whitted, the photon mapper's final gather, SPPM's visible points).
//
// Pixel by pixel in row order, and within a pixel sample index by sample index, each sample
// gets a Sampler keyed by (seed, pixel, sample index, stream) (rng.h), whose first two
// numbers jitter the position inside the pixel, and the camera ray through that position
// (camera.h). The rest of the sampler's numbers belong to the algorithm, so an image does
// not depend on which thread takes which tile.
#pragma once

#include <cstdint>

#include "common/camera.h"
#include "common/rng.h"
#include "common/tile_renderer.h"

namespace gibench {

// Calls body(x, y, pixel, ray, sampler) for the samples [first, first + count) of every
// pixel of `tile`, where pixel = y · film_width + x.
template <class SampleBody>
void for_each_camera_sample(const Tile& tile, int film_width, const Camera& camera, uint64_t seed,
                            uint64_t stream, uint64_t first, uint64_t count, SampleBody&& body) {
  const uint64_t width = static_cast<uint64_t>(film_width);
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x = tile.x0; x < tile.x1; ++x) {
      const uint64_t pixel = static_cast<uint64_t>(y) * width + static_cast<uint64_t>(x);
      for (uint64_t s = first; s < first + count; ++s) {
        Sampler sampler(seed, pixel, s, stream);
        const vec2 jitter = sampler.next_2d();
        const Ray ray =
            camera.generate_ray(static_cast<float>(x) + jitter.x, static_cast<float>(y) + jitter.y);
        body(x, y, pixel, ray, sampler);
      }
    }
  }
}

}  // namespace gibench
