// Mitsuba 3 XML export (common/mitsuba_xml_export.h, docs/scene-format.md "Exporting to
// Mitsuba 3"): every shipped scene that can be exported is written, read back by the importer
// (common/mitsuba_xml_loader.h) and compared with the original, field by field and by a
// deterministic path-traced image; every obstacle is refused with a message naming it and
// leaves no file behind.
//
// Mutations tried by hand (each made the tests named fail, and was reverted):
// - local +x = w × v in the camera's to_world instead of v × w (the handedness of Mitsuba's
//   camera frame): the camera reads back upside down, every RoundTrip case fails;
// - no `twosided` wrapper around diffuse, mirror and rough conductor: every RoundTrip case
//   fails on the importer's "one-sided BSDFs" warning (Mitsuba renders back faces black);
// - no face_normals on meshes without normals: every RoundTrip case fails (smooth normals
//   read back);
// - triangles written as (x, z, y): every RoundTrip case fails on the triangles;
// - fov from the half width instead of the half height: RoundTrip fails on the window of
//   caustic-point and glossy-plates (non-square images), and so does
//   MaterialsLightsAndBackgroundRoundTrip;
// - the importer counting roughdielectric as one-sided again:
//   MaterialsLightsAndBackgroundRoundTrip fails on its warning.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/mitsuba_xml_export.h"
#include "common/mitsuba_xml_loader.h"
#include "common/scene.h"
#include "common/scene_loader.h"
#include "tests/expect_contains.h"
#include "tests/scene_builders.h"
#include "tests/temp_dir.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = GIBENCH_SCENES_DIR;

struct TempDir : testing::TempDir {
  TempDir() : testing::TempDir("gibench_test_mitsuba_xml_export") {}
};

std::string read_text(const fs::path& file) {
  return read_text_file(file);
}

bool near(double a, double b, double relative) {
  return std::fabs(a - b) <= relative * std::max(1.0, std::max(std::fabs(a), std::fabs(b)));
}

::testing::AssertionResult near_vec(const vec3& a, const vec3& b, double relative) {
  for (int i = 0; i < 3; ++i)
    if (!near(a[i], b[i], relative))
      return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ", " << a.z << ") vs ("
                                           << b.x << ", " << b.y << ", " << b.z << ")";
  return ::testing::AssertionSuccess();
}

// Camera's v: the up vector made perpendicular to w (common/camera.cpp).
vec3 true_up(const CameraDesc& c) {
  const vec3 w = glm::normalize(c.direction);
  return glm::cross(glm::normalize(glm::cross(w, c.up)), w);
}

void expect_same_camera(const CameraDesc& a, const CameraDesc& b) {
  EXPECT_TRUE(near_vec(a.position, b.position, 1e-6));
  EXPECT_TRUE(near_vec(glm::normalize(a.direction), glm::normalize(b.direction), 1e-6));
  EXPECT_TRUE(near_vec(true_up(a), true_up(b), 1e-6));
  // The window at distance 1: the importer writes image_distance 1.
  EXPECT_NEAR(a.left / a.image_distance, b.left / b.image_distance, 1e-6);
  EXPECT_NEAR(a.right / a.image_distance, b.right / b.image_distance, 1e-6);
  EXPECT_NEAR(a.top / a.image_distance, b.top / b.image_distance, 1e-6);
  EXPECT_NEAR(a.bottom / a.image_distance, b.bottom / b.image_distance, 1e-6);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
}

void expect_same_material(const Material& a, const Material& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.kind, b.kind) << a.name;
  EXPECT_EQ(a.albedo, b.albedo) << a.name;
  if (a.kind == MaterialKind::Dielectric || a.kind == MaterialKind::RoughDielectric) {
    EXPECT_FLOAT_EQ(a.ior, b.ior) << a.name;
  }
  if (a.kind == MaterialKind::RoughConductor || a.kind == MaterialKind::RoughDielectric) {
    EXPECT_EQ(a.roughness, b.roughness) << a.name;
  }
}

