// The render frame: the coordinates a loaded scene is stored and rendered in
// (docs/scene-format.md, "Coordinates and precision").
//
// Geometry is single precision (Embree 3 and every algorithm work in float), and float
// spacing grows with the distance from the origin: at 1e6 it is 1/16, so a scene placed
// there, although written exactly in its file, renders with hit points, shadow-ray origins
// and patch points snapped to a 0.0625 grid. The loader therefore reads every position in
// double and stores it relative to a render origin O, subtracting in double and rounding
// once. Everything downstream — the Embree view, the ray-spawn error bounds
// (common/ray_spawn.h), the algorithms — then works with the small coordinates actually used.
//
// O is the camera position when the camera is far from the world origin compared with the
// scene's size, which is where world coordinates lose precision; otherwise it is the world
// origin itself. With O = 0 a scene loads to exactly the floats its file gives (so its
// content hash and its pinned references do not depend on this frame), and for such a scene
// the choice costs at most kCameraFarFactor's 4 bits near the camera against a
// camera-centred frame: the precision of any renderer that works in world space.
#pragma once

#include <limits>

#include "common/math.h"

namespace gibench {

// The camera is "far" when its largest |coordinate| exceeds this many times the scene's
// largest side: world coordinates near it then carry log2(16) = 4 bits less than
// camera-relative ones would.
inline constexpr double kCameraFarFactor = 16.0;

// An axis-aligned box in double, for choosing the frame before anything is rounded.
struct WorldBounds {
  dvec3 lower{std::numeric_limits<double>::infinity()};
  dvec3 upper{-std::numeric_limits<double>::infinity()};

  void add(const dvec3& p) {
    lower = glm::min(lower, p);
    upper = glm::max(upper, p);
  }
  // The cube of half-width `radius` about `centre` (a sphere's or torus's bound).
  void add(const dvec3& centre, double radius) {
    add(centre - dvec3(radius));
    add(centre + dvec3(radius));
  }
  bool empty() const { return lower.x > upper.x; }
  double largest_side() const;
};

// O for a camera at `camera` (world, double) and a scene (geometry and point lights) bounded
// by `scene`: the camera position when it is farther than kCameraFarFactor × the scene's
// largest side from the world origin (or anywhere but the origin when the scene is a point
// or empty), else the world origin.
dvec3 choose_render_origin(const dvec3& camera, const WorldBounds& scene);

}  // namespace gibench
