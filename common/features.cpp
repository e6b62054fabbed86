#include "common/features.h"

namespace gibench {

std::string_view feature_name(Feature f) {
  switch (f) {
    case Feature::DiffuseMaterial:
      return "diffuse_material";
    case Feature::MirrorMaterial:
      return "mirror_material";
    case Feature::DielectricMaterial:
      return "dielectric_material";
    case Feature::GlossyMaterial:
      return "glossy_material";
    case Feature::AreaLight:
      return "area_light";
    case Feature::PointLight:
      return "point_light";
    case Feature::DirectionalLight:
      return "directional_light";
    case Feature::BackgroundLight:
      return "background_light";
    case Feature::TriangleMesh:
      return "triangle_mesh";
    case Feature::AnalyticSphere:
      return "analytic_sphere";
    case Feature::AnalyticTorus:
      return "analytic_torus";
    case Feature::Instancing:
      return "instancing";
    case Feature::ShadingNormals:
      return "shading_normals";
    case Feature::DeltaLightCaustics:
      return "delta_light_caustics";
    case Feature::Count:
      break;
  }
  return "unknown_feature";
}

std::vector<Feature> FeatureSet::list() const {
  std::vector<Feature> out;
  for (uint32_t i = 0; i < static_cast<uint32_t>(Feature::Count); ++i)
    if (has(static_cast<Feature>(i))) out.push_back(static_cast<Feature>(i));
  return out;
}

std::vector<std::string> FeatureSet::names() const {
  std::vector<std::string> out;
  for (Feature f : list()) out.emplace_back(feature_name(f));
  return out;
}

std::string join_feature_names(const FeatureSet& set) {
  std::string out;
  for (Feature f : set.list()) {
    if (!out.empty()) out += ", ";
    out += feature_name(f);
  }
  return out;
}

}  // namespace gibench
