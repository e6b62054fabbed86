// Scene loader, strict JSON reader and required-feature tests. Error tests assert on what the
// message says (file, JSON path or line:column, what was expected), not only that it throws.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/content_hash.h"
#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/obj_mesh.h"
#include "common/scene.h"
#include "common/scene_loader.h"
#include "tests/expect_contains.h"
#include "tests/temp_dir.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kScenes = GIBENCH_SCENES_DIR;

// A TempDir named after this test binary.
struct TempDir : testing::TempDir {
  TempDir() : testing::TempDir("gibench_test_scene_loader") {}
};

// The smallest valid scene; tests change one thing at a time.
json base_scene() {
  return json::parse(R"({
    "format": 1,
    "camera": {"position": [0, 0, 0], "direction": [0, 0, 1], "fov_y": 60,
               "resolution": [64, 48]},
    "materials": {"white": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
    "shapes": [{"type": "sphere", "material": "white", "center": [0, 0, 5], "radius": 1}]
  })");
}

const fs::path kTestFile = "/nonexistent/dir/test.json";

Scene parse(const json& j, const fs::path& file = kTestFile) {
  return parse_scene(j.dump(), file);
}

// The InputError that parsing `text` raises.
InputError error_of_text(const std::string& text, const fs::path& file = kTestFile) {
  try {
    parse_scene(text, file);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return InputError("", "", "(no error)");
}

InputError error_of(const json& j, const fs::path& file = kTestFile) {
  return error_of_text(j.dump(2), file);
}

json sphere_shape(const json& center = {0, 0, 5}, double radius = 1.0) {
  return {{"type", "sphere"}, {"material", "white"}, {"center", center}, {"radius", radius}};
}

// ---------------------------------------------------------------------------------------
// Shipped scenes

TEST(ShippedScenes, CausticPointNeedsALightSideReference) {
  const Scene scene = load_scene(kScenes / "caustic-point.json");
  EXPECT_TRUE(required_features(scene).has(Feature::DeltaLightCaustics));
  EXPECT_EQ(scene.metadata.reference_algorithm, "sppm");
}

TEST(ShippedScenes, AllLoadWithoutWarnings) {
  for (const char* name :
       {"cornell-box.json", "cornell-spheres.json", "furnace.json", "torus-instances.json",
        "caustic-point.json", "door-ajar.json", "glass-table.json", "glossy-plates.json"}) {
    SCOPED_TRACE(name);
    Scene scene;
    ASSERT_NO_THROW(scene = load_scene(kScenes / name));
    EXPECT_EQ(scene.load_report.zero_area_triangles_skipped, 0u);
    EXPECT_TRUE(scene.load_report.warnings.empty());
    EXPECT_FALSE(scene.metadata.description.empty());
    EXPECT_EQ(scene.metadata.name + ".json", std::string(name));
  }
}

vec3 quad_normal(const Shape& s) {
  const auto& p = s.mesh.positions;
  return glm::cross(p[1] - p[0], p[2] - p[0]);
}

vec3 centroid(const Shape& s) {
  vec3 c(0.0f);
  for (const vec3& p : s.mesh.positions) c += p;
  return c / static_cast<float>(s.mesh.positions.size());
}

TEST(ShippedScenes, CornellBoxContentAndOrientation) {
  const Scene scene = load_scene(kScenes / "cornell-box.json");
  // 5 room surfaces, the light, 2 blocks of a top and 4 sides.
  ASSERT_EQ(scene.shapes.size(), 16u);
  EXPECT_EQ(scene.materials.size(), 4u);
  EXPECT_TRUE(scene.instances.empty());
  EXPECT_TRUE(scene.point_lights.empty());
  EXPECT_TRUE(is_black(scene.background));
  int emitters = 0;
  for (const Shape& s : scene.shapes) {
    ASSERT_EQ(s.kind, ShapeKind::Mesh);
    EXPECT_EQ(s.mesh.triangles.size(), 2u) << s.json_path;
    EXPECT_EQ(s.mesh.positions.size(), 4u);
    EXPECT_TRUE(s.mesh.normals.empty());
    if (s.is_emissive()) {
      ++emitters;
      EXPECT_EQ(s.emission, Color(17, 12, 4));
      EXPECT_EQ(scene.materials[s.material].albedo, Color(0.78f));
      EXPECT_LT(quad_normal(s).y, 0.0f) << "the light faces down";
      for (const vec3& p : s.mesh.positions) EXPECT_FLOAT_EQ(p.y, 548.7f);
    }
  }
  EXPECT_EQ(emitters, 1);

  // Room surfaces face the room's centre; block faces point away from their block's centre.
  const vec3 room_center(278.0f, 274.4f, 279.6f);
  for (size_t i = 0; i < 5; ++i)
    EXPECT_GT(glm::dot(quad_normal(scene.shapes[i]), room_center - centroid(scene.shapes[i])), 0)
        << scene.shapes[i].json_path;
  for (size_t block = 0; block < 2; ++block) {
    const size_t first = 6 + 5 * block;
    vec3 center = centroid(scene.shapes[first]);
    center.y *= 0.5f;
    for (size_t i = first; i < first + 5; ++i)
      EXPECT_GT(glm::dot(quad_normal(scene.shapes[i]), centroid(scene.shapes[i]) - center), 0)
          << scene.shapes[i].json_path;
  }

  const CameraDesc& cam = scene.camera;
  EXPECT_EQ(cam.position, vec3(278, 273, -800));
  EXPECT_EQ(cam.direction, vec3(0, 0, 1));
  EXPECT_EQ(cam.width, 256);
  EXPECT_EQ(cam.height, 256);
  EXPECT_NEAR(cam.top, 0.0125 / 0.035, 1e-5);  // the measured film and focal length

  const FeatureSet expected{Feature::DiffuseMaterial, Feature::AreaLight, Feature::TriangleMesh};
  EXPECT_EQ(required_features(scene), expected) << join_feature_names(required_features(scene));
}

TEST(ShippedScenes, CornellSpheresFeatures) {
  const Scene scene = load_scene(kScenes / "cornell-spheres.json");
  const FeatureSet expected{Feature::DiffuseMaterial,    Feature::MirrorMaterial,
                            Feature::DielectricMaterial, Feature::AreaLight,
                            Feature::TriangleMesh,       Feature::AnalyticSphere};
  EXPECT_EQ(required_features(scene), expected) << join_feature_names(required_features(scene));
  int spheres = 0;
  for (const Shape& s : scene.shapes) {
    if (s.kind != ShapeKind::Sphere) continue;
    ++spheres;
    EXPECT_EQ(s.sphere.radius, 100.0f);
    const Material& m = scene.materials[s.material];
    if (m.kind == MaterialKind::Dielectric) {
      EXPECT_EQ(m.ior, 1.5f);
    }
  }
  EXPECT_EQ(spheres, 2);
}

TEST(ShippedScenes, Furnace) {
  const Scene scene = load_scene(kScenes / "furnace.json");
  ASSERT_EQ(scene.shapes.size(), 1u);
  const Shape& s = scene.shapes[0];
  EXPECT_EQ(s.kind, ShapeKind::Sphere);
  EXPECT_TRUE(s.two_sided_emission);
  EXPECT_EQ(s.emission, Color(1.0f));
  EXPECT_EQ(scene.materials[s.material].albedo, Color(0.5f));
  EXPECT_EQ(scene.camera.width, 32);
  EXPECT_NEAR(scene.camera.top, std::tan(30.0 * kPi / 180.0), 1e-6);
  EXPECT_CONTAINS(scene.metadata.description, "Le / (1 - rho)");
}

TEST(ShippedScenes, TorusInstances) {
  const Scene scene = load_scene(kScenes / "torus-instances.json");
  ASSERT_EQ(scene.prototypes.size(), 1u);
  ASSERT_EQ(scene.prototypes[0].shapes.size(), 1u);
  const TriangleMesh& torus = scene.prototypes[0].shapes[0].mesh;
  EXPECT_EQ(torus.triangles.size(), 800u);
  EXPECT_EQ(torus.normals.size(), torus.positions.size());
  for (const vec3& n : torus.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  EXPECT_EQ(scene.instances.size(), 3u);
  EXPECT_EQ(scene.point_lights.size(), 1u);
  for (const Material& m : scene.materials) EXPECT_EQ(m.kind, MaterialKind::Diffuse);
  const FeatureSet expected{Feature::DiffuseMaterial, Feature::AreaLight,  Feature::PointLight,
                            Feature::TriangleMesh,    Feature::Instancing, Feature::ShadingNormals};
  EXPECT_EQ(required_features(scene), expected) << join_feature_names(required_features(scene));
  // The third instance: scale, rotate about y, then translate; the origin lands on the
  // translation.
  const vec4 origin = scene.instances[2].object_to_world * vec4(0, 0, 0, 1);
  EXPECT_NEAR(origin.x, 2.6f, 1e-6f);
  EXPECT_NEAR(origin.y, 0.21f, 1e-6f);
  EXPECT_NEAR(origin.z, -0.4f, 1e-6f);
}

// ---------------------------------------------------------------------------------------
// JSON syntax

TEST(SceneSyntax, ReportsLineAndColumnOfTheOffendingCharacter) {
  // Line 3 is `  "camera" {`: the parser expects ':' and finds '{' in column 12.
  const InputError e = error_of_text("{\n  \"format\": 1,\n  \"camera\" {}\n}\n");
  EXPECT_EQ(e.file(), kTestFile.string());
  EXPECT_EQ(e.where(), "3:12");
  EXPECT_CONTAINS(e.what(), "test.json: 3:12: ");
  EXPECT_CONTAINS(e.detail(), "expected ':'");
}

TEST(SceneSyntax, PositionsAtStartEndAndAfterMultibyteCharacters) {
  EXPECT_EQ(error_of_text("").where(), "1:1");
  EXPECT_EQ(error_of_text("{\"format\": 1").where(), "1:13");     // end of input
  EXPECT_EQ(error_of_text("{\"format\": 1,}").where(), "1:14");   // trailing comma
  EXPECT_EQ(error_of_text("{\"format\": tru}").where(), "1:15");  // noticed at '}'
  // "é" is two bytes but one column.
  EXPECT_EQ(error_of_text("{\"name\": \"\xC3\xA9\" x}").where(), "1:14");
  EXPECT_EQ(error_of_text("{\r\n\"a\": [1,\r\n 2 3]}").where(), "3:4");
  // Comments are not JSON.
  EXPECT_EQ(error_of_text("{\n// comment\n}").where(), "2:1");
}

TEST(SceneSyntax, OverflowingNumberPointsAtTheNumber) {
  // JSON has no NaN or infinity literals; 1e999 is what comes closest, and nlohmann refuses
  // it while parsing, so it never reaches the range checks.
  const InputError e = error_of_text("{\"format\": 1,\n \"x\": -1e999}");
  EXPECT_EQ(e.where(), "2:7");
  EXPECT_CONTAINS(e.detail(), "overflow");
  EXPECT_CONTAINS(e.detail(), "-1e999");
}

TEST(SceneSyntax, DeepNestingIsRefusedAtItsPosition) {
  // A hundred thousand nested objects are refused by one linear scan before parsing (they
  // once took 17 s and 11.5 GB), at the first level too deep.
  std::string deep = "{\"format\": 1,\n \"a\": ";
  for (int i = 0; i < 100000; ++i) deep += "{\"a\":";
  const InputError e = error_of_text(deep);
  EXPECT_EQ(e.where(), "2:" + std::to_string(7 + 5 * (kMaxJsonNesting - 1)));
  EXPECT_CONTAINS(e.detail(), "nested more than 64 levels");
  // The limit itself is fine, and brackets inside strings do not count.
  std::string at_limit = "[", over_limit = "[";
  for (size_t i = 1; i < kMaxJsonNesting; ++i) at_limit += "[";
  at_limit += "\"[[[{{{\\\"[\"";
  for (size_t i = 0; i < kMaxJsonNesting; ++i) at_limit += "]";
  EXPECT_NO_THROW(parse_json_text(at_limit, "deep.json"));
  for (size_t i = 0; i < kMaxJsonNesting; ++i) over_limit += "[";
  EXPECT_THROW(parse_json_text(over_limit, "deep.json"), InputError);
}

TEST(SceneSyntax, DuplicateKeyIsAnError) {
  const InputError e = error_of_text(
      R"({"format": 1, "materials": {"white": {"type": "diffuse", "albedo": [1, 1, 1],
          "albedo": [0, 0, 0]}}})");
  EXPECT_EQ(e.where(), "materials.white.albedo");
  EXPECT_CONTAINS(e.detail(), "duplicate key 'albedo'");
}

