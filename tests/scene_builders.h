// Small scenes built in code for tests, so each test states its geometry where it is used.
#pragma once

#include <tbb/global_control.h>
#include <glm/gtc/matrix_transform.hpp>

#include <memory>
#include <string>

#include "algorithms/registry.h"
#include "common/accel.h"
#include "common/scene.h"

namespace gibench::testing {

inline uint32_t add_material(Scene& scene, MaterialKind kind, Color albedo, float ior = 1.5f) {
  Material m;
  m.name = "material" + std::to_string(scene.materials.size());
  m.kind = kind;
  m.albedo = albedo;
  m.ior = ior;
  scene.materials.push_back(m);
  return static_cast<uint32_t>(scene.materials.size() - 1);
}

inline Shape make_sphere(vec3 center, float radius, uint32_t material) {
  Shape s;
  s.kind = ShapeKind::Sphere;
  s.json_path = "test sphere";
  s.sphere = {center, radius};
  s.material = material;
  return s;
}

inline Shape make_quad(vec3 p0, vec3 p1, vec3 p2, vec3 p3, uint32_t material) {
  Shape s;
  s.kind = ShapeKind::Mesh;
  s.json_path = "test quad";
  s.mesh.positions = {p0, p1, p2, p3};
  s.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.material = material;
  return s;
}

inline Shape make_triangle(vec3 p0, vec3 p1, vec3 p2, uint32_t material) {
  Shape s;
  s.kind = ShapeKind::Mesh;
  s.json_path = "test triangle";
  s.mesh.positions = {p0, p1, p2};
  s.mesh.triangles = {{0, 1, 2}};
  s.material = material;
  return s;
}

// Camera at `position` looking along `direction` with a square field of view.
inline CameraDesc make_camera(vec3 position, vec3 direction, float fov_y_degrees, int width,
                              int height, vec3 up = vec3(0.0f, 1.0f, 0.0f)) {
  CameraDesc c;
  c.position = position;
  c.direction = glm::normalize(direction);
  c.up = up;
  c.image_distance = 1.0f;
  c.top = std::tan(glm::radians(fov_y_degrees) * 0.5f);
  c.bottom = -c.top;
  c.right = c.top * static_cast<float>(width) / static_cast<float>(height);
  c.left = -c.right;
  c.width = width;
  c.height = height;
  return c;
}

// Renders `scene` with a registered algorithm; `settings` as --set would give them.
inline Film render(const Scene& scene, const std::string& algorithm, int spp, uint64_t seed,
                   const std::map<std::string, std::string>& settings = {}, int threads = 0) {
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<size_t>(threads));
  const AlgorithmEntry& entry = find_algorithm(algorithm);
  const AlgorithmInfo info = entry.info();
  const SceneView view(scene);
  auto a = entry.create();
  a->prepare(view, Settings::resolve(info.settings, settings, info.name), seed);
  Film film(scene.camera.width, scene.camera.height);
  a->advance(film, spp);
  return film;
}

}  // namespace gibench::testing
