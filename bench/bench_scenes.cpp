#include "bench/bench_scenes.h"

#include <cmath>

#include "common/scene_loader.h"

namespace gibench::bench {

Scene shipped_scene(const std::string& name, int resolution) {
  Scene scene = load_scene(std::string(GIBENCH_SCENES_DIR) + "/" + name + ".json");
  scene.camera.width = resolution;
  scene.camera.height = resolution;
  return scene;
}

TriangleMesh procedural_blob(size_t triangles, const vec3& center, float radius) {
  // R latitude bands and 2R longitude segments: 2R triangles in each polar cap and
  // 2·2R per inner band, 4R(R − 1) in all.
  const auto bands = static_cast<uint32_t>(
      std::max(2.0, std::round(0.5 + std::sqrt(0.25 + static_cast<double>(triangles) / 4.0))));
  const uint32_t segments = 2 * bands;
  TriangleMesh mesh;
  auto surface_point = [&](double theta, double phi) {
    // Smooth bumps of ±6% of the radius.
    const double r = radius * (1.0 + 0.06 * std::sin(7.0 * theta) * std::sin(5.0 * phi));
    return center + vec3(static_cast<float>(r * std::sin(theta) * std::cos(phi)),
                         static_cast<float>(r * std::cos(theta)),
                         static_cast<float>(r * std::sin(theta) * std::sin(phi)));
  };
  const double pi = 3.14159265358979323846;
  mesh.positions.push_back(surface_point(0.0, 0.0));  // north pole, vertex 0
  for (uint32_t i = 1; i < bands; ++i) {
    const double theta = pi * i / bands;
    for (uint32_t j = 0; j < segments; ++j)
      mesh.positions.push_back(surface_point(theta, 2.0 * pi * j / segments));
  }
  const auto south = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.push_back(surface_point(pi, 0.0));
  auto ring = [&](uint32_t i, uint32_t j) { return 1 + (i - 1) * segments + j % segments; };
  // Counter-clockwise seen from outside, so geometric normals point outward.
  for (uint32_t j = 0; j < segments; ++j) mesh.triangles.push_back({0, ring(1, j + 1), ring(1, j)});
  for (uint32_t i = 1; i + 1 < bands; ++i) {
    for (uint32_t j = 0; j < segments; ++j) {
      mesh.triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j)});
      mesh.triangles.push_back({ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  }
  for (uint32_t j = 0; j < segments; ++j)
    mesh.triangles.push_back({south, ring(bands - 1, j), ring(bands - 1, j + 1)});
  return mesh;
}

Scene cornell_box_with_blob(size_t triangles, int resolution) {
  Scene scene = shipped_scene("cornell-box", resolution);
  Material material;
  material.name = "blob";
  material.albedo = Color(0.6f);
  scene.materials.push_back(material);
  Shape blob;
  blob.json_path = "procedural blob";
  // The box spans about 0–556 on each axis with the floor at y = 0.
  blob.mesh = procedural_blob(triangles, vec3(278.0f, 150.0f, 280.0f), 130.0f);
  blob.material = static_cast<uint32_t>(scene.materials.size() - 1);
  scene.shapes.push_back(std::move(blob));
  return scene;
}

size_t triangle_count(const Scene& scene) {
  size_t count = 0;
  for (const Shape& shape : scene.shapes) count += shape.mesh.triangles.size();
  for (const Prototype& prototype : scene.prototypes)
    for (const Shape& shape : prototype.shapes) count += shape.mesh.triangles.size();
  return count;
}

}  // namespace gibench::bench