// Shape by shape, with the materials they use (the export writes only used materials, so
// indices may differ).
void expect_same_shape_list(const Scene& a, const std::vector<Shape>& as, const Scene& b,
                            const std::vector<Shape>& bs) {
  ASSERT_EQ(as.size(), bs.size());
  for (size_t i = 0; i < as.size(); ++i) {
    SCOPED_TRACE("shape " + std::to_string(i));
    const Shape &s = as[i], &t = bs[i];
    ASSERT_EQ(s.kind, t.kind);
    expect_same_material(a.materials[s.material], b.materials[t.material]);
    EXPECT_EQ(s.emission, t.emission);
    EXPECT_EQ(s.two_sided_emission, t.two_sided_emission);
    if (s.kind == ShapeKind::Sphere) {
      EXPECT_EQ(s.sphere.center, t.sphere.center);
      EXPECT_EQ(s.sphere.radius, t.sphere.radius);
      continue;
    }
    EXPECT_EQ(s.mesh.positions, t.mesh.positions);  // float32 in the PLY: exact
    EXPECT_EQ(s.mesh.triangles, t.mesh.triangles);
    ASSERT_EQ(s.mesh.normals.size(), t.mesh.normals.size());
    for (size_t n = 0; n < s.mesh.normals.size(); ++n)
      EXPECT_TRUE(near_vec(s.mesh.normals[n], t.mesh.normals[n], 1e-6));
  }
}

// The top-level shapes, then the prototypes (shapegroups) and the instances placing them.
void expect_same_shapes(const Scene& a, const Scene& b) {
  expect_same_shape_list(a, a.shapes, b, b.shapes);
  ASSERT_EQ(a.prototypes.size(), b.prototypes.size());
  for (size_t p = 0; p < a.prototypes.size(); ++p) {
    SCOPED_TRACE("prototype " + a.prototypes[p].name);
    expect_same_shape_list(a, a.prototypes[p].shapes, b, b.prototypes[p].shapes);
  }
  ASSERT_EQ(a.instances.size(), b.instances.size());
  for (size_t i = 0; i < a.instances.size(); ++i) {
    EXPECT_EQ(a.instances[i].prototype, b.instances[i].prototype);
    for (int c = 0; c < 4; ++c)
      EXPECT_TRUE(near_vec(vec3(a.instances[i].object_to_world[c]),
                           vec3(b.instances[i].object_to_world[c]), 1e-6))
          << "instance " << i << " column " << c;
  }
}

void expect_same_lights(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.point_lights.size(), b.point_lights.size());
  for (size_t i = 0; i < a.point_lights.size(); ++i) {
    EXPECT_EQ(a.point_lights[i].position, b.point_lights[i].position);
    EXPECT_EQ(a.point_lights[i].intensity, b.point_lights[i].intensity);
  }
  ASSERT_EQ(a.directional_lights.size(), b.directional_lights.size());
  for (size_t i = 0; i < a.directional_lights.size(); ++i) {
    EXPECT_TRUE(
        near_vec(a.directional_lights[i].direction, b.directional_lights[i].direction, 1e-7));
    EXPECT_EQ(a.directional_lights[i].irradiance, b.directional_lights[i].irradiance);
  }
  EXPECT_EQ(a.background, b.background);
}

// Warnings that say the export lost something (the importer notes the sampler and the
// integrator it ignores; nothing else may be said).
void expect_no_loss_warnings(const Scene& imported) {
  for (const std::string& w : imported.load_report.warnings)
    EXPECT_TRUE(w.find("ignored") != std::string::npos) << w;
}

Scene export_and_import(const Scene& scene, const fs::path& xml) {
  export_mitsuba_xml(scene, xml);
  return load_mitsuba_xml_scene(xml);
}

// A quarter of the resolution (same window, still square pixels) for a fast render.
Scene shrunk(Scene scene) {
  scene.camera.width = std::max(1, scene.camera.width / 4);
  scene.camera.height = std::max(1, scene.camera.height / 4);
  return scene;
}

// --- round trips of the shipped scenes -------------------------------------------------------

class RoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(RoundTrip, ImportsToTheSameSceneAndImage) {
  TempDir dir;
  const Scene original = load_scene(kScenes / (std::string(GetParam()) + ".json"));
  ASSERT_TRUE(mitsuba_export_obstacles(original).empty());
  const Scene imported = export_and_import(original, dir.path() / "scene.xml");
  expect_same_camera(original.camera, imported.camera);
  expect_same_shapes(original, imported);
  expect_same_lights(original, imported);
  expect_no_loss_warnings(imported);
  EXPECT_EQ(imported.world_origin, original.world_origin);

