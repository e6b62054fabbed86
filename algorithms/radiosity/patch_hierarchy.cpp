#include "algorithms/radiosity/patch_hierarchy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "algorithms/radiosity/coincident_surfaces.h"
#include "common/ray_spawn.h"
#include "common/sampling.h"

namespace gibench::radiosity {

namespace {

// Levels of 4-way splitting until a piece of `area` is at most `target` (each level quarters
// the area), capped so a tiny target cannot exhaust memory.
int levels_for(double area, double target) {
  int levels = 0;
  while (area > target && levels < PatchHierarchy::kMaxLevels) {
    area *= 0.25;
    ++levels;
  }
  return levels;
}

float triangle_area(const vec3& p0, const vec3& p1, const vec3& p2) {
  return 0.5f * glm::length(glm::cross(p1 - p0, p2 - p0));
}

void require_diffuse(const Material& material, const Shape& shape) {
  if (material.kind != MaterialKind::Diffuse)
    throw std::runtime_error("radiosity models diffuse surfaces only: " + shape.json_path +
                             " uses material '" + material.name + "'");
}

}  // namespace

PatchHierarchy::PatchHierarchy(const Scene& scene, uint64_t target_patches) {
  const auto add_shape = [&](const Shape& shape, const mat4& to_world, bool mirrored) {
    const Material& material = scene.materials.at(shape.material);
    require_diffuse(material, shape);
    if (shape.kind == ShapeKind::Mesh) {
      for (const glm::uvec3& t : shape.mesh.triangles) {
        vec3 p[3];
        for (int k = 0; k < 3; ++k) p[k] = vec3(to_world * vec4(shape.mesh.positions[t[k]], 1.0f));
        // A mirroring transform reverses the winding, but the front side stays where the
        // transformed object-space normal points (what SceneView reports).
        if (mirrored) std::swap(p[1], p[2]);
        // Shapes and triangles come in SceneView's canonical primitive order.
        if (triangle_area(p[0], p[1], p[2]) > 0.0f) {
          primitive_surface_.push_back(static_cast<int32_t>(surfaces_.size()));
          add_triangle(p[0], p[1], p[2], material, shape);
        } else {
          primitive_surface_.push_back(-1);
        }
      }
      return;
    }
    const mat3 linear(to_world);
    const float scale = glm::length(linear[0]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const float expected = i == j ? scale * scale : 0.0f;
        if (std::fabs(glm::dot(linear[i], linear[j]) - expected) > 1e-4f * scale * scale)
          throw std::runtime_error(
              "radiosity meshes instanced spheres only under rotation, "
              "uniform scale and translation: " +
              shape.json_path + " would be an ellipsoid");
      }
    primitive_surface_.push_back(static_cast<int32_t>(surfaces_.size()));
    add_sphere(vec3(to_world * vec4(shape.sphere.center, 1.0f)), scale * shape.sphere.radius,
               material, shape);
  };
  for (const Shape& shape : scene.shapes) add_shape(shape, mat4(1.0f), false);
  for (const Instance& instance : scene.instances) {
    const bool mirrored = glm::determinant(mat3(instance.object_to_world)) < 0.0f;
    for (const Shape& shape : scene.prototypes.at(instance.prototype).shapes)
      add_shape(shape, instance.object_to_world, mirrored);
  }
  // A coincident copy that owns none of its area is not meshed, and the patches are sized
  // for the area that is meshed (coincident_surfaces.h): a floor given three times is
  // meshed exactly like the floor given once.
  coincident_ = find_coincident_triangles(surfaces_);
  unmeshed_.assign(surfaces_.size(), 0);
  double one_side_area = 0.0;
  for (uint32_t i = 0; i < surfaces_.size(); ++i) {
    const Surface& s = surfaces_[i];
    if (s.kind == Surface::Kind::Sphere) {
      one_side_area += 4.0 * static_cast<double>(kPi * s.radius * s.radius);
      continue;
    }
    const double own = own_area_fraction(surfaces_, coincident_[i], i);
    unmeshed_[i] = own == 0.0 ? 1 : 0;
    one_side_area +=
        static_cast<double>(triangle_area(s.corner[0], s.corner[1], s.corner[2])) * own;
  }
  const float target_area = static_cast<float>(
      one_side_area / static_cast<double>(std::max<uint64_t>(target_patches, 1)));
  for (uint32_t s = 0; s < surfaces_.size(); ++s) build_roots(s, target_area);
  for (uint32_t root : all_roots()) collect_patches(root);
  weld_vertices();
}

uint32_t PatchHierarchy::canonical_surface(uint32_t surface, const vec3& position) const {
  return coincident_[surface].empty()
             ? surface
             : radiosity::canonical_surface(surfaces_, coincident_[surface], surface, position,
                                            &unmeshed_);
}

size_t PatchHierarchy::coincident_surfaces() const {
  return static_cast<size_t>(std::count_if(coincident_.begin(), coincident_.end(),
                                           [](const auto& list) { return !list.empty(); }));
}

size_t PatchHierarchy::unmeshed_surfaces() const {
  return static_cast<size_t>(std::count(unmeshed_.begin(), unmeshed_.end(), uint8_t{1}));
}

void PatchHierarchy::add_triangle(const vec3& p0, const vec3& p1, const vec3& p2,
                                  const Material& material, const Shape& shape) {
  Surface s;
  s.kind = Surface::Kind::Triangle;
  s.corner[0] = p0;
  s.corner[1] = p1;
  s.corner[2] = p2;
  s.normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  s.albedo = material.albedo;
  s.emitted_radiance[0] = shape.emission;
  s.emitted_radiance[1] = shape.two_sided_emission ? shape.emission : Color(0.0f);
  surfaces_.push_back(s);
}

void PatchHierarchy::add_sphere(const vec3& center, float radius, const Material& material,
                                const Shape& shape) {
  Surface s;
  s.kind = Surface::Kind::Sphere;
  s.center = center;
  s.radius = radius;
  s.albedo = material.albedo;
  s.emitted_radiance[0] = shape.emission;  // outward
  s.emitted_radiance[1] = shape.two_sided_emission ? shape.emission : Color(0.0f);
  surfaces_.push_back(s);
}

void PatchHierarchy::build_roots(uint32_t surface, float target_patch_area) {
  const Surface& s = surfaces_[surface];
  if (unmeshed_[surface]) {
    roots_.resize(roots_.size() + 2);  // no elements on either side
    return;
  }
  for (int side = 0; side < 2; ++side) {
    std::vector<uint32_t> side_roots;
    if (s.kind == Surface::Kind::Triangle) {
      Element e;
      e.surface = surface;
      e.side = side;
      for (int k = 0; k < 3; ++k) e.corner[k] = s.corner[k];
      e.area = triangle_area(s.corner[0], s.corner[1], s.corner[2]);
      side_roots.push_back(static_cast<uint32_t>(elements_.size()));
      elements_.push_back(e);
    } else {
      const float root_area = 4.0f * kPi * s.radius * s.radius / 8.0f;
      for (int band = 0; band < 2; ++band) {
        for (int sector = 0; sector < 4; ++sector) {
          Element e;
          e.surface = surface;
          e.side = side;
          e.z0 = band == 0 ? -1.0f : 0.0f;
          e.z1 = band == 0 ? 0.0f : 1.0f;
          e.phi0 = 0.5f * kPi * static_cast<float>(sector);
          e.phi1 = sector == 3 ? kTwoPi : 0.5f * kPi * static_cast<float>(sector + 1);
          e.area = root_area;
          side_roots.push_back(static_cast<uint32_t>(elements_.size()));
          elements_.push_back(e);
        }
      }
    }
    const int levels = levels_for(elements_[side_roots[0]].area, target_patch_area);
    for (uint32_t root : side_roots) {
      total_area_ += elements_[root].area;
      subdivide(root, levels);
    }
    roots_.push_back(side_roots);
  }
}

void PatchHierarchy::subdivide(uint32_t index, int levels) {
  if (levels == 0) return;
  const Element parent = elements_[index];
  std::array<Element, 4> children;
  children.fill(parent);
  if (surfaces_[parent.surface].kind == Surface::Kind::Triangle) {
    const vec3 &p0 = parent.corner[0], &p1 = parent.corner[1], &p2 = parent.corner[2];
    const vec3 m01 = 0.5f * (p0 + p1), m12 = 0.5f * (p1 + p2), m20 = 0.5f * (p2 + p0);
    // Order matters: PatchLocator descends with the barycentric rule of this split.
    const vec3 corners[4][3] = {{p0, m01, m20}, {m01, p1, m12}, {m20, m12, p2}, {m12, m20, m01}};
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 3; ++k) children[static_cast<size_t>(c)].corner[k] = corners[c][k];
  } else {
    const float z_mid = 0.5f * (parent.z0 + parent.z1);
    const float phi_mid = 0.5f * (parent.phi0 + parent.phi1);
    for (int c = 0; c < 4; ++c) {
      Element& child = children[static_cast<size_t>(c)];
      (c & 1 ? child.z0 : child.z1) = z_mid;        // c & 1: upper half in z
      (c & 2 ? child.phi0 : child.phi1) = phi_mid;  // c & 2: upper half in φ
    }
  }
  for (Element& child : children) {
    child.area = 0.25f * parent.area;
    child.first_child = -1;
  }
  const int32_t first = static_cast<int32_t>(elements_.size());
  elements_[index].first_child = first;
  for (const Element& child : children) elements_.push_back(child);
  for (int c = 0; c < 4; ++c) subdivide(static_cast<uint32_t>(first + c), levels - 1);
}

