// The camera samples of one tile, shared by every tile-based algorithm (path, Whitted, the
// photon mapper, SPPM's visible points, radiosity's camera gather; tile_loop.h runs them
// over the image).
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

// Sample `sample` of pixel (x, y), pixel = y · film_width + x: its sampler, past the two
// numbers of the jitter, and the camera ray through the jittered position.
struct CameraSample {
  Sampler sampler;
  Ray ray;
};
// The jitter and the camera ray of a sample whose sampler `sampler` is fresh (no number
// drawn yet), the ray written into `ray`: the in-place form of camera_sample, for an
// algorithm that keeps the sampler and the ray in its own buffers.
inline void start_camera_sample(const Camera& camera, int x, int y, Sampler& sampler, Ray& ray) {
  const vec2 jitter = sampler.next_2d();
  camera.generate_ray(static_cast<float>(x) + jitter.x, static_cast<float>(y) + jitter.y, ray);
}
inline CameraSample camera_sample(const Camera& camera, uint64_t seed, uint64_t stream, int x,
                                  int y, uint64_t pixel, uint64_t sample) {
  CameraSample out{Sampler(seed, pixel, sample, stream), Ray{}};
  start_camera_sample(camera, x, y, out.sampler, out.ray);
  return out;
}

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
        CameraSample camera_ray = camera_sample(camera, seed, stream, x, y, pixel, s);
        body(x, y, pixel, camera_ray.ray, camera_ray.sampler);
      }
    }
  }
}

}  // namespace gibench