TEST(SceneSyntax, MissingFileNamesIt) {
  const fs::path missing = kScenes / "no-such-scene.json";
  try {
    load_scene(missing);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing.string());
    EXPECT_CONTAINS(e.what(), "no-such-scene.json");
    EXPECT_CONTAINS(e.detail(), "cannot read file");
  }
}

TEST(SceneSyntax, DirectoryIsNotAFile) {
  TempDir dir;
  try {
    load_scene(dir.path());
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.detail(), "directory");
  }
}

// ---------------------------------------------------------------------------------------
// Keys, types and ranges

TEST(SceneKeys, UnknownKeyNamesPathAndSuggestion) {
  json j = base_scene();
  j["materials"]["white"]["albdo"] = {0.1, 0.2, 0.3};
  const InputError e = error_of(j);
  EXPECT_EQ(e.file(), kTestFile.string());
  EXPECT_EQ(e.where(), "materials.white.albdo");
  EXPECT_CONTAINS(e.detail(), "unknown key 'albdo'");
  EXPECT_CONTAINS(e.detail(), "did you mean 'albedo'");
  EXPECT_CONTAINS(e.detail(), "valid keys: 'type', 'albedo'");
}

TEST(SceneKeys, MisspelledRequiredKeyIsPointedOut) {
  json j = base_scene();
  j["materials"]["white"].erase("albedo");
  j["materials"]["white"]["albdo"] = {0.1, 0.2, 0.3};
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "materials.white");
  EXPECT_CONTAINS(e.detail(), "missing required key 'albedo'");
  EXPECT_CONTAINS(e.detail(), "found key 'albdo' (did you mean 'albedo'?)");
}

