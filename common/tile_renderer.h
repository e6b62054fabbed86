// Parallel image loops: the image is cut into 16×16 tiles that TBB hands to worker threads.
// A pixel belongs to exactly one tile, so per-pixel film updates need no locks, and with
// counter-based random numbers (rng.h) the result does not depend on the thread count.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace gibench {

struct Tile {
  int x0, y0, x1, y1;  // half-open pixel ranges [x0, x1) × [y0, y1)
};

inline constexpr int kTileSize = 16;

// Sets flush-to-zero and denormals-are-zero for the guard's lifetime, as Embree recommends
// for rendering threads, and restores the previous mode after.
class FlushDenormalsGuard {
 public:
  FlushDenormalsGuard();
  ~FlushDenormalsGuard();
  FlushDenormalsGuard(const FlushDenormalsGuard&) = delete;
  FlushDenormalsGuard& operator=(const FlushDenormalsGuard&) = delete;

 private:
  unsigned saved_;
};

template <class TileBody>
void for_each_tile(int width, int height, TileBody&& body) {
  const int tiles_x = (width + kTileSize - 1) / kTileSize;
  const int tiles_y = (height + kTileSize - 1) / kTileSize;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
                    [&](const tbb::blocked_range<int>& range) {
                      FlushDenormalsGuard guard;
                      for (int t = range.begin(); t != range.end(); ++t) {
                        const int tx = t % tiles_x, ty = t / tiles_x;
                        Tile tile{tx * kTileSize, ty * kTileSize, 0, 0};
                        tile.x1 = std::min(tile.x0 + kTileSize, width);
                        tile.y1 = std::min(tile.y0 + kTileSize, height);
                        body(tile);
                      }
                    });
}

}  // namespace gibench