void PatchHierarchy::collect_patches(uint32_t index) {
  Element& e = elements_[index];
  if (e.first_child < 0) {
    e.patch = static_cast<int32_t>(patch_elements_.size());
    patch_elements_.push_back(index);
    return;
  }
  const uint32_t first = static_cast<uint32_t>(e.first_child);
  for (uint32_t c = 0; c < 4; ++c) collect_patches(first + c);
}

std::vector<uint32_t> PatchHierarchy::all_roots() const {
  std::vector<uint32_t> out;
  for (const auto& side_roots : roots_) out.insert(out.end(), side_roots.begin(), side_roots.end());
  return out;
}

Color PatchHierarchy::patch_emission(size_t p) const {
  const Element& e = patch(p);
  return kPi * surfaces_[e.surface].emitted_radiance[e.side];
}

ElementPoint PatchHierarchy::sample_point(const Element& e, vec2 u) const {
  const Surface& s = surfaces_[e.surface];
  ElementPoint out;
  if (s.kind == Surface::Kind::Triangle) {
    const vec3 b = sampling::uniform_triangle_barycentrics(u);
    out.position = b.x * e.corner[0] + b.y * e.corner[1] + b.z * e.corner[2];
    out.error = barycentric_point_error(b, e.corner[0], e.corner[1], e.corner[2]);
    out.normal = e.side == 0 ? s.normal : -s.normal;
    return out;
  }
  // Uniform in (z, φ) is uniform by area on the sphere (Archimedes).
  const float z = e.z0 + u.x * (e.z1 - e.z0);
  const float phi = e.phi0 + u.y * (e.phi1 - e.phi0);
  const float sin_theta = safe_sqrt(1.0f - z * z);
  const vec3 direction(sin_theta * std::cos(phi), sin_theta * std::sin(phi), z);
  out.position = s.center + s.radius * direction;
  out.error = gamma_bound(5) * (glm::abs(out.position) + glm::abs(s.center) + vec3(s.radius));
  out.normal = e.side == 0 ? direction : -direction;
  return out;
}