  // The same seed on the same geometry traces the same paths. The camera basis is rebuilt in
  // float from the orthogonalised up vector (the importer cannot be given the original one)
  // and the fov is rewritten in degrees, so rays may differ in their last bits: a few paths
  // that graze an edge go elsewhere, every other pixel agrees to float rounding.
  const Film a = testing::render(shrunk(original), "path", 4, 17);
  const Film b = testing::render(shrunk(imported), "path", 4, 17);
  double sum_a = 0.0, sum_b = 0.0;
  int identical = 0, close = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const dvec3 pa = a.mean(x, y), pb = b.mean(x, y);
      sum_a += pa.x + pa.y + pa.z;
      sum_b += pb.x + pb.y + pb.z;
      if (pa == pb) ++identical;
      if (glm::length(pa - pb) <= 1e-4 * std::max(1e-3, glm::length(pa))) ++close;
    }
  const int pixels = a.width() * a.height();
  std::printf("%s: %d of %d pixels identical, %d within 1e-4, image sums %.9g vs %.9g\n",
              GetParam(), identical, pixels, close, sum_a, sum_b);
  EXPECT_GT(sum_a, 0.0);
  EXPECT_NEAR(sum_a, sum_b, 1e-4 * sum_a);
  EXPECT_GE(close, pixels * 97 / 100) << "pixels within 1e-4 of each other";
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, RoundTrip,
                         ::testing::Values("cornell-box", "cornell-spheres", "door-ajar",
                                           "glass-table", "caustic-point", "glossy-plates",
                                           "torus-instances"),
                         [](const auto& test) {
                           std::string name = test.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

// --- what is written ------------------------------------------------------------------------

TEST(MitsubaExport, WritesTheFilesItReturnsAndNoOthers) {
  TempDir dir;
  const Scene scene = load_scene(kScenes / "cornell-spheres.json");
  const auto written = export_mitsuba_xml(scene, dir.path() / "spheres.xml");
  ASSERT_EQ(written.size(), 7u);  // six quads and the XML; the spheres are analytic
  EXPECT_EQ(written.back(), dir.path() / "spheres.xml");
  EXPECT_EQ(written.front().parent_path(), dir.path() / "spheres-meshes");
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir.path()))
    if (entry.is_regular_file()) ++files;
  EXPECT_EQ(files, written.size());  // no temporary file left
  const std::string xml = read_text(dir.path() / "spheres.xml");
  EXPECT_CONTAINS(xml, "<default name=\"spp\" value=\"64\" />");
  EXPECT_CONTAINS(xml, "<default name=\"max_depth\" value=\"65\" />");
  EXPECT_CONTAINS(xml, "<default name=\"rr_depth\" value=\"5\" />");
  EXPECT_CONTAINS(xml, "value=\"spheres-meshes/shape-0.ply\"");
  EXPECT_CONTAINS(xml, "<string name=\"fov_axis\" value=\"y\" />");
  EXPECT_CONTAINS(xml, "<rfilter type=\"box\" />");
}

TEST(MitsubaExport, ShadingNormalsRoundTripAndFlatMeshesStayFlat) {
  TempDir dir;
  Scene scene;
  scene.camera = testing::make_camera(vec3(0, 0, -3), vec3(0, 0, 1), 40.0f, 8, 8);
  const uint32_t m = testing::add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Shape smooth = testing::make_triangle(vec3(-1, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), m);
  smooth.mesh.normals = {glm::normalize(vec3(-0.3f, 0.1f, -1)), glm::normalize(vec3(0.3f, 0, -1)),
                         glm::normalize(vec3(0, 0.3f, -1))};
  scene.shapes.push_back(smooth);
  scene.shapes.push_back(
      testing::make_quad(vec3(-2, -1, 1), vec3(2, -1, 1), vec3(2, 2, 1), vec3(-2, 2, 1), m));
  const Scene imported = export_and_import(scene, dir.path() / "n.xml");
  expect_same_shapes(scene, imported);
  EXPECT_TRUE(imported.shapes[1].mesh.normals.empty());
}

TEST(MitsubaExport, MaterialsLightsAndBackgroundRoundTrip) {
  TempDir dir;
  Scene scene;
  scene.camera =
      testing::make_camera(vec3(1, 2, -3), vec3(0.1f, -0.2f, 1), 35.0f, 12, 8, vec3(0.1f, 1, 0));
  const uint32_t mirror =
      testing::add_material(scene, MaterialKind::Mirror, Color(0.9f, 0.8f, 0.7f));
  uint32_t rough_glass =
      testing::add_material(scene, MaterialKind::RoughDielectric, Color(1.0f), 1.33f);
  scene.materials[rough_glass].roughness = 0.25f;
  uint32_t rough_metal = testing::add_material(scene, MaterialKind::RoughConductor, Color(1.0f));
  scene.materials[rough_metal].roughness = 0.125f;
  // Characters XML must escape, in a material name that becomes a Mitsuba id.
  scene.materials[mirror].name = "a <mirror> & \"quotes\"";
  scene.shapes.push_back(testing::make_sphere(vec3(0.1f, 0.2f, 0.3f), 0.7f, mirror));
  scene.shapes.push_back(testing::make_sphere(vec3(-1, 0, 2), 0.3f, rough_glass));
  scene.shapes.push_back(testing::make_quad(vec3(-2, -1, 1), vec3(2, -1, 1), vec3(2, 2, 1),
                                            vec3(-2, 2, 1), rough_metal));
  scene.shapes.back().emission = Color(2.0f, 1.0f, 0.5f);
  scene.point_lights.push_back({vec3(0.5f, 3, -1), Color(10, 20, 30)});
  scene.directional_lights.push_back({glm::normalize(vec3(1, -2, 0.5f)), Color(0.25f, 0.5f, 1)});
  scene.background = Color(0.1f, 0.2f, 0.3f);
  const Scene imported = export_and_import(scene, dir.path() / "m.xml");
  expect_same_camera(scene.camera, imported.camera);
  expect_same_shapes(scene, imported);
  expect_same_lights(scene, imported);
  expect_no_loss_warnings(imported);
}

