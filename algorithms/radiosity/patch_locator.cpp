#include "algorithms/radiosity/patch_locator.h"

#include <cmath>

namespace gibench::radiosity {

namespace {

struct Box {
  vec3 lo{kInfinity}, hi{-kInfinity};
  void add(const vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
};

Box surface_bounds(const Surface& s) {
  Box b;
  if (s.kind == Surface::Kind::Triangle) {
    for (const vec3& p : s.corner) b.add(p);
  } else {
    b.add(s.center - vec3(s.radius));
    b.add(s.center + vec3(s.radius));
  }
  return b;
}

// Barycentrics (b0, b1, b2) of the projection of p onto the triangle's plane (Ericson,
// "Real-Time Collision Detection", §3.4), and the squared distance from p to the triangle
// (the projection clamped to the triangle).
struct TriangleQuery {
  vec3 barycentrics;
  float distance_squared;
};
TriangleQuery query_triangle(const vec3& p, const vec3& a, const vec3& b, const vec3& c) {
  const vec3 v0 = b - a, v1 = c - a, v2 = p - a;
  const float d00 = glm::dot(v0, v0), d01 = glm::dot(v0, v1), d11 = glm::dot(v1, v1);
  const float d20 = glm::dot(v2, v0), d21 = glm::dot(v2, v1);
  const float denominator = d00 * d11 - d01 * d01;
  const float b1 = (d11 * d20 - d01 * d21) / denominator;
  const float b2 = (d00 * d21 - d01 * d20) / denominator;
  TriangleQuery q;
  q.barycentrics = vec3(1.0f - b1 - b2, b1, b2);
  // Clamp to the triangle for the distance (a point outside by rounding stays close).
  vec3 clamped = glm::max(q.barycentrics, vec3(0.0f));
  clamped /= clamped.x + clamped.y + clamped.z;
  const vec3 nearest = clamped.x * a + clamped.y * b + clamped.z * c;
  q.distance_squared = glm::dot(p - nearest, p - nearest);
  q.barycentrics = clamped;
  return q;
}

}  // namespace

PatchLocator::PatchLocator(const PatchHierarchy& hierarchy) : hierarchy_(hierarchy) {
  const auto& surfaces = hierarchy.surfaces();
  Box all;
  std::vector<Box> boxes;
  boxes.reserve(surfaces.size());
  for (const Surface& s : surfaces) {
    boxes.push_back(surface_bounds(s));
    all.add(boxes.back().lo);
    all.add(boxes.back().hi);
  }
  if (surfaces.empty()) all = Box{vec3(0.0f), vec3(1.0f)};
  const vec3 extent = all.hi - all.lo;
  const float diameter = std::max(glm::length(extent), 1e-30f);
  // Pad so points rounded off a surface (and flat scenes) still fall inside the grid.
  const float pad = 1e-4f * diameter;
  grid_min_ = all.lo - vec3(pad);
  const vec3 size = extent + vec3(2.0f * pad);
  // About two surfaces per cell, at most 128 cells per axis.
  const float volume = std::max(size.x * size.y * size.z, 1e-30f);
  const float cell = std::cbrt(volume / (2.0f * static_cast<float>(surfaces.size() + 1)));
  for (int i = 0; i < 3; ++i) {
    resolution_[i] = std::clamp(static_cast<int>(std::ceil(size[i] / cell)), 1, 128);
    cell_size_[i] = size[i] / static_cast<float>(resolution_[i]);
  }
  const size_t cells = static_cast<size_t>(resolution_.x) * static_cast<size_t>(resolution_.y) *
                       static_cast<size_t>(resolution_.z);
  const auto cell_range = [&](const Box& b, glm::ivec3& lo, glm::ivec3& hi) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::clamp(static_cast<int>((b.lo[i] - pad - grid_min_[i]) / cell_size_[i]), 0,
                         resolution_[i] - 1);
      hi[i] = std::clamp(static_cast<int>((b.hi[i] + pad - grid_min_[i]) / cell_size_[i]), 0,
                         resolution_[i] - 1);
    }
  };
  const auto cell_index = [&](int x, int y, int z) {
    return (static_cast<size_t>(z) * static_cast<size_t>(resolution_.y) + static_cast<size_t>(y)) *
               static_cast<size_t>(resolution_.x) +
           static_cast<size_t>(x);
  };
  // Two passes: count, then fill (compressed rows).
  std::vector<uint32_t> counts(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<uint32_t> cursor;
    if (pass == 1) {
      cell_start_.assign(cells + 1, 0);
      for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] = cell_start_[c] + counts[c];
      cell_surfaces_.resize(cell_start_[cells]);
      cursor.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (uint32_t s = 0; s < boxes.size(); ++s) {
      if (!hierarchy.is_meshed(s)) continue;  // its points belong to a meshed copy
      glm::ivec3 lo, hi;
      cell_range(boxes[s], lo, hi);
      for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y)
          for (int x = lo.x; x <= hi.x; ++x) {
            const size_t c = cell_index(x, y, z);
            if (pass == 0) {
              ++counts[c];
            } else {
              cell_surfaces_[cursor[c]++] = s;
            }
          }
    }
  }
}