TEST(SceneKeys, UnknownKeysAtEveryLevel) {
  {
    json j = base_scene();
    j["lihgts"] = json::array();
    const InputError e = error_of(j);
    EXPECT_EQ(e.where(), "lihgts");
    EXPECT_CONTAINS(e.detail(), "did you mean 'lights'");
  }
  {
    json j = base_scene();
    j["shapes"][0]["two_sided_emision"] = true;
    const InputError e = error_of(j);
    EXPECT_EQ(e.where(), "shapes[0].two_sided_emision");
    EXPECT_CONTAINS(e.detail(), "did you mean 'two_sided_emission'");
  }
  {
    json j = base_scene();
    j["camera"]["fov"] = 40;
    const InputError e = error_of(j);
    EXPECT_EQ(e.where(), "camera.fov");
    EXPECT_CONTAINS(e.detail(), "did you mean 'fov_y'");
  }
  {
    json j = base_scene();
    j["lights"] = json::parse(R"([{"type": "point", "position": [0, 0, 0],
                                   "intensity": [1, 1, 1], "radius": 1}])");
    EXPECT_EQ(error_of(j).where(), "lights[0].radius");
  }
}

TEST(SceneKeys, NonIdentifierKeysAreQuotedInPaths) {
  json j = base_scene();
  j["materials"]["my mat"] = {{"type", "diffuse"}, {"albedo", {2, 0, 0}}};
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "materials[\"my mat\"].albedo[0]");
}

TEST(SceneKeys, FormatIsRequiredAndMustBeOne) {
  json j = base_scene();
  j.erase("format");
  EXPECT_CONTAINS(error_of(j).detail(), "missing required key 'format'");
  j["format"] = 2;
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "format");
  EXPECT_CONTAINS(e.detail(), "expected 1");
  j["format"] = 1.0;  // JSON does not distinguish 1 from 1.0
  EXPECT_NO_THROW(parse(j));
}

TEST(SceneKeys, WrongTypes) {
  struct Case {
    std::string pointer, value, where, expected;
  };
  const std::vector<Case> cases = {
      {"/materials/white/albedo", R"("red")", "materials.white.albedo",
       "expected an array of 3 numbers each in [0, 1], got a string \"red\""},
      {"/materials/white/albedo", "[1, 1]", "materials.white.albedo",
       "expected an array of 3 numbers each in [0, 1], got an array of 2 elements"},
      {"/materials/white/albedo/1", "1.5", "materials.white.albedo[1]",
       "expected a number in [0, 1], got 1.5"},
      {"/shapes", "{}", "shapes", "expected an array, got an object"},
      {"/shapes/0", "[]", "shapes[0]", "expected an object, got an empty array"},
      {"/shapes/0/type", "3", "shapes[0].type",
       "expected one of 'mesh', 'quad', 'sphere', 'torus', 'instance', got 3"},
      {"/shapes/0/type", R"("sphre")", "shapes[0].type", "did you mean 'sphere'"},
      {"/shapes/0/two_sided_emission", "1", "shapes[0].two_sided_emission",
       "expected true or false, got 1"},
      {"/shapes/0/emission", "[1, -1, 0]", "shapes[0].emission[1]",
       "expected a number >= 0, got -1"},
      {"/name", "null", "name", "expected a non-empty string, got null"},
      {"/camera", "[]", "camera", "expected an object"},
      {"/camera/position", "[0, 0, null]", "camera.position[2]", "expected a number, got null"},
      {"/background", "[0, 0, -0.5]", "background[2]", "expected a number >= 0"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pointer + " = " + c.value);
    json j = base_scene();
    j[json::json_pointer(c.pointer)] = json::parse(c.value);
    const InputError e = error_of(j);
    EXPECT_EQ(e.file(), kTestFile.string());
    EXPECT_EQ(e.where(), c.where);
    EXPECT_CONTAINS(e.detail(), c.expected);
  }
}

TEST(SceneKeys, SphereRadius) {
  for (const char* bad : {"-1", "0", R"("nan")", "1e-50"}) {
    SCOPED_TRACE(bad);
    json j = base_scene();
    j["shapes"][0]["radius"] = json::parse(bad);
    const InputError e = error_of(j);
    EXPECT_EQ(e.where(), "shapes[0].radius");
    EXPECT_CONTAINS(e.detail(), "expected a number > 0");
  }
  // 1e-50 > 0 as a double but rounds to 0 as a float: the message says so.
  json j = base_scene();
  j["shapes"][0]["radius"] = 1e-50;
  EXPECT_CONTAINS(error_of(j).detail(), "rounds to 0");
  // 1e39 does not fit in a float.
  j["shapes"][0]["radius"] = 1e39;
  EXPECT_CONTAINS(error_of(j).detail(), "32-bit float");
  // Infinity cannot be written in JSON; the overflowing literal is a syntax error.
  std::string text = base_scene().dump();
  text.replace(text.find("\"radius\":1"), 10, "\"radius\":1e999");
  EXPECT_CONTAINS(error_of_text(text).detail(), "overflow");
}

TEST(SceneKeys, ReaderRejectsNonFiniteNumbersBuiltInMemory) {
  // Only reachable for JSON built in code (the lead's configs may be), not from text.
  for (double v : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    const json value = v;
    try {
      JsonValue(value, "config.json", "shapes[3].radius").as_float(Range::greater_than(0));
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "config.json");
      EXPECT_EQ(e.where(), "shapes[3].radius");
      EXPECT_CONTAINS(e.detail(), "expected a finite number > 0");
    }
  }
}

TEST(SceneKeys, Resolution) {
  for (const char* bad : {"[0, 64]", "[64, 16385]", "[-1, 64]"}) {
    SCOPED_TRACE(bad);
    json j = base_scene();
    j["camera"]["resolution"] = json::parse(bad);
    const InputError e = error_of(j);
    EXPECT_CONTAINS(e.where(), "camera.resolution");
    EXPECT_CONTAINS(e.detail(), "expected an integer in [1, 16384]");
  }
  json j = base_scene();
  j["camera"]["resolution"] = {64.5, 64};
  EXPECT_CONTAINS(error_of(j).detail(), "expected an integer");
  j["camera"]["resolution"] = {64};
  EXPECT_EQ(error_of(j).where(), "camera.resolution");
  j["camera"]["resolution"] = {16384, 1};
  EXPECT_EQ(parse(j).camera.width, 16384);
}

TEST(SceneKeys, UnknownMaterialGetsSuggestion) {
  json j = base_scene();
  j["shapes"][0]["material"] = "whte";
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[0].material");
  EXPECT_CONTAINS(e.detail(), "unknown material 'whte'");
  EXPECT_CONTAINS(e.detail(), "did you mean 'white'");
}

TEST(SceneKeys, Materials) {
  json j = base_scene();
  j["materials"]["m"] = {{"type", "mirror"}};
  j["materials"]["g"] = {{"type", "dielectric"}, {"ior", 10}};
  const Scene scene = parse(j);
  for (const Material& m : scene.materials) {
    if (m.name == "m") {
      EXPECT_EQ(m.kind, MaterialKind::Mirror);
      EXPECT_EQ(m.albedo, Color(1.0f));  // default reflectance
    }
    if (m.name == "g") {
      EXPECT_EQ(m.ior, 10.0f);
    }
  }
  for (double bad : {0.0, -1.0, 10.5}) {
    j["materials"]["g"]["ior"] = bad;
    const InputError e = error_of(j);
    EXPECT_EQ(e.where(), "materials.g.ior");
    EXPECT_CONTAINS(e.detail(), "in (0, 10]");
  }
  j["materials"]["g"]["ior"] = 1.5;
  j["materials"]["g"]["albedo"] = {1, 1, 1};  // dielectrics have no albedo
  EXPECT_EQ(error_of(j).where(), "materials.g.albedo");
}

