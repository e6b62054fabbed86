// Film splats: contributions that land on a pixel other than the one whose sample made them
// (light tracing connects light paths to the camera and adds to whatever pixel they project
// to; Veach 1997, §10.3.4).
//
// The film keeps, per pixel, the sum and sum of squares of independent samples, so that every
// image has an honest per-pixel variance (film.h). Splats from many paths to one pixel are
// not such samples, so they are collected per pass: during a pass each pixel has its own
// value (the camera sample that started there) and receives the splats of every path of the
// pass; when the pass ends, own value plus splats go to the film as that pixel's one sample
// of the pass. Passes draw fresh paths and share nothing, so a pixel's pass values are
// independent and identically distributed, and the film's sample variance over passes is
// the variance of a batch mean — honest, although splats make neighbouring pixels of one
// pass correlated. An algorithm using this therefore adds exactly one sample per pixel per
// pass.
//
// Each unit of work (an image tile, a Markov chain) records its splats in its own list, and
// the lists are added in list order when the pass ends, so the image does not depend on how
// threads took the work.
#pragma once

#include <cstdint>
#include <vector>

#include "common/film.h"
#include "common/math.h"
#include "common/tile_renderer.h"

namespace gibench {

class SplatPass {
 public:
  // `lists`: one per unit of work; tile_lists(width, height) for a loop over tiles.
  SplatPass(int width, int height, size_t lists);
  static size_t tile_lists(int width, int height);
  // The list of `tile` in an image `width` pixels wide.
  static size_t tile_list(const Tile& tile, int width);

  // Clears every pixel's own value and every tile's splats.
  void begin();
  // The pixel's own value of this pass; only the thread holding the pixel's tile writes it.
  Color& own(int x, int y) { return own_[index(x, y)]; }
  // Adds `value` to pixel (x, y), recorded in list `list` (the calling thread's unit of
  // work, which alone writes that list).
  void splat(size_t list, int x, int y, const Color& value);
  // Adds every pixel's own value plus its splats, summed in list order, to `film` as one
  // sample.
  void finish(Film& film);

  uint64_t splats_this_pass() const;
  // Heap bytes held: the own-value image and the splat lists at their current capacity (lists
  // keep their capacity across begin(), so after a pass this is the peak so far).
  size_t bytes() const;

 private:
  struct Splat {
    uint32_t pixel;
    Color value;
  };
  size_t index(int x, int y) const {
    return static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x);
  }
  int width_, height_;
  std::vector<Color> own_;
  std::vector<std::vector<Splat>> lists_;
};

}  // namespace gibench
