// The in-memory scene model: what a scene file describes, validated and resolved (material
// names to indices, OBJ files loaded, quads split, transforms composed). Immutable after
// loading; the Embree view (accel.h) and every algorithm read it through const&.
// The file format is documented in docs/scene-format.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/features.h"
#include "common/math.h"

namespace gibench {

// Pinhole camera exactly as in the lecture notes: centre C, view direction w, up v,
// u = w × v, image plane at distance d with extents l, r (along u) and t, b (along v).
struct CameraDesc {
  vec3 position{0.0f};               // C
  vec3 direction{0.0f, 0.0f, 1.0f};  // w (normalised by the loader)
  vec3 up{0.0f, 1.0f, 0.0f};         // v as given (orthogonalised by Camera)
  float image_distance = 1.0f;       // d
  float left = -1.0f, right = 1.0f, top = 1.0f, bottom = -1.0f;
  int width = 64, height = 64;  // N_x, N_y
};

// Mirror and Dielectric scatter by Dirac deltas (specular); RoughConductor and
// RoughDielectric are their GGX microfacet counterparts (glossy: non-specular, not diffuse;
// common/microfacet_bsdf.h).
enum class MaterialKind { Diffuse, Mirror, Dielectric, RoughConductor, RoughDielectric };

struct Material {
  std::string name;
  MaterialKind kind = MaterialKind::Diffuse;
  // diffuse: Lambert reflectance; mirror: specular reflectance; rough conductor: the RGB
  // reflectance F0 at normal incidence of Schlick's Fresnel term.
  Color albedo{0.5f};
  float ior = 1.5f;        // dielectrics: index of refraction inside / outside
  float roughness = 0.0f;  // rough materials: the GGX width α (not perceptual roughness)
};

struct TriangleMesh {
  std::vector<vec3> positions;
  std::vector<vec3> normals;  // empty, or one per position (interpolated shading normals)
  std::vector<glm::uvec3> triangles;
};

struct Sphere {
  vec3 center{0.0f};
  float radius = 1.0f;
};

// A ring torus about the y axis through `center` (common/torus_geometry.h):
// (|p − c|² + R² − r²)² = 4R²((p − c)_x² + (p − c)_z²), 0 < r < R.
struct Torus {
  vec3 center{0.0f};
  float major_radius = 1.0f;   // R: centre to the middle of the tube
  float minor_radius = 0.25f;  // r: the tube's radius
};

enum class ShapeKind { Mesh, Sphere, Torus };

struct Shape {
  ShapeKind kind = ShapeKind::Mesh;
  std::string json_path;  // where it came from, for messages ("shapes[3]")
  TriangleMesh mesh;      // kind == Mesh (quads are stored as two triangles)
  Sphere sphere;          // kind == Sphere
  Torus torus;            // kind == Torus
  uint32_t material = 0;
  Color emission{0.0f};  // radiance leaving the surface; black for non-emitters
  // Front-only emitters radiate to the side the geometric normal faces (for spheres:
  // outward; for triangles: (p1 - p0) × (p2 - p0)).
  bool two_sided_emission = false;

  bool is_emissive() const { return !is_black(emission); }
};

// A named group of shapes placed in the scene by instances (Embree instances: rays are
// moved into object space, shading happens in world space).
struct Prototype {
  std::string name;
  std::vector<Shape> shapes;
};

struct Instance {
  uint32_t prototype = 0;
  mat4 object_to_world{1.0f};  // affine
  std::string json_path;
};

struct PointLight {
  vec3 position{0.0f};
  Color intensity{1.0f};  // W/sr per channel
};

struct DirectionalLight {
  vec3 direction{0.0f, -1.0f, 0.0f};  // direction the light travels (normalised)
  Color irradiance{1.0f};             // on a surface facing the light
};

struct SceneMetadata {
  std::string name;
  std::string description;
  std::string reference_algorithm = "path";
};

// Things the loader noticed and repaired without changing the image, reported to the user.
struct LoadReport {
  uint64_t zero_area_triangles_skipped = 0;
  std::vector<std::string> warnings;
};

struct Scene {
  std::string source_file;
  SceneMetadata metadata;
  // Every position in this Scene (camera, shapes, instances, point lights) is the world
  // position minus world_origin, subtracted in double and rounded to float once: the render
  // frame of common/render_frame.h. Zero unless the camera is far from the world origin.
  dvec3 world_origin{0.0};
  CameraDesc camera;
  std::vector<Material> materials;
  std::vector<Shape> shapes;  // top-level shapes in world space
  std::vector<Prototype> prototypes;
  std::vector<Instance> instances;
  std::vector<PointLight> point_lights;
  std::vector<DirectionalLight> directional_lights;
  Color background{0.0f};
  LoadReport load_report;
};

// The features this scene needs an algorithm to model (docs/design.md, "Features").
FeatureSet required_features(const Scene& scene);

}  // namespace gibench