TEST(SceneKeys, RoughMaterials) {
  json j = base_scene();
  j["materials"]["metal"] = {
      {"type", "rough_conductor"}, {"reflectance", {0.9, 0.6, 0.3}}, {"roughness", 0.2}};
  j["materials"]["frost"] = {{"type", "rough_dielectric"}, {"ior", 1.33}, {"roughness", 0.05}};
  const Scene scene = parse(j);
  int found = 0;
  for (const Material& m : scene.materials) {
    if (m.name == "metal") {
      EXPECT_EQ(m.kind, MaterialKind::RoughConductor);
      EXPECT_EQ(m.albedo, Color(0.9f, 0.6f, 0.3f));
      EXPECT_FLOAT_EQ(m.roughness, 0.2f);
      ++found;
    }
    if (m.name == "frost") {
      EXPECT_EQ(m.kind, MaterialKind::RoughDielectric);
      EXPECT_FLOAT_EQ(m.ior, 1.33f);
      EXPECT_FLOAT_EQ(m.roughness, 0.05f);
      EXPECT_EQ(m.albedo, Color(1.0f));
      ++found;
    }
  }
  EXPECT_EQ(found, 2);
  for (double bad : {0.0, 0.0005, 1.5, -0.1}) {
    j["materials"]["metal"]["roughness"] = bad;
    const InputError e = error_of(j);
    EXPECT_EQ(e.where(), "materials.metal.roughness");
    EXPECT_CONTAINS(e.detail(), "in [0.001, 1]");
  }
  j["materials"]["metal"]["roughness"] = 0.2;
  j["materials"]["metal"].erase("roughness");
  EXPECT_EQ(error_of(j).where(), "materials.metal");
  EXPECT_CONTAINS(error_of(j).detail(), "roughness");
  j["materials"]["metal"]["roughness"] = 0.2;
  j["materials"]["metal"]["reflectance"] = {1.2, 0.5, 0.5};
  EXPECT_EQ(error_of(j).where(), "materials.metal.reflectance[0]");
  j["materials"]["metal"]["reflectance"] = {0.9, 0.6, 0.3};
  j["materials"]["frost"]["ior"] = 0.0;
  EXPECT_EQ(error_of(j).where(), "materials.frost.ior");
  j["materials"]["frost"]["ior"] = 1.33;
  j["materials"]["frost"]["reflectance"] = {1, 1, 1};  // a dielectric has no colour
  EXPECT_EQ(error_of(j).where(), "materials.frost.reflectance");
  j["materials"]["frost"].erase("reflectance");
  j["materials"]["frost"]["type"] = "rough_dielectrc";
  EXPECT_CONTAINS(error_of(j).detail(), "rough_dielectric");
}

TEST(SceneKeys, RoughMaterialsRequireGlossyFeature) {
  json j = base_scene();
  j["materials"]["metal"] = {
      {"type", "rough_conductor"}, {"reflectance", {0.9, 0.6, 0.3}}, {"roughness", 0.2}};
  EXPECT_FALSE(required_features(parse(j)).has(Feature::GlossyMaterial));  // defined, not placed
  j["shapes"][0]["material"] = "metal";
  EXPECT_TRUE(required_features(parse(j)).has(Feature::GlossyMaterial));
  EXPECT_FALSE(required_features(parse(j)).has(Feature::DeltaLightCaustics));
}

TEST(ShippedScenes, GlossyPlates) {
  const Scene scene = load_scene(kScenes / "glossy-plates.json");
  const FeatureSet expected{Feature::DiffuseMaterial, Feature::GlossyMaterial, Feature::AreaLight,
                            Feature::TriangleMesh, Feature::AnalyticSphere};
  EXPECT_EQ(required_features(scene), expected) << join_feature_names(required_features(scene));
  int lights = 0, plates = 0;
  for (const Shape& s : scene.shapes) {
    if (s.is_emissive() && s.kind == ShapeKind::Sphere) ++lights;
    if (scene.materials[s.material].kind == MaterialKind::RoughConductor) ++plates;
  }
  EXPECT_EQ(lights, 4);
  EXPECT_EQ(plates, 4);
}

TEST(SceneKeys, NameDefaultsToFileStem) {
  json j = base_scene();
  EXPECT_EQ(parse(j, "/x/y/my-scene.json").metadata.name, "my-scene");
  EXPECT_EQ(parse(j).metadata.reference_algorithm, "path");
  j["name"] = "named";
  j["reference_algorithm"] = "photon";
  EXPECT_EQ(parse(j).metadata.name, "named");
  EXPECT_EQ(parse(j).metadata.reference_algorithm, "photon");
}

TEST(SceneKeys, Lights) {
  json j = base_scene();
  j["lights"] = json::parse(R"([
    {"type": "point", "position": [1, 2, 3], "intensity": [4, 5, 6]},
    {"type": "directional", "direction": [0, -2, 0], "irradiance": [1, 1, 1]}])");
  const Scene scene = parse(j);
  ASSERT_EQ(scene.point_lights.size(), 1u);
  ASSERT_EQ(scene.directional_lights.size(), 1u);
  EXPECT_EQ(scene.directional_lights[0].direction, vec3(0, -1, 0));
  j["lights"][1]["direction"] = {0, 0, 0};
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "lights[1].direction");
  EXPECT_CONTAINS(e.detail(), "non-zero length");
  j["lights"][1]["direction"] = {0, 1, 0};
  j["lights"][0]["intensity"] = {1, 1, -1};
  EXPECT_EQ(error_of(j).where(), "lights[0].intensity[2]");
  j["lights"][0]["intensity"] = {1, 1, 1};
  j["lights"][0]["type"] = "spot";
  EXPECT_CONTAINS(error_of(j).detail(), "expected one of 'point', 'directional'");
}

// ---------------------------------------------------------------------------------------
// Camera

TEST(SceneCamera, FovSetsImagePlane) {
  json j = base_scene();
  j["camera"]["fov_y"] = 90;
  j["camera"]["resolution"] = {200, 100};
  const CameraDesc cam = parse(j).camera;
  EXPECT_EQ(cam.image_distance, 1.0f);
  EXPECT_NEAR(cam.top, 1.0f, 1e-6f);
  EXPECT_NEAR(cam.bottom, -1.0f, 1e-6f);
  EXPECT_NEAR(cam.right, 2.0f, 1e-6f);
  EXPECT_NEAR(cam.left, -2.0f, 1e-6f);
  for (double bad : {0.0, 180.0, -10.0}) {
    j["camera"]["fov_y"] = bad;
    const InputError e = error_of(j);
    EXPECT_EQ(e.where(), "camera.fov_y");
    EXPECT_CONTAINS(e.detail(), "in (0, 180)");
  }
}

TEST(SceneCamera, ExplicitImagePlane) {
  json j = base_scene();
  j["camera"].erase("fov_y");
  j["camera"]["image_plane"] = {
      {"distance", 0.035}, {"left", -0.0125}, {"right", 0.0125}, {"top", 0.02}, {"bottom", -0.01}};
  const CameraDesc cam = parse(j).camera;
  EXPECT_EQ(cam.image_distance, 0.035f);
  EXPECT_EQ(cam.top, 0.02f);
  EXPECT_EQ(cam.bottom, -0.01f);
  j["camera"]["image_plane"]["right"] = -0.0125;
  InputError e = error_of(j);
  EXPECT_EQ(e.where(), "camera.image_plane.right");
  EXPECT_CONTAINS(e.detail(), "right > left");
  j["camera"]["image_plane"]["right"] = 0.0125;
  j["camera"]["image_plane"]["distance"] = 0;
  EXPECT_EQ(error_of(j).where(), "camera.image_plane.distance");
  j["camera"]["image_plane"]["distance"] = 1;
  j["camera"]["fov_y"] = 40;
  e = error_of(j);
  EXPECT_EQ(e.where(), "camera");
  EXPECT_CONTAINS(e.detail(), "'fov_y' and 'image_plane' cannot both be given");
}