TEST(MitsubaExport, SaysWhichRenderFrameItWritesIn) {
  TempDir dir;
  Scene scene = load_scene(kScenes / "cornell-box.json");
  scene.world_origin = dvec3(1e6, 0, -2.5);
  export_mitsuba_xml(scene, dir.path() / "far.xml");
  EXPECT_CONTAINS(read_text(dir.path() / "far.xml"), "the world position minus (1000000, 0, -2.5)");
}

// What is written for prototypes; the round trip of scenes/torus-instances.json above reads
// shapegroups and instances back.
TEST(MitsubaExport, WritesPrototypesAsShapegroupsAndInstances) {
  TempDir dir;
  Scene scene;
  scene.camera = testing::make_camera(vec3(0, 0, -5), vec3(0, 0, 1), 40.0f, 8, 8);
  const uint32_t m = testing::add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  Prototype p;
  p.name = "pair";
  p.shapes.push_back(testing::make_sphere(vec3(0), 0.5f, m));
  p.shapes.push_back(testing::make_triangle(vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), m));
  scene.prototypes.push_back(p);
  Instance a, b;
  b.object_to_world = glm::translate(mat4(1.0f), vec3(2, 0, 0));
  scene.instances = {a, b};
  const auto written = export_mitsuba_xml(scene, dir.path() / "i.xml");
  EXPECT_EQ(written.size(), 2u);
  EXPECT_TRUE(fs::exists(dir.path() / "i-meshes" / "prototype-0-shape-1.ply"));
  const std::string xml = read_text(dir.path() / "i.xml");
  EXPECT_CONTAINS(xml, "<shape type=\"shapegroup\" id=\"shapegroup-pair\">");
  EXPECT_CONTAINS(xml, "<ref id=\"shapegroup-pair\" />");
  EXPECT_CONTAINS(xml, "<matrix value=\"1 0 0 2 0 1 0 0 0 0 1 0 0 0 0 1\" />");
}

// scenes/torus-instances.json places a tessellated torus (an OBJ mesh) by instances: it
// exports, as one shapegroup and three instances.
TEST(MitsubaExport, ShippedTorusInstances) {
  TempDir dir;
  const Scene scene = load_scene(kScenes / "torus-instances.json");
  ASSERT_TRUE(mitsuba_export_obstacles(scene).empty());
  const auto written = export_mitsuba_xml(scene, dir.path() / "t.xml");
  EXPECT_EQ(written.size(), 4u);  // floor, lamp, the prototype's torus mesh, the XML
  const std::string xml = read_text(dir.path() / "t.xml");
  size_t instances = 0;
  for (size_t at = xml.find("type=\"instance\""); at != std::string::npos;
       at = xml.find("type=\"instance\"", at + 1))
    ++instances;
  EXPECT_EQ(instances, 3u);
  EXPECT_CONTAINS(xml, "<shape type=\"shapegroup\" id=\"shapegroup-torus\">");
  EXPECT_CONTAINS(xml, "<emitter type=\"point\">");
}

// --- obstacles ------------------------------------------------------------------------------

// The InputError of exporting `scene` into an empty folder, which must stay empty.
std::string refusal(const Scene& scene) {
  TempDir dir;
  std::string message;
  try {
    export_mitsuba_xml(scene, dir.path() / "x.xml");
    ADD_FAILURE() << "exported a scene with an obstacle";
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir.path())) << "wrote something";
  EXPECT_CONTAINS(message, "nothing was written");
  return message;
}

