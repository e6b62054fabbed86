#include "common/camera.h"

namespace gibench {

Camera::Camera(const CameraDesc& desc)
    : position_(desc.position), width_(desc.width), height_(desc.height) {
  w_ = glm::normalize(desc.direction);
  // u = w × v as in the lecture; v is then re-derived so that (u, v, w) is orthonormal even
  // when the given up vector is not perpendicular to the view direction.
  u_ = glm::normalize(glm::cross(w_, desc.up));
  v_ = glm::cross(u_, w_);
  corner_offset_ = desc.image_distance * w_ + desc.left * u_ + desc.top * v_;
  origin_ = position_ + corner_offset_;
  delta_u_ = (desc.right - desc.left) / static_cast<float>(width_);
  delta_v_ = (desc.top - desc.bottom) / static_cast<float>(height_);
}

vec3 Camera::image_plane_point(float x, float y) const {
  return origin_ + (x * delta_u_) * u_ - (y * delta_v_) * v_;
}

Ray Camera::generate_ray(float x, float y) const {
  Ray ray;
  ray.origin = position_;
  // s − C formed without C: with the camera far from the origin (|C| = 1e7, where the float
  // spacing is 1) the world-space image-plane point would round to whole units and the
  // directions with it (found by `gibench stress`, scale sweep at 1e6 and 1e7).
  ray.direction = glm::normalize(corner_offset_ + (x * delta_u_) * u_ - (y * delta_v_) * v_);
  return ray;
}

}  // namespace gibench
