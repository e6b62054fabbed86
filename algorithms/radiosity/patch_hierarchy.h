// The radiosity mesh: every diffuse surface of the scene, in world space, split into patches.
//
// Surfaces are the scene's triangles (instances flattened to world space) and its analytic
// spheres. Each side of a surface is its own element tree, because gibench's Lambertian
// surfaces reflect on both sides and the two sides see different rooms:
//   triangle: the root is the whole triangle; a node splits at its edge midpoints into four
//             (three corner triangles and the centre one), so level L holds the 4^L
//             triangles of the barycentric grid with 2^L steps per edge;
//   sphere:   eight roots (two bands in z × four sectors in φ); a node (z0, z1, φ0, φ1)
//             splits at the mid-z and mid-φ into four. Cells equal in z and φ extent have
//             equal area (Archimedes' hat-box theorem: area = r²·Δz·Δφ), and a point uniform
//             in (z, φ) is uniform by area, so sphere patches are exact analytic pieces of the
//             sphere, not a polyhedron: inside a sphere F_ij = A_j / A holds for them exactly.
// The leaves are the patches. Both solvers share the tree: progressive refinement works on
// the leaves, hierarchical radiosity links nodes at any level (Hanrahan et al. 1991).
#pragma once

#include <cstdint>
#include <vector>

#include "common/accel.h"
#include "common/rng.h"

namespace gibench::radiosity {

struct Surface {
  enum class Kind { Triangle, Sphere } kind = Kind::Triangle;
  vec3 corner[3]{vec3(0.0f), vec3(0.0f), vec3(0.0f)};  // triangle, world space
  vec3 normal{0.0f};  // triangle: unit front normal (the emitting side)
  vec3 center{0.0f};  // sphere
  float radius = 0.0f;
  Color albedo{0.0f};
  Color emitted_radiance[2]{Color(0.0f), Color(0.0f)};  // Le of the front, back side
};

// One side of one piece of a surface.
struct Element {
  uint32_t surface = 0;
  int side = 0;  // 0: front (triangle normal / sphere outside), 1: back (sphere inside)
  vec3 corner[3]{vec3(0.0f), vec3(0.0f), vec3(0.0f)};    // triangle piece
  float z0 = 0.0f, z1 = 0.0f, phi0 = 0.0f, phi1 = 0.0f;  // sphere cell
  float area = 0.0f;
  int32_t first_child = -1;  // four consecutive children, or -1 for a leaf
  int32_t patch = -1;        // leaf: index into the patch list
};

// A point drawn uniformly by area on an element, with what a ray leaving it needs.
struct ElementPoint {
  vec3 position{0.0f};
  vec3 error{0.0f};   // rounding bound of position (ray_spawn.h)
  vec3 normal{0.0f};  // unit, pointing to the element's side
};

class PatchHierarchy {
 public:
  // Splits every surface to the first level whose pieces have at most the area
  // (total area of one side) / `target_patches` (at most `kMaxLevels` levels). Throws
  // std::runtime_error for a non-diffuse material or an instanced sphere whose transform is
  // not a similarity (it would be an ellipsoid).
  PatchHierarchy(const Scene& scene, uint64_t target_patches);

  static constexpr int kMaxLevels = 9;

  const std::vector<Surface>& surfaces() const { return surfaces_; }
  const std::vector<Element>& elements() const { return elements_; }
  const Element& element(size_t i) const { return elements_[i]; }
  // Roots of (surface, side): one for a triangle, eight for a sphere, none for an unmeshed
  // coincident copy.
  const std::vector<uint32_t>& roots(uint32_t surface, int side) const {
    return roots_[2 * surface + static_cast<uint32_t>(side)];
  }
  std::vector<uint32_t> all_roots() const;
  // The surface meshed from a scene primitive (SurfaceHit::primitive, in SceneView's
  // canonical order), or -1 for a triangle too small to mesh.
  int32_t surface_of_primitive(uint32_t primitive) const {
    return primitive < primitive_surface_.size() ? primitive_surface_[primitive] : -1;
  }

  // The surface that owns `position` on `surface`: the lowest-numbered coincident copy that
  // contains it (coincident_surfaces.h), `surface` itself for almost every surface.
  uint32_t canonical_surface(uint32_t surface, const vec3& position) const;
  // Surfaces with at least one coincident copy, and those of them left unmeshed.
  size_t coincident_surfaces() const;
  size_t unmeshed_surfaces() const;
  // A coincident copy that owns none of its area: no elements, no patches.
  bool is_meshed(uint32_t surface) const { return !unmeshed_[surface]; }

  size_t patch_count() const { return patch_elements_.size(); }
  uint32_t patch_element(size_t patch) const { return patch_elements_[patch]; }
  const Element& patch(size_t p) const { return elements_[patch_elements_[p]]; }
  float patch_area(size_t p) const { return patch(p).area; }
  Color patch_albedo(size_t p) const { return surfaces_[patch(p).surface].albedo; }
  // Emitted radiosity E = π·Le of the patch's side (a Lambertian emitter, Cohen 1988 eq. 1).
  Color patch_emission(size_t p) const;

  double total_area() const { return total_area_; }

  ElementPoint sample_point(const Element& e, vec2 u) const;
  vec3 normal_at(const Element& e, const vec3& position) const;  // unit, towards e's side

  // Welded corner vertices for interpolated display: per patch 3 (triangle) or 4 (sphere
  // cell: (z0,φ0), (z0,φ1), (z1,φ1), (z1,φ0)) indices into a vertex list of vertex_count().
  const std::vector<int32_t>& patch_vertices() const { return patch_vertices_; }
  size_t vertex_count() const { return vertex_count_; }
  static constexpr int kVerticesPerPatch = 4;

  size_t bytes() const;

 private:
  void add_triangle(const vec3& p0, const vec3& p1, const vec3& p2, const Material& material,
                    const Shape& shape);
  void add_sphere(const vec3& center, float radius, const Material& material, const Shape& shape);
  void build_roots(uint32_t surface, float target_patch_area);
  void subdivide(uint32_t element, int levels);
  void collect_patches(uint32_t element);
  void weld_vertices();

  std::vector<Surface> surfaces_;
  std::vector<int32_t> primitive_surface_;         // see surface_of_primitive
  std::vector<std::vector<uint32_t>> coincident_;  // per surface, see coincident_surfaces.h
  std::vector<uint8_t> unmeshed_;                  // per surface
  std::vector<Element> elements_;
  std::vector<std::vector<uint32_t>> roots_;
  std::vector<uint32_t> patch_elements_;
  std::vector<int32_t> patch_vertices_;
  size_t vertex_count_ = 0;
  double total_area_ = 0.0;
};

}  // namespace gibench::radiosity