Scene one_sphere_scene() {
  Scene scene;
  scene.source_file = "built.json";
  scene.camera = testing::make_camera(vec3(0, 0, -5), vec3(0, 0, 1), 40.0f, 8, 8);
  const uint32_t m = testing::add_material(scene, MaterialKind::Diffuse, Color(0.5f));
  scene.shapes.push_back(testing::make_sphere(vec3(0), 1.0f, m));
  return scene;
}

TEST(MitsubaExportObstacles, ShippedTwoSidedFurnace) {
  const std::string furnace = refusal(load_scene(kScenes / "furnace.json"));
  EXPECT_CONTAINS(furnace, "furnace.json");
  EXPECT_CONTAINS(furnace, "shapes[0]: two-sided emission");
}

TEST(MitsubaExportObstacles, AnalyticTorus) {
  Scene scene = one_sphere_scene();
  Shape torus;
  torus.kind = ShapeKind::Torus;
  torus.json_path = "shapes[1]";
  scene.shapes.push_back(torus);
  EXPECT_CONTAINS(refusal(scene), "shapes[1]: an analytic torus");
  // In a prototype too.
  scene.shapes.pop_back();
  scene.prototypes.push_back(Prototype{"ring", {torus}});
  scene.instances.push_back(Instance{});
  EXPECT_CONTAINS(refusal(scene), "prototypes.ring.shapes[1]: an analytic torus");
}

TEST(MitsubaExportObstacles, RoughConductorWithFresnel) {
  Scene scene = one_sphere_scene();
  scene.materials[0].kind = MaterialKind::RoughConductor;
  scene.materials[0].albedo = Color(0.95f, 0.64f, 0.54f);
  scene.materials[0].roughness = 0.2f;
  EXPECT_CONTAINS(refusal(scene), "materials.material0: a rough conductor with reflectance");
  // A material no shape uses is not written, and is no obstacle.
  scene.materials[0].albedo = Color(1.0f);
  testing::add_material(scene, MaterialKind::RoughConductor, Color(0.5f));
  EXPECT_TRUE(mitsuba_export_obstacles(scene).empty());
}

TEST(MitsubaExportObstacles, EmitterInAPrototype) {
  Scene scene = one_sphere_scene();
  Prototype p;
  p.name = "lamp";
  p.shapes.push_back(testing::make_sphere(vec3(0), 0.5f, 0));
  p.shapes.back().emission = Color(1.0f);
  scene.prototypes.push_back(p);
  scene.instances.push_back(Instance{});
  EXPECT_CONTAINS(refusal(scene), "prototypes.lamp.test sphere: an emitter inside a prototype");
}

TEST(MitsubaExportObstacles, EmittingMeshWithShadingNormals) {
  Scene scene = one_sphere_scene();
  Shape t = testing::make_triangle(vec3(0), vec3(1, 0, 0), vec3(0, 1, 0), 0);
  t.mesh.normals.assign(3, vec3(0, 0, 1));
  t.emission = Color(1.0f);
  scene.shapes.push_back(t);
  EXPECT_CONTAINS(refusal(scene), "an emitting mesh with shading normals");
}

TEST(MitsubaExportObstacles, NonSquarePixelsAndOffCentreWindows) {
  Scene scene = one_sphere_scene();
  scene.camera.width = 16;  // the window stays square
  EXPECT_CONTAINS(refusal(scene), "camera: non-square pixels");
  scene = one_sphere_scene();
  scene.camera.left += 0.1f;
  scene.camera.right += 0.1f;
  EXPECT_CONTAINS(refusal(scene), "camera: the image window is off-centre");
}

TEST(MitsubaExportObstacles, ListsEveryObstacle) {
  Scene scene = load_scene(kScenes / "furnace.json");
  scene.camera.height = 7;
  const std::string message = refusal(scene);
  EXPECT_CONTAINS(message, "2 obstacles");
  EXPECT_CONTAINS(message, "non-square pixels");
  EXPECT_CONTAINS(message, "two-sided emission");
}

TEST(MitsubaExport, AFailedWriteRemovesWhatItWrote) {
  TempDir dir;
  const Scene scene = load_scene(kScenes / "cornell-box.json");
  // The XML's place is taken by a non-empty folder: the meshes are written, the XML cannot be.
  fs::create_directories(dir.path() / "box.xml" / "inside");
  EXPECT_ANY_THROW(export_mitsuba_xml(scene, dir.path() / "box.xml"));
  const fs::path meshes = dir.path() / "box-meshes";
  EXPECT_TRUE(!fs::exists(meshes) || fs::is_empty(meshes));
}

}  // namespace
}  // namespace gibench
