#include "common/camera.h"

#include <cmath>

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
  image_distance_ = desc.image_distance;
  left_ = desc.left;
  top_ = desc.top;
  image_area_ = std::fabs((desc.right - desc.left) * (desc.top - desc.bottom)) /
                (desc.image_distance * desc.image_distance);
}

bool Camera::raster_position(const vec3& point, vec2& raster) const {
  return raster_of_offset(point - position_, raster);
}

bool Camera::raster_of_offset(const vec3& d, vec2& raster) const {
  const float along_w = glm::dot(d, w_);
  if (!(along_w > 0.0f)) return false;
  // The ray C + s·d meets the image plane (distance image_distance along w) at
  // s = image_distance / (d·w); its offsets along u and v are those of image_plane_point,
  // l + x·Δu and t − y·Δv.
  const float scale = image_distance_ / along_w;
  const float x = (glm::dot(d, u_) * scale - left_) / delta_u_;
  const float y = (top_ - glm::dot(d, v_) * scale) / delta_v_;
  if (!(x >= 0.0f && x < static_cast<float>(width_) && y >= 0.0f &&
        y < static_cast<float>(height_)))
    return false;
  raster = vec2(x, y);
  return true;
}

float Camera::direction_pdf(const vec3& direction) const {
  vec2 raster;
  return direction_pdf(direction, raster);
}

float Camera::direction_pdf(const vec3& direction, vec2& raster) const {
  if (!raster_of_offset(direction, raster)) return 0.0f;
  const float cos_theta = glm::dot(direction, w_);
  return 1.0f / (image_area_ * cos_theta * cos_theta * cos_theta);
}

float Camera::importance(const vec3& direction) const {
  const float pdf = direction_pdf(direction);
  return pdf > 0.0f ? pdf / glm::dot(direction, w_) : 0.0f;
}

vec3 Camera::image_plane_point(float x, float y) const {
  return origin_ + (x * delta_u_) * u_ - (y * delta_v_) * v_;
}

Ray Camera::generate_ray(float x, float y) const {
  Ray ray;
  generate_ray(x, y, ray);
  return ray;
}

void Camera::generate_ray(float x, float y, Ray& out) const {
  out.origin = position_;
  // s − C formed without C: with the camera far from the origin (|C| = 1e7, where the float
  // spacing is 1) the world-space image-plane point would round to whole units and the
  // directions with it (found by `gibench stress`, scale sweep at 1e6 and 1e7).
  out.direction = glm::normalize(corner_offset_ + (x * delta_u_) * u_ - (y * delta_v_) * v_);
  out.t_min = 0.0f;
  out.t_max = kInfinity;
}

}  // namespace gibench
