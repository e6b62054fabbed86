#include "common/ggx.h"

#include <limits>

namespace gibench::ggx {

float distribution(const vec3& h, float alpha) {
  if (!(h.z > 0.0f)) return 0.0f;
  // cos⁴θ (1 + tan²θ/α²)² = (cos²θ + sin²θ/α²)², written without the tangent so that it
  // stays finite at the pole and near the horizon.
  const float alpha2 = alpha * alpha;
  const float term = h.z * h.z + (h.x * h.x + h.y * h.y) / alpha2;
  return 1.0f / (kPi * alpha2 * term * term);
}

float smith_lambda(const vec3& w, float alpha) {
  const float cos2 = w.z * w.z;
  if (!(cos2 > 0.0f)) return std::numeric_limits<float>::infinity();
  const float tan2 = std::fmax(0.0f, w.x * w.x + w.y * w.y) / cos2;
  return 0.5f * (std::sqrt(1.0f + alpha * alpha * tan2) - 1.0f);
}

float masking(const vec3& w, float alpha) {
  return 1.0f / (1.0f + smith_lambda(w, alpha));
}

float masking_shadowing(const vec3& wo, const vec3& wi, float alpha) {
  return 1.0f / (1.0f + smith_lambda(wo, alpha) + smith_lambda(wi, alpha));
}

float visible_normal_pdf(const vec3& wo, const vec3& h, float alpha) {
  const float cos_o = glm::dot(wo, h);
  if (!(cos_o > 0.0f) || !(wo.z > 0.0f)) return 0.0f;
  return masking(wo, alpha) * cos_o * distribution(h, alpha) / wo.z;
}

vec3 sample_visible_normal(const vec3& wo, float alpha, vec2 u) {
  // The view direction in the stretched configuration, where the distribution is that of
  // α = 1: the visible normals are then those of a hemisphere seen from v.
  const vec3 v = glm::normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
  // An orthonormal basis (t1, t2, v); t1 is horizontal so the disk's lower half is along t2.
  const float length2 = v.x * v.x + v.y * v.y;
  const vec3 t1 =
      length2 > 0.0f ? vec3(-v.y, v.x, 0.0f) / std::sqrt(length2) : vec3(1.0f, 0.0f, 0.0f);
  const vec3 t2 = glm::cross(v, t1);
  // A uniform point on the unit disk, its t2 coordinate warped onto the visible part of the
  // projected hemisphere: the half disk towards v keeps its full height, the far half is
  // squashed by v.z (Heitz 2018, §4, fig. 4).
  const float r = std::sqrt(u.x);
  const float phi = 2.0f * kPi * u.y;
  const float p1 = r * std::cos(phi);
  float p2 = r * std::sin(phi);
  const float s = 0.5f * (1.0f + v.z);
  p2 = (1.0f - s) * std::sqrt(std::fmax(0.0f, 1.0f - p1 * p1)) + s * p2;
  // Back onto the hemisphere, then unstretched.
  const vec3 n = p1 * t1 + p2 * t2 + std::sqrt(std::fmax(0.0f, 1.0f - p1 * p1 - p2 * p2)) * v;
  return glm::normalize(vec3(alpha * n.x, alpha * n.y, std::fmax(0.0f, n.z)));
}

}  // namespace gibench::ggx
