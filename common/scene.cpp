#include "common/scene.h"

namespace gibench {

FeatureSet required_features(const Scene& scene) {
  FeatureSet features;
  bool specular_placed = false;

  // Only shapes that end up in the rendered scene count: a prototype that no instance uses,
  // or a material no placed shape uses, asks nothing of an algorithm.
  const auto add_shape = [&](const Shape& shape) {
    switch (scene.materials.at(shape.material).kind) {
      case MaterialKind::Diffuse:
        features.add(Feature::DiffuseMaterial);
        break;
      case MaterialKind::Mirror:
        features.add(Feature::MirrorMaterial);
        specular_placed = true;
        break;
      case MaterialKind::Dielectric:
        features.add(Feature::DielectricMaterial);
        specular_placed = true;
        break;
      // Not specular: a light sample reaches a glossy surface, so with a point light it forms
      // no caustic that camera paths miss (no DeltaLightCaustics).
      case MaterialKind::RoughConductor:
      case MaterialKind::RoughDielectric:
        features.add(Feature::GlossyMaterial);
        break;
    }
    if (shape.is_emissive()) features.add(Feature::AreaLight);
    switch (shape.kind) {
      case ShapeKind::Mesh:
        features.add(Feature::TriangleMesh);
        if (!shape.mesh.normals.empty()) features.add(Feature::ShadingNormals);
        break;
      case ShapeKind::Sphere:
        features.add(Feature::AnalyticSphere);
        break;
      case ShapeKind::Torus:
        features.add(Feature::AnalyticTorus);
        break;
    }
  };

  for (const Shape& shape : scene.shapes) add_shape(shape);
  std::vector<bool> prototype_used(scene.prototypes.size(), false);
  for (const Instance& instance : scene.instances) prototype_used.at(instance.prototype) = true;
  for (size_t p = 0; p < scene.prototypes.size(); ++p)
    if (prototype_used[p])
      for (const Shape& shape : scene.prototypes[p].shapes) add_shape(shape);

  if (!scene.instances.empty()) features.add(Feature::Instancing);
  const bool delta_lights = !scene.point_lights.empty() || !scene.directional_lights.empty();
  if (!scene.point_lights.empty()) features.add(Feature::PointLight);
  if (!scene.directional_lights.empty()) features.add(Feature::DirectionalLight);
  if (!is_black(scene.background)) features.add(Feature::BackgroundLight);
  if (delta_lights && specular_placed) features.add(Feature::DeltaLightCaustics);
  return features;
}

}  // namespace gibench