TEST(SceneCamera, AimAndUp) {
  json j = base_scene();
  j["camera"].erase("direction");
  j["camera"]["look_at"] = {0, 0, 10};
  EXPECT_EQ(parse(j).camera.direction, vec3(0, 0, 1));
  j["camera"]["direction"] = {0, 0, 1};
  EXPECT_CONTAINS(error_of(j).detail(), "cannot both be given");
  j["camera"].erase("direction");
  j["camera"].erase("look_at");
  InputError e = error_of(j);
  EXPECT_EQ(e.where(), "camera");
  EXPECT_CONTAINS(e.detail(), "expected exactly one of 'look_at', 'direction'");
  j["camera"]["look_at"] = {0, 0, 0};
  EXPECT_CONTAINS(error_of(j).detail(), "different from camera.position");
  j["camera"].erase("look_at");
  j["camera"]["direction"] = {0, 3, 0};
  e = error_of(j);
  EXPECT_EQ(e.where(), "camera");
  EXPECT_CONTAINS(e.detail(), "parallel");
  j["camera"]["up"] = {0, -1, 0};
  e = error_of(j);
  EXPECT_EQ(e.where(), "camera.up");
  EXPECT_CONTAINS(e.detail(), "not parallel to the view direction");
  j["camera"]["up"] = {0, 0, 1};
  EXPECT_EQ(parse(j).camera.direction, vec3(0, 1, 0));
}

// ---------------------------------------------------------------------------------------
// Meshes

TEST(SceneMeshes, QuadOrientationFollowsFirstThreeVertices) {
  json j = base_scene();
  // Counter-clockwise seen from +y: (v1 - v0) × (v2 - v0) points up.
  j["shapes"] = json::parse(R"([{"type": "quad", "material": "white",
      "vertices": [[0, 0, 0], [0, 0, 1], [1, 0, 1], [1, 0, 0]]}])");
  const Scene scene = parse(j);
  const TriangleMesh& m = scene.shapes[0].mesh;
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
  for (const glm::uvec3& t : m.triangles) {
    const vec3 n =
        glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
    EXPECT_GT(n.y, 0.0f);
  }
  j["shapes"][0]["vertices"].erase(3);
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[0].vertices");
  EXPECT_CONTAINS(e.detail(), "expected an array of 4 elements");
}

TEST(SceneMeshes, ZeroAreaTrianglesAreSkippedAndCounted) {
  json j = base_scene();
  j["shapes"] = json::parse(R"([{"type": "mesh", "material": "white",
      "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]],
      "triangles": [[0, 1, 2], [0, 0, 2], [0, 1, 3], [1, 2, 2]]}])");
  // [0, 0, 2] and [1, 2, 2] repeat an index; [0, 1, 3] is collinear.
  const Scene scene = parse(j);
  const TriangleMesh& m = scene.shapes[0].mesh;
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(scene.load_report.zero_area_triangles_skipped, 3u);
  ASSERT_EQ(scene.load_report.warnings.size(), 1u);
  EXPECT_CONTAINS(scene.load_report.warnings[0], "shapes[0]");
  EXPECT_CONTAINS(scene.load_report.warnings[0], "skipped 3 zero-area triangles");
  for (const vec3& p : m.positions) EXPECT_TRUE(is_finite(p));
  for (const glm::uvec3& t : m.triangles) {
    const vec3 n = glm::normalize(
        glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
    EXPECT_TRUE(is_finite(n));
  }
}

TEST(SceneMeshes, DegenerateQuadHalfAndFullyDegenerateMesh) {
  json j = base_scene();
  // v2 == v3: the second half (0, 2, 3) has no area.
  j["shapes"] = json::parse(R"([{"type": "quad", "material": "white",
      "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 0]]}])");
  const Scene scene = parse(j);
  EXPECT_EQ(scene.shapes[0].mesh.triangles.size(), 1u);
  EXPECT_EQ(scene.load_report.zero_area_triangles_skipped, 1u);
  EXPECT_CONTAINS(scene.load_report.warnings.at(0), "shapes[0].vertices");
  // Tiny triangles whose cross product is subnormal would be flushed to zero under FTZ/DAZ.
  j["shapes"][0]["vertices"] = {{0, 0, 0}, {1e-20, 0, 0}, {1e-20, 1e-20, 0}, {0, 1e-20, 0}};
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[0].vertices");
  EXPECT_CONTAINS(e.detail(), "all 2 are degenerate");
}

TEST(SceneMeshes, InlineMeshValidation) {
  json j = base_scene();
  j["shapes"] = json::parse(R"([{"type": "mesh", "material": "white",
      "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "triangles": [[0, 1, 3]]}])");
  InputError e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[0].triangles[0][2]");
  EXPECT_CONTAINS(e.detail(), "expected an integer in [0, 2], got 3");

  j["shapes"][0]["triangles"] = {{0, 1, 2}};
  j["shapes"][0]["normals"] = {{0, 0, 1}, {0, 0, 0}, {0, 0, 1}};
  e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[0].normals[1]");
  EXPECT_CONTAINS(e.detail(), "non-zero length");

  j["shapes"][0]["normals"] = {{0, 0, 1}, {0, 0, 1}};
  e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[0].normals");
  EXPECT_CONTAINS(e.detail(), "expected an array of 3 elements");

  j["shapes"][0]["normals"] = {{0, 0, 2}, {0, 0, 1}, {0, 0, 1}};
  const Scene scene = parse(j);
  EXPECT_EQ(scene.shapes[0].mesh.normals[0], vec3(0, 0, 1));  // normalised
  EXPECT_TRUE(required_features(scene).has(Feature::ShadingNormals));

  j["shapes"][0]["file"] = "x.obj";
  e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[0]");
  EXPECT_CONTAINS(e.detail(), "'file' and 'positions' cannot both be given");
}

TEST(SceneMeshes, MissingMeshFileNamesObjAndJsonPath) {
  TempDir dir;
  json j = base_scene();
  j["shapes"].push_back({{"type", "mesh"}, {"material", "white"}, {"file", "meshes/nope.obj"}});
  const fs::path scene_file = dir.write("scene.json", j.dump());
  try {
    load_scene(scene_file);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), scene_file.string());
    EXPECT_EQ(e.where(), "shapes[1].file");
    EXPECT_CONTAINS(e.detail(), (dir.path() / "meshes/nope.obj").string());
    EXPECT_CONTAINS(e.detail(), "no such file");
  }
}

const char* kObjQuadWithNormals =
    "# two triangles, one degenerate\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "vn 0 0 1\nvn 0 0 3\n"
    "f 1//1 2//1 3//2\n"
    "f 1//1 3//2 3//2\n";

TEST(SceneMeshes, ObjFileRelativeToScene) {
  TempDir dir;
  dir.write("sub/meshes/quad.obj", kObjQuadWithNormals);
  json j = base_scene();
  j["shapes"] =
      json::array({{{"type", "mesh"}, {"material", "white"}, {"file", "meshes/quad.obj"}}});
  const Scene scene = load_scene(dir.write("sub/scene.json", j.dump()));
  const TriangleMesh& m = scene.shapes[0].mesh;
  EXPECT_EQ(m.triangles.size(), 1u);  // the repeated-vertex face is skipped
  EXPECT_EQ(scene.load_report.zero_area_triangles_skipped, 1u);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (const vec3& n : m.normals) EXPECT_EQ(n, vec3(0, 0, 1));
  EXPECT_CONTAINS(scene.load_report.warnings.at(0), "shapes[0].file");
}

