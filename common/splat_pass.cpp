#include "common/splat_pass.h"

namespace gibench {

SplatPass::SplatPass(int width, int height)
    : width_(width),
      height_(height),
      tiles_x_((width + kTileSize - 1) / kTileSize),
      own_(static_cast<size_t>(width) * static_cast<size_t>(height), Color(0.0f)),
      tile_splats_(static_cast<size_t>(tiles_x_) *
                   static_cast<size_t>((height + kTileSize - 1) / kTileSize)) {}

void SplatPass::begin() {
  std::fill(own_.begin(), own_.end(), Color(0.0f));
  for (auto& list : tile_splats_) list.clear();
}

void SplatPass::splat(const Tile& tile, int x, int y, const Color& value) {
  const size_t t = static_cast<size_t>(tile.y0 / kTileSize) * static_cast<size_t>(tiles_x_) +
                   static_cast<size_t>(tile.x0 / kTileSize);
  tile_splats_[t].push_back({static_cast<uint32_t>(index(x, y)), value});
}

void SplatPass::finish(Film& film) {
  for (const auto& list : tile_splats_)
    for (const Splat& s : list) own_[s.pixel] += s.value;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) film.add_sample(x, y, own_[index(x, y)]);
}

uint64_t SplatPass::splats_this_pass() const {
  uint64_t n = 0;
  for (const auto& list : tile_splats_) n += list.size();
  return n;
}

}  // namespace gibench
