// The one camera loop of the tile-based algorithms (path, whitted, photon, sppm, radiosity):
// the image's 16×16 tiles in parallel (tile_renderer.h), each tile with its own counters and
// the calling thread's scratch buffers, and the tiles' counters added in tile order once the
// loop is done.
//
// Determinism (docs/design.md, "The algorithm interface"): what a tile computes depends only
// on the tile, since every random number comes from a counter-based stream keyed by the
// pixel and the sample index (camera_samples.h), and the totals are summed in the same order
// whatever the thread count and the schedule, so even floating-point counters come out the
// same. Each counter is added exactly once, so the totals are complete for any thread count.
#pragma once

#include <tbb/enumerable_thread_specific.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/camera_samples.h"
#include "common/tile_renderer.h"

namespace gibench {

// How many tiles cover a width × height image, and which of them `tile` is: the index, in
// row order, that for_each_tile hands it out under.
inline size_t tile_count(int width, int height) {
  return static_cast<size_t>((width + kTileSize - 1) / kTileSize) *
         static_cast<size_t>((height + kTileSize - 1) / kTileSize);
}
inline size_t tile_index(const Tile& tile, int width) {
  const size_t tiles_x = static_cast<size_t>((width + kTileSize - 1) / kTileSize);
  return static_cast<size_t>(tile.y0 / kTileSize) * tiles_x +
         static_cast<size_t>(tile.x0 / kTileSize);
}

// For loops that need no per-thread buffers.
struct NoScratch {};

// total += part: Counters::add when the type has one, operator+= for a plain number.
template <class Counters>
void add_counters(Counters& total, const Counters& part) {
  if constexpr (requires { total.add(part); }) {
    total.add(part);
  } else {
    total += part;
  }
}

// Calls body(tile, counters, scratch) for every tile of a width × height image, in parallel.
// `counters` starts as Counters{} for each tile; `scratch` is the calling thread's Scratch,
// reused for each tile the thread takes, so it may hold buffers only, never anything the
// image depends on. Returns the tiles' counters added in tile order.
template <class Counters, class Scratch = NoScratch, class Body>
Counters for_each_tile_counted(int width, int height, Body&& body) {
  std::vector<Counters> per_tile(tile_count(width, height));
  tbb::enumerable_thread_specific<Scratch> scratches;
  for_each_tile(width, height, [&](const Tile& tile) {
    body(tile, per_tile[tile_index(tile, width)], scratches.local());
  });
  Counters total{};
  for (const Counters& part : per_tile) add_counters(total, part);
  return total;
}

// Which camera samples a loop takes: [first, first + count) of every pixel, each with a
// Sampler keyed by (seed, pixel, sample index, stream) (camera_samples.h).
struct CameraSampleRange {
  uint64_t seed = 0, stream = 0, first = 0, count = 1;
};

// for_each_tile_counted over camera samples: calls body(x, y, pixel, ray, sampler, counters,
// scratch) for every sample of `range` of every pixel, tile by tile, in the order of
// for_each_camera_sample. Returns the tiles' counters added in tile order.
template <class Counters, class Scratch = NoScratch, class Body>
Counters for_each_camera_sample_counted(int width, int height, const Camera& camera,
                                        const CameraSampleRange& range, Body&& body) {
  return for_each_tile_counted<Counters, Scratch>(
      width, height, [&](const Tile& tile, Counters& counters, Scratch& scratch) {
        for_each_camera_sample(tile, width, camera, range.seed, range.stream, range.first,
                               range.count,
                               [&](int x, int y, uint64_t pixel, const Ray& ray, Sampler& sampler) {
                                 body(x, y, pixel, ray, sampler, counters, scratch);
                               });
      });
}

}  // namespace gibench
