// The feature model (docs/design.md, "Features"): what a scene needs, what an algorithm can model.
// A scene's requirements are computed from its content; an algorithm declares what it
// supports; the harness runs a pair only when requirements ⊆ supported and otherwise names
// the missing features.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gibench {

enum class Feature : uint32_t {
  DiffuseMaterial,
  MirrorMaterial,
  DielectricMaterial,
  GlossyMaterial,  // GGX microfacet materials: rough_conductor, rough_dielectric
  AreaLight,       // emissive shapes
  PointLight,
  DirectionalLight,
  BackgroundLight,  // a non-black constant background that illuminates the scene
  TriangleMesh,
  AnalyticSphere,
  AnalyticTorus,
  Instancing,
  ShadingNormals,  // interpolated per-vertex normals
  // Light transport: a point or directional light together with a specular surface forms
  // caustics (paths light → specular → diffuse) that camera-side path sampling cannot reach,
  // because the delta light can only be hit by next-event estimation.
  DeltaLightCaustics,
  Count
};

class FeatureSet {
 public:
  FeatureSet() = default;
  FeatureSet(std::initializer_list<Feature> features) {
    for (Feature f : features) add(f);
  }
  void add(Feature f) { bits_ |= bit(f); }
  bool has(Feature f) const { return (bits_ & bit(f)) != 0; }
  bool empty() const { return bits_ == 0; }
  // Features in *this that `supported` lacks.
  FeatureSet missing_from(const FeatureSet& supported) const {
    FeatureSet out;
    out.bits_ = bits_ & ~supported.bits_;
    return out;
  }
  std::vector<Feature> list() const;
  std::vector<std::string> names() const;
  bool operator==(const FeatureSet&) const = default;

 private:
  static uint32_t bit(Feature f) { return 1u << static_cast<uint32_t>(f); }
  uint32_t bits_ = 0;
};

// Stable snake_case names used in JSON results, `gibench algorithms` and error messages.
std::string_view feature_name(Feature f);
// "dielectric_material, delta_light_caustics"
std::string join_feature_names(const FeatureSet& set);

}  // namespace gibench
