// The lecture's pinhole camera (CPSC 314, "Ray-tracing: generation of rays"):
//   u = w × v,  O = C + d·w + l·u + t·v,
//   P_ij = O + (i + 0.5)·Δu·u − (j + 0.5)·Δv·v,  Δu = (r − l)/N_x,  Δv = (t − b)/N_y,
//   R_ij(t) = C + t·(P_ij − C).
// Pixel (0, 0) is the top-left pixel of the image. Progressive rendering replaces the 0.5
// offsets by jittered sub-pixel positions in [0, 1).
#pragma once

#include "common/math.h"
#include "common/ray.h"
#include "common/scene.h"

namespace gibench {

class Camera {
 public:
  explicit Camera(const CameraDesc& desc);

  int width() const { return width_; }
  int height() const { return height_; }

  // Image-plane point for continuous pixel coordinates: (i + 0.5, j + 0.5) is the lecture's
  // P_ij; any (x, y) in [0, N_x) × [0, N_y) lies inside the image.
  vec3 image_plane_point(float x, float y) const;

  // Ray C + t·(P − C) with the direction normalised, so t measures distance.
  Ray generate_ray(float x, float y) const;
  // The same, written into `out` (every field), for a slot of a ray buffer: assigning the
  // returned Ray instead copies it through the stack, narrow stores read back by wider loads
  // that wait for them (docs/performance.md, round 8).
  void generate_ray(float x, float y, Ray& out) const;

  // Light tracing's view of the camera (Veach 1997, §10.3.4; pbrt-v4 §5.4.1). The pixel
  // value the film estimates is the mean radiance along rays through uniform points of the
  // pixel, so the camera's importance for the whole image is
  //   W_e(ω) = 1 / (A cos⁴ θ),   A = the image's area on the plane at distance 1,
  // θ the angle between ω and the view direction w, and zero outside the image; a camera ray
  // through a uniform point of the whole image has the solid-angle density
  //   p(ω) = W_e(ω) cos θ = 1 / (A cos³ θ).
  // Where `point` projects to in continuous pixel coordinates, as generate_ray's (x, y);
  // false when it lies behind the camera or outside the image.
  bool raster_position(const vec3& point, vec2& raster) const;
  // p(ω) for a unit direction leaving the camera; zero outside the image.
  float direction_pdf(const vec3& direction) const;
  // The same, with the raster position the direction projects to (one projection for
  // light tracing's splat and its density).
  float direction_pdf(const vec3& direction, vec2& raster) const;
  float importance(const vec3& direction) const;
  float image_area_at_unit_distance() const { return image_area_; }

  const vec3& position() const { return position_; }
  const vec3& u() const { return u_; }
  const vec3& v() const { return v_; }
  const vec3& w() const { return w_; }

 private:
  // raster_position for the point position() + d.
  bool raster_of_offset(const vec3& d, vec2& raster) const;

  vec3 position_, u_, v_, w_;
  vec3 origin_;         // O: the image plane's (l, t) corner
  vec3 corner_offset_;  // O − C, kept apart so ray directions never round through |C|
  float delta_u_, delta_v_;
  float image_distance_, left_, top_;
  float image_area_;  // A: the image's area on the plane at distance 1
  int width_, height_;
};

}  // namespace gibench
