#include "common/splat_pass.h"

#include "common/tile_loop.h"

namespace gibench {

SplatPass::SplatPass(int width, int height, size_t lists)
    : width_(width),
      height_(height),
      own_(static_cast<size_t>(width) * static_cast<size_t>(height), Color(0.0f)),
      lists_(lists) {}

size_t SplatPass::tile_lists(int width, int height) {
  return tile_count(width, height);
}

size_t SplatPass::tile_list(const Tile& tile, int width) {
  return tile_index(tile, width);
}

void SplatPass::begin() {
  std::fill(own_.begin(), own_.end(), Color(0.0f));
  for (auto& list : lists_) list.clear();
}

void SplatPass::splat(size_t list, int x, int y, const Color& value) {
  lists_[list].push_back({static_cast<uint32_t>(index(x, y)), value});
}

void SplatPass::finish(Film& film) {
  for (const auto& list : lists_)
    for (const Splat& s : list) own_[s.pixel] += s.value;
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) film.add_sample(x, y, own_[index(x, y)]);
}

uint64_t SplatPass::splats_this_pass() const {
  uint64_t n = 0;
  for (const auto& list : lists_) n += list.size();
  return n;
}

size_t SplatPass::bytes() const {
  size_t n = own_.capacity() * sizeof(Color) + lists_.capacity() * sizeof(lists_[0]);
  for (const auto& list : lists_) n += list.capacity() * sizeof(Splat);
  return n;
}

}  // namespace gibench