TEST(SceneMeshes, ObjNormalsOnlyWhenEveryCornerHasOne) {
  const ObjMesh obj = parse_obj_mesh(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n", "m.obj");
  EXPECT_TRUE(obj.mesh.normals.empty());
  EXPECT_EQ(obj.mesh.triangles.size(), 2u);
  EXPECT_EQ(obj.mesh.positions.size(), 4u);
  ASSERT_EQ(obj.warnings.size(), 1u);
  EXPECT_CONTAINS(obj.warnings[0], "normals ignored");
  // Polygons are triangulated.
  EXPECT_EQ(parse_obj_mesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "q.obj")
                .mesh.triangles.size(),
            2u);
}

// The InputError of loading a scene whose one mesh shape reads `obj_text` from bad.obj in
// `dir`; fails the test when the scene loads.
InputError error_of_scene_with_obj(TempDir& dir, const std::string& obj_text) {
  dir.write("bad.obj", obj_text);
  json j = base_scene();
  j["shapes"] = json::array({{{"type", "mesh"}, {"material", "white"}, {"file", "bad.obj"}}});
  const fs::path scene_file = dir.write("scene.json", j.dump());
  try {
    load_scene(scene_file);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", "", "");
}

TEST(SceneMeshes, ObjErrorsNameTheObjFile) {
  TempDir dir;
  const InputError through_scene =
      error_of_scene_with_obj(dir, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  EXPECT_EQ(through_scene.file(), (dir.path() / "bad.obj").string());
  EXPECT_CONTAINS(through_scene.detail(), "vertex 7");
  EXPECT_CONTAINS(through_scene.detail(), "shapes[0].file");
  EXPECT_CONTAINS(through_scene.detail(), "scene.json");
  for (const char* bad : {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",  // OBJ indices start at 1
                          "v 0 0 0\nv 1 0 0\n",                    // no faces
                          "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\n"}) {
    SCOPED_TRACE(bad);
    try {
      parse_obj_mesh(bad, "m.obj");
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "m.obj");
    }
  }
}

TEST(SceneMeshes, ObjNumbersThatAreNotFiniteNameTheirLine) {
  // tinyobjloader reads these as 0 without a word; each must be an error naming the line.
  for (const char* number :
       {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999", "1e39", "1,5", "0x", "two"}) {
    for (const char* keyword : {"v", "vn", "vt"}) {
      SCOPED_TRACE(std::string(keyword) + " " + number);
      const std::string line = std::string(keyword) + " 0.5 " + number + " 0";
      const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n" + line + "\nf 1 2 3\n";
      try {
        parse_obj_mesh(text, "m.obj");
        FAIL() << "accepted";
      } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "m.obj");
        EXPECT_EQ(e.where(), "line 4");
        EXPECT_CONTAINS(e.detail(), std::string("'") + number + "'");
      }
    }
  }
  // Finite spellings, a comment and a line that is not a vertex are fine.
  EXPECT_EQ(parse_obj_mesh("v 0 0 0 # a corner\nv 1e0 0 0\nv 0 +1. -0\nvt 0.5 1\n"
                           "o nan\nf 1 2 3\n",
                           "m.obj")
                .mesh.triangles.size(),
            1u);
  // Through a scene file, the message names the OBJ, its line and the JSON path.
  TempDir dir;
  const InputError through_scene =
      error_of_scene_with_obj(dir, "v 0 0 0\nv nan 1 0\nv 1 0 0\nf 1 2 3\n");
  EXPECT_CONTAINS(through_scene.what(), "bad.obj: line 2: 'nan'");
  EXPECT_CONTAINS(through_scene.what(), "shapes[0].file");
}

// ---------------------------------------------------------------------------------------
// Prototypes and instances

json instance_scene(const json& transform) {
  json j = base_scene();
  j["prototypes"] = {{"ball", {{"shapes", json::array({sphere_shape({0, 0, 0})})}}}};
  j["shapes"].push_back({{"type", "instance"}, {"prototype", "ball"}, {"transform", transform}});
  return j;
}

vec3 apply(const mat4& m, const vec3& p) {
  return vec3(m * vec4(p, 1.0f));
}

void expect_near(const vec3& a, const vec3& b) {
  EXPECT_NEAR(a.x, b.x, 1e-5f);
  EXPECT_NEAR(a.y, b.y, 1e-5f);
  EXPECT_NEAR(a.z, b.z, 1e-5f);
}

TEST(SceneInstances, OpsApplyInOrder) {
  // Scale first, then translate: (1,0,0) → (2,0,0) → (3,0,0).
  Scene scene = parse(instance_scene(json::parse(R"([{"scale": 2}, {"translate": [1, 0, 0]}])")));
  ASSERT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(scene.shapes.size(), 1u);  // instances are not shapes
  expect_near(apply(scene.instances[0].object_to_world, {1, 0, 0}), {3, 0, 0});
  // Translate first, then scale: (1,0,0) → (2,0,0) → (4,0,0).
  scene = parse(instance_scene(json::parse(R"([{"translate": [1, 0, 0]}, {"scale": 2}])")));
  expect_near(apply(scene.instances[0].object_to_world, {1, 0, 0}), {4, 0, 0});
  // Right-handed rotation: +x about +z goes to +y; then a per-axis scale.
  scene = parse(instance_scene(
      json::parse(R"([{"rotate": {"axis": [0, 0, 5], "degrees": 90}}, {"scale": [1, 3, 1]}])")));
  expect_near(apply(scene.instances[0].object_to_world, {1, 0, 0}), {0, 3, 0});
  // Matrices are written row by row.
  scene = parse(instance_scene(
      json::parse(R"([{"matrix": [[1, 0, 0, 5], [0, 1, 0, 6], [0, 0, 1, 7], [0, 0, 0, 1]]}])")));
  expect_near(apply(scene.instances[0].object_to_world, {0, 0, 0}), {5, 6, 7});
  // No transform: identity.
  json j = instance_scene(json::array());
  j["shapes"][1].erase("transform");
  EXPECT_EQ(parse(j).instances[0].object_to_world, mat4(1.0f));
}

TEST(SceneInstances, TransformErrors) {
  struct Case {
    std::string transform, where, expected;
  };
  const std::vector<Case> cases = {
      {R"([{"scale": 0}])", "shapes[1].transform[0].scale", "non-zero"},
      {R"([{"scale": [1, 0, 1]}])", "shapes[1].transform[0].scale", "non-zero"},
      {R"([{"scale": "big"}])", "shapes[1].transform[0].scale", "a number or an array of 3"},
      {R"([{"translate": [1, 0, 0], "scale": 2}])", "shapes[1].transform[0]",
       "cannot both be given"},
      {R"([{}])", "shapes[1].transform[0]", "expected exactly one of 'translate', 'scale'"},
      {R"([{"rotate": {"axis": [0, 0, 0], "degrees": 10}}])", "shapes[1].transform[0].rotate.axis",
       "non-zero length"},
      {R"([{"rotate": {"axis": [0, 0, 1], "degree": 10}}])", "shapes[1].transform[0].rotate",
       "did you mean 'degrees'"},
      {R"([{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}])",
       "shapes[1].transform[0].matrix[3]", "affine"},
      {R"([{"matrix": [[1, 0, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}])",
       "shapes[1].transform", "invertible"},
      {R"([{"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]}])",
       "shapes[1].transform[0].matrix[0]", "expected an array of 4 elements"},
      {R"([{"scale": 1e-30}, {"scale": 1e-30}])", "shapes[1].transform", "invertible"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.transform);
    const InputError e = error_of(instance_scene(json::parse(c.transform)));
    EXPECT_EQ(e.where(), c.where);
    EXPECT_CONTAINS(e.detail(), c.expected);
  }
}