vec3 PatchHierarchy::normal_at(const Element& e, const vec3& position) const {
  const Surface& s = surfaces_[e.surface];
  const vec3 outward =
      s.kind == Surface::Kind::Triangle ? s.normal : glm::normalize(position - s.center);
  return e.side == 0 ? outward : -outward;
}

void PatchHierarchy::weld_vertices() {
  // Corners are welded when they coincide (to a millionth of the scene's extent), lie on the
  // same side and have about the same normal, so radiosity is averaged across patch edges of
  // one smooth surface but not around a crease (a floor meeting a wall).
  vec3 lo(kInfinity), hi(-kInfinity);
  for (const Surface& s : surfaces_) {
    const bool triangle = s.kind == Surface::Kind::Triangle;
    for (const vec3& p :
         {triangle ? s.corner[0] : s.center - vec3(s.radius),
          triangle ? s.corner[1] : s.center + vec3(s.radius), triangle ? s.corner[2] : s.center}) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
  const float quantum = std::max(1e-30f, 1e-6f * max_component(hi - lo));
  using Key = std::array<int64_t, 7>;
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint64_t h = 0;
      for (int64_t v : k) h = mix64(h ^ static_cast<uint64_t>(v));
      return static_cast<size_t>(h);
    }
  };
  std::unordered_map<Key, int32_t, KeyHash> ids;
  const auto vertex_id = [&](const vec3& p, const vec3& n, int side) {
    Key key;
    for (int i = 0; i < 3; ++i) {
      key[static_cast<size_t>(i)] = std::llround(static_cast<double>(p[i]) / quantum);
      key[static_cast<size_t>(3 + i)] = std::lround(n[i] * 4.0f);
    }
    key[6] = side;
    const auto [it, inserted] = ids.try_emplace(key, static_cast<int32_t>(ids.size()));
    return it->second;
  };
  patch_vertices_.assign(patch_count() * kVerticesPerPatch, -1);
  for (size_t p = 0; p < patch_count(); ++p) {
    const Element& e = patch(p);
    const Surface& s = surfaces_[e.surface];
    int32_t* out = &patch_vertices_[p * kVerticesPerPatch];
    if (s.kind == Surface::Kind::Triangle) {
      for (int k = 0; k < 3; ++k) out[k] = vertex_id(e.corner[k], s.normal, e.side);
      continue;
    }
    const float zs[4] = {e.z0, e.z0, e.z1, e.z1};
    const float phis[4] = {e.phi0, e.phi1, e.phi1, e.phi0};
    for (int k = 0; k < 4; ++k) {
      const float sin_theta = safe_sqrt(1.0f - zs[k] * zs[k]);
      // φ = 2π is the same meridian as φ = 0; poles are one point whatever φ.
      const float phi = phis[k] == kTwoPi || sin_theta == 0.0f ? 0.0f : phis[k];
      const vec3 d(sin_theta * std::cos(phi), sin_theta * std::sin(phi), zs[k]);
      out[k] = vertex_id(s.center + s.radius * d, d, e.side);
    }
  }
  vertex_count_ = ids.size();
}

size_t PatchHierarchy::bytes() const {
  size_t roots_bytes = 0;
  for (const auto& r : roots_) roots_bytes += r.capacity() * sizeof(uint32_t);
  return surfaces_.capacity() * sizeof(Surface) + elements_.capacity() * sizeof(Element) +
         patch_elements_.capacity() * sizeof(uint32_t) +
         patch_vertices_.capacity() * sizeof(int32_t) +
         primitive_surface_.capacity() * sizeof(int32_t) + roots_bytes;
}

}  // namespace gibench::radiosity
