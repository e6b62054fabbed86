#include "algorithms/radiosity/coincident_surfaces.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "algorithms/radiosity/patch_hierarchy.h"

namespace gibench::radiosity {

namespace {

float largest_edge(const Surface& s) {
  float longest = 0.0f;
  for (int e = 0; e < 3; ++e)
    longest = std::max(longest, glm::length(s.corner[(e + 1) % 3] - s.corner[e]));
  return longest;
}

// How far apart two points may be and still be one point of two coincident triangles: the
// rounding of the stored floats, relative to the triangles' size and coordinates. A thin gap
// between parallel plates is far larger and keeps them apart.
float coincidence_tolerance(const Surface& a, const Surface& b) {
  float magnitude = 0.0f;
  for (const Surface* s : {&a, &b})
    for (const vec3& p : s->corner) magnitude = std::max(magnitude, max_component(glm::abs(p)));
  return 1e-5f * std::max(largest_edge(a), largest_edge(b)) + 1e-6f * magnitude;
}

bool parallel(const Surface& a, const Surface& b) {
  return std::fabs(glm::dot(a.normal, b.normal)) >= 1.0f - 1e-6f;
}

bool on_plane_of(const Surface& plane, const vec3& p, float tolerance) {
  return std::fabs(glm::dot(p - plane.corner[0], plane.normal)) <= tolerance;
}

// Coplanar triangles a and b share interior area when no edge of either separates them by
// more than `margin` (the separating-axis test in their plane, Ericson, "Real-Time Collision
// Detection", §5.2.1).
bool interiors_overlap(const Surface& a, const Surface& b, float margin) {
  const auto separated_by_an_edge_of = [margin](const Surface& t, const Surface& other) {
    for (int e = 0; e < 3; ++e) {
      const vec3 axis = glm::cross(t.corner[(e + 1) % 3] - t.corner[e], t.normal);
      const float slack = margin * glm::length(axis);
      float t_lo = kInfinity, t_hi = -kInfinity, o_lo = kInfinity, o_hi = -kInfinity;
      for (int k = 0; k < 3; ++k) {
        const float x = glm::dot(t.corner[k], axis), y = glm::dot(other.corner[k], axis);
        t_lo = std::min(t_lo, x);
        t_hi = std::max(t_hi, x);
        o_lo = std::min(o_lo, y);
        o_hi = std::max(o_hi, y);
      }
      if (t_hi <= o_lo + slack || o_hi <= t_lo + slack) return true;
    }
    return false;
  };
  return !separated_by_an_edge_of(a, b) && !separated_by_an_edge_of(b, a);
}

// p (on the plane of t, within tolerance) inside t or within `tolerance` of its edges.
bool contains(const Surface& t, const vec3& p, float tolerance) {
  if (!on_plane_of(t, p, tolerance)) return false;
  for (int e = 0; e < 3; ++e) {
    const vec3 edge = t.corner[(e + 1) % 3] - t.corner[e];
    const vec3 inward = glm::cross(t.normal, edge);  // in the plane, towards the interior
    if (glm::dot(p - t.corner[e], inward) < -tolerance * glm::length(inward)) return false;
  }
  return true;
}

}  // namespace

std::vector<std::vector<uint32_t>> find_coincident_triangles(const std::vector<Surface>& surfaces) {
  std::vector<std::vector<uint32_t>> coincident(surfaces.size());
  // Sweep and prune along x: candidates overlap in x, then in y and z.
  std::vector<uint32_t> order;
  std::vector<vec3> lo(surfaces.size()), hi(surfaces.size());
  for (uint32_t i = 0; i < surfaces.size(); ++i) {
    const Surface& s = surfaces[i];
    if (s.kind != Surface::Kind::Triangle) continue;
    lo[i] = glm::min(s.corner[0], glm::min(s.corner[1], s.corner[2]));
    hi[i] = glm::max(s.corner[0], glm::max(s.corner[1], s.corner[2]));
    order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return lo[a].x < lo[b].x; });
  for (size_t i = 0; i < order.size(); ++i) {
    const uint32_t a = order[i];
    for (size_t j = i + 1; j < order.size() && lo[order[j]].x <= hi[a].x; ++j) {
      const uint32_t b = order[j];
      if (lo[b].y > hi[a].y || lo[a].y > hi[b].y || lo[b].z > hi[a].z || lo[a].z > hi[b].z)
        continue;
      const Surface &sa = surfaces[a], &sb = surfaces[b];
      const float tolerance = coincidence_tolerance(sa, sb);
      if (!parallel(sa, sb)) continue;
      if (!on_plane_of(sa, sb.corner[0], tolerance) || !on_plane_of(sa, sb.corner[1], tolerance) ||
          !on_plane_of(sa, sb.corner[2], tolerance))
        continue;
      if (!interiors_overlap(sa, sb, tolerance)) continue;
      coincident[a].push_back(b);
      coincident[b].push_back(a);
    }
  }
  for (auto& list : coincident) std::sort(list.begin(), list.end());
  return coincident;
}

uint32_t canonical_surface(const std::vector<Surface>& surfaces,
                           const std::vector<uint32_t>& coincident, uint32_t surface,
                           const vec3& position, const std::vector<uint8_t>* unmeshed) {
  const auto meshed = [unmeshed](uint32_t s) { return !unmeshed || !(*unmeshed)[s]; };
  for (const uint32_t other : coincident) {
    if (other >= surface) break;
    if (meshed(other) && contains(surfaces[other], position,
                                  coincidence_tolerance(surfaces[surface], surfaces[other])))
      return other;
  }
  if (meshed(surface)) return surface;
  for (const uint32_t other : coincident)
    if (meshed(other)) return other;
  return surface;  // not reached: the lowest-numbered copy is always meshed
}

double own_area_fraction(const std::vector<Surface>& surfaces,
                         const std::vector<uint32_t>& coincident, uint32_t surface) {
  if (coincident.empty() || coincident.front() > surface) return 1.0;
  constexpr int kGrid = 16;
  const Surface& s = surfaces[surface];
  int own = 0, total = 0;
  // Stratified points in the unit square, folded onto the triangle (the square's upper
  // half mirrored: uniform by area).
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      float u = (static_cast<float>(i) + 0.5f) / kGrid, v = (static_cast<float>(j) + 0.5f) / kGrid;
      if (u + v > 1.0f) {
        u = 1.0f - u;
        v = 1.0f - v;
      }
      const vec3 p =
          s.corner[0] + u * (s.corner[1] - s.corner[0]) + v * (s.corner[2] - s.corner[0]);
      own += canonical_surface(surfaces, coincident, surface, p) == surface ? 1 : 0;
      ++total;
    }
  return static_cast<double>(own) / static_cast<double>(total);
}

}  // namespace gibench::radiosity