TEST(SceneInstances, PrototypeRules) {
  json j = instance_scene(json::array());
  j["shapes"][1]["prototype"] = "bal";
  InputError e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[1].prototype");
  EXPECT_CONTAINS(e.detail(), "did you mean 'ball'");

  // No nesting.
  j = instance_scene(json::array());
  j["prototypes"]["nest"] = {
      {"shapes", json::array({{{"type", "instance"}, {"prototype", "ball"}}})}};
  e = error_of(j);
  EXPECT_EQ(e.where(), "prototypes.nest.shapes[0].type");
  EXPECT_CONTAINS(e.detail(), "top-level");

  j = instance_scene(json::array());
  j["prototypes"]["empty"] = {{"shapes", json::array()}};
  EXPECT_EQ(error_of(j).where(), "prototypes.empty.shapes");

  // An emissive sphere must stay a sphere: uniform scale and rotation are fine, stretching
  // is not.
  j = instance_scene(
      json::parse(R"([{"scale": -2}, {"rotate": {"axis": [1, 1, 0], "degrees": 33}}])"));
  j["prototypes"]["ball"]["shapes"][0]["emission"] = {1, 1, 1};
  EXPECT_NO_THROW(parse(j));
  j["shapes"][1]["transform"] = json::parse(R"([{"scale": [1, 2, 1]}])");
  e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[1].transform");
  EXPECT_CONTAINS(e.detail(), "prototypes.ball.shapes[0]");
  EXPECT_CONTAINS(e.detail(), "non-uniform");
  // A non-emissive sphere may be stretched (Embree moves the ray into object space).
  j["prototypes"]["ball"]["shapes"][0].erase("emission");
  EXPECT_NO_THROW(parse(j));
}

// ---------------------------------------------------------------------------------------
// Required features

TEST(SceneFeatures, OnlyPlacedShapesCount) {
  json j = base_scene();
  j["materials"]["glass"] = {{"type", "dielectric"}, {"ior", 1.5}};
  j["prototypes"] = {{"unused",
                      {{"shapes", json::array({{{"type", "sphere"},
                                                {"material", "glass"},
                                                {"center", {0, 0, 0}},
                                                {"radius", 1},
                                                {"emission", {1, 1, 1}}}})}}}};
  EXPECT_EQ(required_features(parse(j)),
            (FeatureSet{Feature::DiffuseMaterial, Feature::AnalyticSphere}));

  j["shapes"].push_back({{"type", "instance"}, {"prototype", "unused"}});
  EXPECT_EQ(required_features(parse(j)),
            (FeatureSet{Feature::DiffuseMaterial, Feature::DielectricMaterial, Feature::AreaLight,
                        Feature::AnalyticSphere, Feature::Instancing}));
}

TEST(SceneFeatures, LightsBackgroundAndCaustics) {
  json j = base_scene();
  j["lights"] =
      json::parse(R"([{"type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1]}])");
  FeatureSet f = required_features(parse(j));
  EXPECT_TRUE(f.has(Feature::PointLight));
  EXPECT_FALSE(f.has(Feature::DeltaLightCaustics));  // nothing specular

  j["materials"]["white"] = {{"type", "mirror"}};
  f = required_features(parse(j));
  EXPECT_TRUE(f.has(Feature::MirrorMaterial));
  EXPECT_FALSE(f.has(Feature::DiffuseMaterial));
  EXPECT_TRUE(f.has(Feature::DeltaLightCaustics));

  j["lights"] = json::parse(R"([{"type": "directional", "direction": [0, -1, 0],
                                 "irradiance": [1, 1, 1]}])");
  f = required_features(parse(j));
  EXPECT_TRUE(f.has(Feature::DirectionalLight));
  EXPECT_FALSE(f.has(Feature::PointLight));
  EXPECT_TRUE(f.has(Feature::DeltaLightCaustics));
  EXPECT_FALSE(f.has(Feature::BackgroundLight));

  j["background"] = {0, 0, 0.1};
  EXPECT_TRUE(required_features(parse(j)).has(Feature::BackgroundLight));
}

// ---------------------------------------------------------------------------------------
// The reader on its own (the lead reuses it for configs)

TEST(JsonReader, RangesDescribeThemselves) {
  EXPECT_EQ(Range::closed(0, 1).describe(), " in [0, 1]");
  EXPECT_EQ(Range::open(0, 180).describe(), " in (0, 180)");
  EXPECT_EQ(Range::left_open(0, 10).describe(), " in (0, 10]");
  EXPECT_EQ(Range::right_open(0, 1).describe(), " in [0, 1)");
  EXPECT_EQ(Range::greater_than(0).describe(), " > 0");
  EXPECT_EQ(Range::at_least(0.5).describe(), " >= 0.5");
  EXPECT_EQ(Range::less_than(3).describe(), " < 3");
  EXPECT_EQ(Range::any().describe(), "");
  EXPECT_TRUE(Range::closed(0, 1).contains(1));
  EXPECT_FALSE(Range::right_open(0, 1).contains(1));
  EXPECT_FALSE(Range::any().contains(std::nan("")));
}

TEST(JsonReader, TypedGettersAndDefaults) {
  const json j = json::parse(R"({"n": 3, "f": 2.5, "b": true, "s": "x", "v": [1, 2, 3],
                                 "e": "two", "big": 3000000000})");
  JsonObject o = JsonValue(j, "cfg.json").as_object();
  EXPECT_EQ(o.get_int("n", Range::closed(0, 10)), 3);
  EXPECT_EQ(o.get_float("f"), 2.5f);
  EXPECT_TRUE(o.get_bool("b"));
  EXPECT_EQ(o.get_string("s"), "x");
  EXPECT_EQ(o.get_vec3("v"), vec3(1, 2, 3));
  EXPECT_EQ(o.get_enum<int>("e", {{"one", 1}, {"two", 2}}), 2);
  EXPECT_EQ(o.get_int_or("missing", 7), 7);
  EXPECT_EQ(o.get_string_or("missing2", "d"), "d");
  EXPECT_EQ(o.required("big").as_int64(), 3000000000);
  try {
    o.required("big").as_int();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "big");
    EXPECT_CONTAINS(e.detail(), "expected an integer in [-2147483648, 2147483647]");
  }
  EXPECT_NO_THROW(o.finish());

  JsonObject o2 = JsonValue(j, "cfg.json").as_object();
  o2.get_int("n");
  try {
    o2.finish();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "cfg.json");
    EXPECT_CONTAINS(e.detail(), "valid keys: 'n'");
  }
}

TEST(JsonReader, ParseJsonTextIsStandalone) {
  EXPECT_EQ(parse_json_text("[1, 2]", "a.json").size(), 2u);
  try {
    parse_json_text("[1,\n 2,,]", "a.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "a.json");
    EXPECT_EQ(e.where(), "2:4");
  }
}

}  // namespace
}  // namespace gibench

// ---------------------------------------------------------------------------------------
// The render frame (common/render_frame.h): positions relative to a far camera, in double.