PatchHit PatchLocator::locate(const vec3& position, const vec3& incoming) const {
  glm::ivec3 cell;
  for (int i = 0; i < 3; ++i)
    cell[i] = std::clamp(static_cast<int>((position[i] - grid_min_[i]) / cell_size_[i]), 0,
                         resolution_[i] - 1);
  const size_t c = (static_cast<size_t>(cell.z) * static_cast<size_t>(resolution_.y) +
                    static_cast<size_t>(cell.y)) *
                       static_cast<size_t>(resolution_.x) +
                   static_cast<size_t>(cell.x);
  // Ties go to the lowest-numbered surface (strict <): of coincident copies, the one
  // canonical_surface chooses.
  const auto& surfaces = hierarchy_.surfaces();
  int64_t best = -1;
  float best_distance = kInfinity;
  vec3 best_barycentrics(0.0f);
  for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const Surface& s = surfaces[cell_surfaces_[k]];
    float distance_squared;
    vec3 barycentrics(0.0f);
    if (s.kind == Surface::Kind::Triangle) {
      const TriangleQuery q = query_triangle(position, s.corner[0], s.corner[1], s.corner[2]);
      distance_squared = q.distance_squared;
      barycentrics = q.barycentrics;
    } else {
      const float d = glm::length(position - s.center) - s.radius;
      distance_squared = d * d;
    }
    if (distance_squared < best_distance) {
      best_distance = distance_squared;
      best = cell_surfaces_[k];
      best_barycentrics = barycentrics;
    }
  }
  if (best < 0) return PatchHit{};
  return descend(static_cast<uint32_t>(best), position, incoming, best_barycentrics);
}

PatchHit PatchLocator::locate(const SurfaceHit& hit, const vec3& incoming) const {
  // One point query against the surface the ray hit: the barycentrics of the point (a
  // sphere needs none), in the surface's own corner order, which a mirrored instance swaps.
  const int32_t primitive_surface = hierarchy_.surface_of_primitive(hit.primitive);
  if (primitive_surface < 0) return PatchHit{};
  // Of coincident copies, the one that owns the point receives and shows the light.
  const uint32_t surface =
      hierarchy_.canonical_surface(static_cast<uint32_t>(primitive_surface), hit.position);
  const Surface& s = hierarchy_.surfaces()[surface];
  vec3 barycentrics(0.0f);
  if (s.kind == Surface::Kind::Triangle)
    barycentrics = query_triangle(hit.position, s.corner[0], s.corner[1], s.corner[2]).barycentrics;
  return descend(surface, hit.position, incoming, barycentrics);
}

PatchHit PatchLocator::descend(uint32_t surface_index, const vec3& position, const vec3& incoming,
                               const vec3& barycentrics) const {
  PatchHit hit;
  const Surface& s = hierarchy_.surfaces()[surface_index];
  const vec3 outward =
      s.kind == Surface::Kind::Triangle ? s.normal : glm::normalize(position - s.center);
  const int side = glm::dot(incoming, outward) < 0.0f ? 0 : 1;
  const auto& elements = hierarchy_.elements();
  const std::vector<uint32_t>& roots = hierarchy_.roots(surface_index, side);

  if (s.kind == Surface::Kind::Triangle) {
    // Descend the midpoint split (patch_hierarchy.cpp's child order): a corner child holds
    // the points with that barycentric ≥ 1/2; the centre child the rest, with the
    // barycentrics remapped to the child (derived from m_ij = (p_i + p_j)/2).
    vec3 b = barycentrics;
    const Element* e = &elements[roots[0]];
    while (e->first_child >= 0) {
      int child;
      if (b.x >= 0.5f) {
        child = 0;
        b = vec3(2.0f * b.x - 1.0f, 2.0f * b.y, 2.0f * b.z);
      } else if (b.y >= 0.5f) {
        child = 1;
        b = vec3(2.0f * b.x, 2.0f * b.y - 1.0f, 2.0f * b.z);
      } else if (b.z >= 0.5f) {
        child = 2;
        b = vec3(2.0f * b.x, 2.0f * b.y, 2.0f * b.z - 1.0f);
      } else {
        child = 3;
        b = vec3(1.0f - 2.0f * b.x, 1.0f - 2.0f * b.y, 1.0f - 2.0f * b.z);
      }
      e = &elements[static_cast<size_t>(e->first_child + child)];
    }
    hit.patch = e->patch;
    hit.local = vec2(std::clamp(b.y, 0.0f, 1.0f), std::clamp(b.z, 0.0f, 1.0f));
    return hit;
  }
  const vec3 d = glm::normalize(position - s.center);
  const float z = std::clamp(d.z, -1.0f, 1.0f);
  float phi = std::atan2(d.y, d.x);
  if (phi < 0.0f) phi += kTwoPi;
  const int band = z >= 0.0f ? 1 : 0;
  const int sector = std::clamp(static_cast<int>(phi / (0.5f * kPi)), 0, 3);
  const Element* e = &elements[roots[static_cast<size_t>(band * 4 + sector)]];
  while (e->first_child >= 0) {
    const float z_mid = 0.5f * (e->z0 + e->z1), phi_mid = 0.5f * (e->phi0 + e->phi1);
    const int child = (z >= z_mid ? 1 : 0) | (phi >= phi_mid ? 2 : 0);
    e = &elements[static_cast<size_t>(e->first_child + child)];
  }
  hit.patch = e->patch;
  hit.local = vec2(std::clamp((z - e->z0) / (e->z1 - e->z0), 0.0f, 1.0f),
                   std::clamp((phi - e->phi0) / (e->phi1 - e->phi0), 0.0f, 1.0f));
  return hit;
}

size_t PatchLocator::bytes() const {
  return (cell_start_.capacity() + cell_surfaces_.capacity()) * sizeof(uint32_t);
}

}  // namespace gibench::radiosity