namespace gibench {
namespace {

TEST(SceneRenderFrame, SceneNearTheOriginKeepsTheFloatsOfItsFile) {
  json j = base_scene();
  j["camera"]["position"] = {0.1, 1, -3.5};
  j["shapes"][0]["center"] = {0.3, 0.7, 5.1};
  const Scene scene = parse(j);
  EXPECT_EQ(scene.world_origin, dvec3(0.0));
  EXPECT_EQ(scene.camera.position, vec3(0.1f, 1.0f, -3.5f));
  EXPECT_EQ(scene.shapes[0].sphere.center, vec3(0.3f, 0.7f, 5.1f));
}

// The same scene as `base` (camera, a quad, a sphere, a point light and an instance), moved
// by `d` along every axis in its file.
json scene_moved_by(double d) {
  json j = base_scene();
  j["camera"] = {{"position", {d + 0.1, d + 1, d - 3.5}},
                 {"look_at", {d, d, d}},
                 {"fov_y", 40},
                 {"resolution", {8, 8}}};
  j["shapes"] = json::array(
      {sphere_shape({d + 0.3, d + 0.7, d + 5.1}, 0.25),
       {{"type", "quad"},
        {"material", "white"},
        {"vertices", {{d - 2, d, d - 2}, {d - 2, d, d + 2}, {d + 2, d, d + 2}, {d + 2, d, d - 2}}}},
       {{"type", "instance"},
        {"prototype", "ball"},
        {"transform", json::array({{{"scale", 0.5}}, {{"translate", {d + 1, d, d}}}})}}});
  j["prototypes"] = {{"ball", {{"shapes", json::array({sphere_shape({0, 0, 0}, 1.0)})}}}};
  j["lights"] = json::array(
      {{{"type", "point"}, {"position", {d + 1.25, d + 1.5, d - 1}}, {"intensity", {1, 1, 1}}}});
  return j;
}

TEST(SceneRenderFrame, FarSceneIsStoredRelativeToTheCameraInDouble) {
  const double d = 1e8;  // float spacing 8 here: in world floats the scene would collapse
  const Scene scene = parse(scene_moved_by(d));
  const dvec3 camera(d + 0.1, d + 1, d - 3.5);
  EXPECT_EQ(scene.world_origin, camera);
  EXPECT_EQ(scene.camera.position, vec3(0.0f));
  // Each position is world − camera, subtracted in double and rounded once.
  const auto relative = [&](double x, double y, double z) {
    return vec3(dvec3(d + x, d + y, d + z) - camera);
  };
  EXPECT_EQ(scene.shapes[0].sphere.center, relative(0.3, 0.7, 5.1));
  EXPECT_EQ(scene.shapes[1].mesh.positions[0], relative(-2, 0, -2));
  EXPECT_EQ(scene.shapes[1].mesh.positions[2], relative(2, 0, 2));
  EXPECT_EQ(scene.shapes[1].mesh.triangles.size(), 2u);
  EXPECT_EQ(scene.point_lights[0].position, relative(1.25, 1.5, -1));
  const vec4 instance_centre = scene.instances[0].object_to_world * vec4(0, 0, 0, 1);
  EXPECT_NEAR(glm::distance(vec3(instance_centre), relative(1, 0, 0)), 0.0f, 1e-6f);
  // The same scene moved 1e4 farther renders in the same coordinates; its content hash
  // differs only through the recorded origin.
  const Scene farther = parse(scene_moved_by(d + 1e4));
  EXPECT_EQ(farther.shapes[1].mesh.positions[0], scene.shapes[1].mesh.positions[0]);
  EXPECT_EQ(farther.world_origin - scene.world_origin, dvec3(1e4));
  EXPECT_NE(scene_content_hash(farther), scene_content_hash(scene));
}

TEST(SceneRenderFrame, CameraFarFromASceneAtTheOrigin) {
  json j = base_scene();
  j["camera"] = {
      {"position", {1e6, 0, 0}}, {"look_at", {0, 0, 0}}, {"fov_y", 1}, {"resolution", {8, 8}}};
  j["shapes"][0] = sphere_shape({0, 0, 0}, 1.0);
  const Scene scene = parse(j);
  EXPECT_EQ(scene.world_origin, dvec3(1e6, 0, 0));
  EXPECT_EQ(scene.shapes[0].sphere.center, vec3(-1e6f, 0, 0));
  // 16 × the scene's size is the threshold: a camera at 32 from a sphere of diameter 2 stays
  // in world coordinates, one at 33 does not.
  j["camera"]["position"] = {32, 0, 0};
  EXPECT_EQ(parse(j).world_origin, dvec3(0.0));
  j["camera"]["position"] = {33, 0, 0};
  EXPECT_EQ(parse(j).world_origin, dvec3(33, 0, 0));
}

}  // namespace
}  // namespace gibench

// ---------------------------------------------------------------------------------------
// Scene extent: Embree 3 reports false hits from about 1e11 from the origin.

namespace gibench {
namespace {

TEST(SceneExtent, FarGeometryIsRefusedNamingTheShape) {
  json j = base_scene();
  j["shapes"].push_back(sphere_shape({2e10, 0, 0}, 1.0));
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[1]");
  EXPECT_CONTAINS(e.detail(), "2e+10");
  EXPECT_CONTAINS(e.detail(), "Embree 3");
}

TEST(SceneExtent, FarInstanceIsRefusedNamingTheInstance) {
  json j = base_scene();
  j["prototypes"] = {{"ball", {{"shapes", json::array({sphere_shape({0, 0, 0}, 1.0)})}}}};
  j["shapes"].push_back({{"type", "instance"},
                         {"prototype", "ball"},
                         {"transform", json::array({{{"translate", {0, 0, 3e10}}}})}});
  const InputError e = error_of(j);
  EXPECT_EQ(e.where(), "shapes[1]");
  EXPECT_CONTAINS(e.detail(), "3e+10");
}

TEST(SceneExtent, FarCameraAndLightsAreRefused) {
  // The scene renders relative to a camera this far away (common/render_frame.h): what is
  // too far is then the sphere, 5e10 from the camera.
  json far_camera = base_scene();
  far_camera["camera"]["position"] = {0, -5e10, 0};
  const InputError e = error_of(far_camera);
  EXPECT_EQ(e.where(), "shapes[0]");
  EXPECT_CONTAINS(e.detail(), "from the camera");
  json far_light = base_scene();
  far_light["lights"] =
      json::array({{{"type", "point"}, {"position", {1e11, 0, 0}}, {"intensity", {1, 1, 1}}}});
  EXPECT_EQ(error_of(far_light).where(), "lights");
}

TEST(SceneExtent, FarFromTheOriginButNearTheCameraLoads) {
  json j = base_scene();
  j["camera"]["position"] = {3e12, 0, 0};
  j["shapes"][0] = sphere_shape({3e12, 0, 5}, 1.0);
  const Scene scene = parse(j);
  EXPECT_EQ(scene.world_origin, dvec3(3e12, 0, 0));
  EXPECT_EQ(scene.shapes[0].sphere.center, vec3(0, 0, 5));
}

TEST(SceneExtent, LargeButSafeScenesLoad) {
  // The scale sweep renders the Cornell box scaled by 1e7: coordinates up to ~5.6e9.
  json j = base_scene();
  j["shapes"][0] = sphere_shape({5e9, 0, 5e9}, 1e8);
  EXPECT_NO_THROW(parse(j));
}

}  // namespace
}  // namespace gibench
