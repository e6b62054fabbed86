// Mitsuba 3 XML import (common/mitsuba_xml_loader.h, docs/scene-format.md "Mitsuba 3 XML
// scenes"): one scene per supported element, transforms in document order, errors with
// file:line:column, and the hand-written XML Cornell box against scenes/cornell-box.json.
// Error tests assert on what the message says, not only that it throws.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "common/input_error.h"
#include "common/mitsuba_xml_loader.h"
#include "common/ply_mesh.h"
#include "common/scene.h"
#include "common/scene_loader.h"
#include "tests/expect_contains.h"
#include "tests/temp_dir.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = GIBENCH_SCENES_DIR;

// A TempDir named after this test binary.
struct TempDir : testing::TempDir {
  TempDir() : testing::TempDir("gibench_test_mitsuba_xml") {}
};

const char* const kSensor = R"(
  <sensor type="perspective">
    <float name="fov" value="90"/>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="4"/></film>
  </sensor>)";

// A scene with the standard sensor and `body`.
std::string scene_xml(const std::string& body) {
  return std::string("<scene version=\"3.0.0\">") + kSensor + body + "\n</scene>\n";
}

Scene parse(const std::string& xml, const fs::path& file = "test.xml") {
  return parse_mitsuba_xml_scene(xml, file);
}

// The InputError message of loading `xml` (fails the test if it loads).
std::string error_of(const std::string& xml, const fs::path& file = "test.xml") {
  try {
    parse(xml, file);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return {};
}

void expect_near(const vec3& a, const vec3& b, float tolerance = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

vec3 face_normal(const Shape& s, size_t t) {
  const glm::uvec3 tri = s.mesh.triangles[t];
  const auto& p = s.mesh.positions;
  return glm::normalize(glm::cross(p[tri.y] - p[tri.x], p[tri.z] - p[tri.x]));
}

// --- sensor, film --------------------------------------------------------------------------

TEST(MitsubaXmlSensor, FovAlongXAndResolution) {
  const Scene s = parse(scene_xml(""));
  EXPECT_EQ(s.camera.width, 8);
  EXPECT_EQ(s.camera.height, 4);
  EXPECT_FLOAT_EQ(s.camera.right, 1.0f);  // tan(45°): fov_axis x is Mitsuba's default
  EXPECT_FLOAT_EQ(s.camera.top, 0.5f);
  expect_near(s.camera.direction, {0, 0, 1});
}

TEST(MitsubaXmlSensor, FovAxes) {
  const auto extents = [](const std::string& axis, int w, int h) {
    const Scene s = parse(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\">"
        "<float name=\"fov\" value=\"90\"/><string name=\"fov_axis\" value=\"" +
        axis + "\"/><film type=\"hdrfilm\"><integer name=\"width\" value=\"" + std::to_string(w) +
        "\"/><integer name=\"height\" value=\"" + std::to_string(h) +
        "\"/></film></sensor></scene>");
    return std::make_pair(s.camera.right, s.camera.top);
  };
  EXPECT_EQ(extents("y", 8, 4), std::make_pair(2.0f, 1.0f));
  EXPECT_EQ(extents("smaller", 8, 4), std::make_pair(2.0f, 1.0f));
  EXPECT_EQ(extents("larger", 8, 4), std::make_pair(1.0f, 0.5f));
  EXPECT_EQ(extents("smaller", 4, 8), std::make_pair(1.0f, 2.0f));
  const auto [r, t] = extents("diagonal", 3, 4);  // half-diagonal tan(45°) = 1: 3-4-5
  EXPECT_FLOAT_EQ(r, 0.6f);
  EXPECT_FLOAT_EQ(t, 0.8f);
}

TEST(MitsubaXmlSensor, LookAtGivesPositionDirectionAndUp) {
  const Scene s = parse(R"(<scene version="3.0.0"><sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="1, 2, 3" target="1, 2, 13" up="0, 1, 0"/></transform>
    </sensor></scene>)");
  // No geometry: the render frame is centred on the camera (common/render_frame.h).
  expect_near(vec3(s.world_origin) + s.camera.position, {1, 2, 3});
  expect_near(s.camera.direction, {0, 0, 1});
  expect_near(s.camera.up, {0, 1, 0});
  EXPECT_EQ(s.camera.width, 768);  // Mitsuba's default film
  EXPECT_EQ(s.camera.height, 576);
}

TEST(MitsubaXmlSensor, IgnoredParametersAreReported) {
  const Scene s = parse(R"(<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective"><float name="fov" value="40"/><float name="near_clip" value="0.01"/>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    <film type="hdrfilm"><rfilter type="gaussian"/></film></sensor></scene>)");
  std::string all;
  for (const auto& w : s.load_report.warnings) all += w + "\n";
  EXPECT_CONTAINS(all, "max_depth 8");
  EXPECT_CONTAINS(all, "near_clip = 0.01 ignored");
  EXPECT_CONTAINS(all, "sample_count 64");
  EXPECT_CONTAINS(all, "<rfilter type=\"gaussian\"> ignored");
}

TEST(MitsubaXmlSensor, MirroredOrSkewedCameraIsRefused) {
  EXPECT_CONTAINS(error_of(R"(<scene version="3.0.0"><sensor type="perspective">
    <float name="fov" value="40"/><transform name="to_world"><scale x="-1"/></transform>
    </sensor></scene>)"),
                  "test.xml: 1:24: <sensor type=\"perspective\">: to_world mirrors the camera");
  EXPECT_CONTAINS(error_of(R"(<scene version="3.0.0"><sensor type="perspective">
    <float name="fov" value="40"/><transform name="to_world"><scale x="2"/></transform>
    </sensor></scene>)"),
                  "non-uniform scale");
}

// --- transforms ----------------------------------------------------------------------------

// A sphere centred at (1, 0, 0) with radius 1, under `ops`.
std::pair<vec3, float> placed_sphere(const std::string& ops) {
  const Scene s = parse(scene_xml(R"(<shape type="sphere"><point name="center" x="1"/>
    <transform name="to_world">)" +
                                  ops + "</transform></shape>"));
  return {s.shapes.at(0).sphere.center, s.shapes.at(0).sphere.radius};
}

TEST(MitsubaXmlTransform, LaterOpsApplyAfterEarlierOnes) {
  // scale then translate: 2·(1, 0, 0) + (1, 0, 0).
  auto [c1, r1] = placed_sphere(R"(<scale value="2"/><translate x="1"/>)");
  expect_near(c1, {3, 0, 0});
  EXPECT_FLOAT_EQ(r1, 2.0f);
  // translate then scale: 2·((1, 0, 0) + (1, 0, 0)).
  auto [c2, r2] = placed_sphere(R"(<translate x="1"/><scale value="2"/>)");
  expect_near(c2, {4, 0, 0});
  // rotate 90° about +z (right-handed) maps +x to +y, then translate.
  auto [c3, r3] = placed_sphere(R"(<rotate z="1" angle="90"/><translate value="0, 0, 5"/>)");
  expect_near(c3, {0, 1, 5});
  // matrix rows: the translation is the last column.
  auto [c4, r4] = placed_sphere(R"(<matrix value="1 0 0 10  0 1 0 20  0 0 1 30  0 0 0 1"/>)");
  expect_near(c4, {11, 20, 30});
  (void)r2, (void)r3, (void)r4;
}

TEST(MitsubaXmlTransform, RectangleUnderMatrixAndFlip) {
  const Scene s = parse(scene_xml(R"(<shape type="rectangle"><transform name="to_world">
    <rotate x="1" angle="-90"/><scale value="2"/><translate y="3"/></transform></shape>
    <shape type="rectangle"><boolean name="flip_normals" value="true"/></shape>)"));
  ASSERT_EQ(s.shapes.size(), 2u);
  const Shape& r = s.shapes[0];
  ASSERT_EQ(r.mesh.triangles.size(), 2u);
  expect_near(face_normal(r, 0), {0, 1, 0});  // +z rotated −90° about x faces +y
  for (const vec3& p : r.mesh.positions) {
    EXPECT_NEAR(p.y, 3.0f, 1e-5f);
    EXPECT_NEAR(std::fabs(p.x), 2.0f, 1e-5f);
  }
  expect_near(face_normal(s.shapes[1], 0), {0, 0, -1});
  expect_near(face_normal(s.shapes[1], 1), {0, 0, -1});
}

// --- shapes --------------------------------------------------------------------------------

TEST(MitsubaXmlShapes, CubeFacesOutwards) {
  const Scene s = parse(scene_xml(R"(<shape type="cube"/>)"));
  const Shape& c = s.shapes.at(0);
  ASSERT_EQ(c.mesh.triangles.size(), 12u);
  for (size_t t = 0; t < 12; ++t) {
    const glm::uvec3 tri = c.mesh.triangles[t];
    const vec3 centre =
        (c.mesh.positions[tri.x] + c.mesh.positions[tri.y] + c.mesh.positions[tri.z]) / 3.0f;
    EXPECT_GT(glm::dot(face_normal(c, t), centre), 0.0f) << "triangle " << t;
  }
  EXPECT_TRUE(c.mesh.normals.empty());
}

TEST(MitsubaXmlShapes, DiskIsATriangleFan) {
  const Scene s = parse(scene_xml(R"(<shape type="disk"/>)"));
  const Shape& d = s.shapes.at(0);
  EXPECT_EQ(d.mesh.triangles.size(), 128u);
  for (size_t t = 0; t < d.mesh.triangles.size(); ++t) expect_near(face_normal(d, t), {0, 0, 1});
}

TEST(MitsubaXmlShapes, ShapegroupsPlacedByInstances) {
  // A group's shapes keep their own to_world (object space); each instance's to_world
  // places the group; the group itself is not drawn.
  const Scene s = parse(scene_xml(R"(
    <shape type="shapegroup" id="pair">
      <shape type="sphere"><float name="radius" value="0.5"/></shape>
      <shape type="rectangle"><transform name="to_world"><translate value="0 0 1"/></transform></shape>
    </shape>
    <shape type="instance"><ref id="pair"/></shape>
    <shape type="instance"><ref id="pair"/>
      <transform name="to_world"><scale value="2"/><translate value="3 0 0"/></transform>
    </shape>)"));
  EXPECT_TRUE(s.shapes.empty());
  ASSERT_EQ(s.prototypes.size(), 1u);
  EXPECT_EQ(s.prototypes[0].name, "pair");
  ASSERT_EQ(s.prototypes[0].shapes.size(), 2u);
  EXPECT_EQ(s.prototypes[0].shapes[0].kind, ShapeKind::Sphere);
  expect_near(s.prototypes[0].shapes[1].mesh.positions.at(0), {-1, -1, 1});
  ASSERT_EQ(s.instances.size(), 2u);
  EXPECT_EQ(s.instances[0].object_to_world, mat4(1.0f));
  expect_near(vec3(s.instances[1].object_to_world * vec4(1, 0, 0, 1)), {5, 0, 0});
}

TEST(MitsubaXmlShapes, ShapegroupMistakesAreErrors) {
  EXPECT_CONTAINS(
      error_of(scene_xml("\n<shape type=\"shapegroup\"><shape type=\"cube\"/></shape>")),
      "test.xml: 6:1: <shape type=\"shapegroup\">: a shapegroup needs an id");
  EXPECT_CONTAINS(error_of(scene_xml(R"(<shape type="shapegroup" id="g"><shape type="cube">
      <emitter type="area"/></shape></shape>)")),
                  "a shape in a shapegroup cannot emit");
  EXPECT_CONTAINS(error_of(scene_xml(R"(<shape type="shapegroup" id="g"><shape type="cube"/></shape>
      <shape type="shapegroup" id="h"><shape type="instance"><ref id="g"/></shape></shape>)")),
                  "one level of instancing");
  EXPECT_CONTAINS(error_of(scene_xml(R"(<bsdf type="diffuse" id="b"/>
      <shape type="instance"><ref id="b"/></shape>)")),
                  "exactly one shapegroup");
  EXPECT_CONTAINS(error_of(scene_xml(R"(<shape type="cube" id="c"/>
      <shape type="instance"><ref id="c"/></shape>)")),
                  "must refer to a <shape type=\"shapegroup\">");
}

TEST(MitsubaXmlShapes, SphereDefaultsAndDefaultMaterial) {
  const Scene s =
      parse(scene_xml(R"(<shape type="sphere"><float name="radius" value="0.5"/></shape>)"));
  ASSERT_EQ(s.shapes.at(0).kind, ShapeKind::Sphere);
  EXPECT_FLOAT_EQ(s.shapes[0].sphere.radius, 0.5f);
  const Material& m = s.materials.at(s.shapes[0].material);
  EXPECT_EQ(m.kind, MaterialKind::Diffuse);
  expect_near(m.albedo, vec3(0.5f));
  // The default material is one-sided in Mitsuba: said.
  ASSERT_FALSE(s.load_report.warnings.empty());
  EXPECT_CONTAINS(s.load_report.warnings.back(), "one-sided");
}

TEST(MitsubaXmlShapes, ObjWithComputedOrFaceNormals) {
  TempDir dir;
  // A tent: two triangles sharing an edge, no vn lines.
  dir.write("m/tent.obj", "v -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 3 2\nf 3 4 2\n");
  const auto xml = [](const std::string& extra) {
    return scene_xml(R"(<shape type="obj"><string name="filename" value="m/tent.obj"/>)" + extra +
                     "</shape>");
  };
  const Scene smooth = parse(xml(""), dir.write("a.xml", ""));
  ASSERT_EQ(smooth.shapes.at(0).mesh.normals.size(), 4u);  // Mitsuba's default: smooth
  const Scene flat =
      parse(xml(R"(<boolean name="face_normals" value="true"/>)"), dir.write("b.xml", ""));
  EXPECT_TRUE(flat.shapes.at(0).mesh.normals.empty());
  EXPECT_EQ(flat.shapes.at(0).mesh.triangles.size(), 2u);
}

std::string ply_header(const std::string& format, int vertices, int faces, bool normals) {
  std::string h = "ply\nformat " + format + " 1.0\ncomment test\nelement vertex " +
                  std::to_string(vertices) +
                  "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
  h += "element face " + std::to_string(faces) +
       "\nproperty list uchar int vertex_indices\nend_header\n";
  return h;
}

TEST(MitsubaXmlShapes, PlyAsciiAndBinaryAgree) {
  const std::string ascii =
      ply_header("ascii", 4, 1, false) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  std::string binary = ply_header("binary_little_endian", 4, 1, false);
  const float xyz[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  binary.append(reinterpret_cast<const char*>(xyz), sizeof xyz);  // the test host is little-endian
  binary += static_cast<char>(4);
  for (int32_t i : {0, 1, 2, 3}) binary.append(reinterpret_cast<const char*>(&i), 4);
  // The same quad big-endian, with double coordinates and short indices.
  std::string big =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty double x\n"
      "property double y\nproperty double z\nelement face 1\n"
      "property list uchar short vertex_indices\nend_header\n";
  for (const float f : xyz) {
    const double d = f;
    unsigned char raw[8];
    std::memcpy(raw, &d, 8);
    for (int i = 7; i >= 0; --i) big += static_cast<char>(raw[i]);
  }
  big += static_cast<char>(4);
  for (const char i : {0, 1, 2, 3}) big += std::string{'\0', i};
  EXPECT_EQ(parse_ply_mesh(big, "big.ply").triangles.size(), 2u);
  EXPECT_EQ(parse_ply_mesh(big, "big.ply").positions, parse_ply_mesh(ascii, "a.ply").positions);
  const TriangleMesh a = parse_ply_mesh(ascii, "a.ply");
  const TriangleMesh b = parse_ply_mesh(binary, "b.ply");
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
  ASSERT_EQ(a.triangles.size(), 2u);  // a quad becomes a fan of two

  TempDir dir;
  dir.write("q.ply", binary);
  const Scene s = parse(scene_xml(R"(<shape type="ply"><string name="filename" value="q.ply"/>
    <boolean name="face_normals" value="true"/></shape>)"),
                        dir.write("s.xml", ""));
  EXPECT_EQ(s.shapes.at(0).mesh.triangles.size(), 2u);
}

TEST(MitsubaXmlShapes, BrokenPlyFilesAreErrors) {
  const std::string good =
      ply_header("ascii", 3, 1, true) + "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
  EXPECT_NO_THROW(parse_ply_mesh(good, "g.ply"));
  // An element with no properties holds no data: a huge count must not loop (found by
  // reading the reader for hangs before fuzzing it).
  std::string empty_element = good;
  empty_element.insert(empty_element.find("end_header"), "element nothing 1000000000000000\n");
  EXPECT_NO_THROW(parse_ply_mesh(empty_element, "e.ply"));
  const auto error = [](const std::string& bytes) {
    try {
      parse_ply_mesh(bytes, "bad.ply");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_CONTAINS(error(good.substr(0, good.find("end_header"))), "no end_header line");
  EXPECT_CONTAINS(error(good.substr(0, 60)), "bad.ply: line 5: expected \"property <type>");
  EXPECT_CONTAINS(error(ply_header("ascii", 3, 1, false) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                  "face index 7 is out of range");
  EXPECT_CONTAINS(
      error(ply_header("ascii", 3, 1, false) + "0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n"),
      "bad.ply: line 12: expected a finite number for vertex 1 property 'y', got \"zz\"");
  EXPECT_CONTAINS(error(ply_header("ascii", 3, 1, false) + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n"),
                  "the file ends");
  std::string truncated = ply_header("binary_little_endian", 3, 1, false);
  truncated.append(20, '\0');
  EXPECT_CONTAINS(error(truncated), "truncated binary data");
  EXPECT_CONTAINS(
      error(ply_header("ascii", 3, 1, true) + "0 0 0 0 0 0\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"),
      "zero-length or non-finite normal");
}

// --- BSDFs ---------------------------------------------------------------------------------

Material material_of(const std::string& bsdf) {
  const Scene s = parse(scene_xml("<shape type=\"rectangle\">" + bsdf + "</shape>"));
  return s.materials.at(s.shapes.at(0).material);
}

TEST(MitsubaXmlBsdfs, Mapping) {
  Material m =
      material_of(R"(<bsdf type="diffuse"><rgb name="reflectance" value="0.1 0.2 0.3"/></bsdf>)");
  EXPECT_EQ(m.kind, MaterialKind::Diffuse);
  expect_near(m.albedo, {0.1f, 0.2f, 0.3f});
  m = material_of(
      R"(<bsdf type="twosided"><bsdf type="diffuse"><spectrum name="reflectance" value="0.25"/></bsdf></bsdf>)");
  EXPECT_EQ(m.kind, MaterialKind::Diffuse);
  expect_near(m.albedo, vec3(0.25f));
  m = material_of(R"(<bsdf type="conductor"/>)");
  EXPECT_EQ(m.kind, MaterialKind::Mirror);
  expect_near(m.albedo, vec3(1.0f));
  m = material_of(
      R"(<bsdf type="conductor"><float name="specular_reflectance" value="0.8"/></bsdf>)");
  expect_near(m.albedo, vec3(0.8f));
  m = material_of(R"(<bsdf type="dielectric"/>)");  // bk7 in air
  EXPECT_EQ(m.kind, MaterialKind::Dielectric);
  EXPECT_NEAR(m.ior, 1.5046 / 1.000277, 1e-6);
  m = material_of(
      R"(<bsdf type="dielectric"><string name="int_ior" value="water"/><float name="ext_ior" value="1"/></bsdf>)");
  EXPECT_NEAR(m.ior, 1.333, 1e-6);
}

// Mutation check: the conductor mapped with a fixed roughness 0.1, or the dielectrics' ior
// inverted (outside / inside), made this test fail.
TEST(MitsubaXmlBsdfs, RoughOnesAreGgxMicrofacets) {
  Material m = material_of(
      R"(<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/></bsdf>)");
  EXPECT_EQ(m.kind, MaterialKind::RoughConductor);
  expect_near(m.albedo, vec3(1.0f));
  EXPECT_FLOAT_EQ(m.roughness, 0.2f);
  m = material_of(
      R"(<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.3"/><float name="alpha_v" value="0.3"/></bsdf>)");
  EXPECT_FLOAT_EQ(m.roughness, 0.3f);
  m = material_of(
      R"(<bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="int_ior" value="1.5"/><float name="ext_ior" value="1.25"/></bsdf>)");
  EXPECT_EQ(m.kind, MaterialKind::RoughDielectric);
  EXPECT_NEAR(m.ior, 1.2, 1e-6);
  EXPECT_FLOAT_EQ(m.roughness, 0.1f);  // Mitsuba's default alpha
  EXPECT_CONTAINS(error_of(scene_xml(R"(<bsdf type="roughconductor"/>)")),
                  "distribution \"beckmann\" (Mitsuba's default) is not supported");
  EXPECT_CONTAINS(
      error_of(scene_xml(
          R"(<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/></bsdf>)")),
      "anisotropic roughness is not supported");
  EXPECT_CONTAINS(
      error_of(scene_xml(
          R"(<bsdf type="roughconductor"><string name="distribution" value="ggx"/><rgb name="specular_reflectance" value="0.9 0.9 0.9"/></bsdf>)")),
      "specular_reflectance must be 1");
  EXPECT_CONTAINS(
      error_of(scene_xml(
          R"(<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0"/></bsdf>)")),
      "alpha");
  EXPECT_CONTAINS(
      error_of(scene_xml(
          R"(<bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="specular_transmittance" value="0.5"/></bsdf>)")),
      "specular_transmittance must be 1");
}

TEST(MitsubaXmlBsdfs, ReferencedAndSharedById) {
  const Scene s = parse(scene_xml(R"(<bsdf type="diffuse" id="grey"/>
    <shape type="rectangle"><ref id="grey"/></shape>
    <shape type="cube"><ref name="bsdf" id="grey"/></shape>)"));
  EXPECT_EQ(s.shapes.at(0).material, s.shapes.at(1).material);
  EXPECT_EQ(s.materials.at(s.shapes[0].material).name, "grey");
}

TEST(MitsubaXmlBsdfs, RefusedOnesSayWhy) {
  EXPECT_CONTAINS(
      error_of(scene_xml(R"(
<bsdf type="plastic" id="r"/>)")),
      "test.xml: 6:1: <bsdf type=\"plastic\" id=\"r\">: the 'plastic' BSDF is not supported: "
      "gibench has no layered (coated) material");
  EXPECT_CONTAINS(
      error_of(scene_xml(R"(<bsdf type="conductor"><string name="material" value="Au"/></bsdf>)")),
      "only the ideal reflector");
  EXPECT_CONTAINS(error_of(scene_xml(
                      R"(<bsdf type="dielectric"><string name="int_ior" value="glas"/></bsdf>)")),
                  "unknown int_ior \"glas\"");
  EXPECT_CONTAINS(
      error_of(scene_xml(R"(<bsdf type="diffuse">
  <texture type="bitmap" name="reflectance"><string name="filename" value="a.png"/></texture></bsdf>)")),
      "6:3: textures are not supported (<texture type=\"bitmap\" name=\"reflectance\">");
  EXPECT_CONTAINS(
      error_of(scene_xml(R"(<bsdf type="diffuse"><rgb name="reflectance" value="2 0 0"/></bsdf>)")),
      "expected each component in [0, 1], got 2");
}

// --- emitters ------------------------------------------------------------------------------

TEST(MitsubaXmlEmitters, AllKinds) {
  const Scene s = parse(scene_xml(R"(
    <shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter></shape>
    <emitter type="point"><point name="position" value="1, 2, 3"/><rgb name="intensity" value="4"/></emitter>
    <emitter type="point"><transform name="to_world"><translate x="7"/></transform></emitter>
    <emitter type="directional"><vector name="direction" x="0" y="-2" z="0"/><spectrum name="irradiance" value="5"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.5 0.25 0.125"/></emitter>)"));
  expect_near(s.shapes.at(0).emission, {1, 2, 3});
  EXPECT_FALSE(s.shapes[0].two_sided_emission);  // Mitsuba's area lights are one-sided
  ASSERT_EQ(s.point_lights.size(), 2u);
  expect_near(s.point_lights[0].position, {1, 2, 3});
  expect_near(s.point_lights[0].intensity, vec3(4));
  expect_near(s.point_lights[1].position, {7, 0, 0});
  ASSERT_EQ(s.directional_lights.size(), 1u);
  expect_near(s.directional_lights[0].direction, {0, -1, 0});
  expect_near(s.directional_lights[0].irradiance, vec3(5));
  expect_near(s.background, {0.5f, 0.25f, 0.125f});
}

// --- document: defaults, includes, refs ----------------------------------------------------

TEST(MitsubaXmlDocument, DefaultsAndIncludes) {
  TempDir dir;
  dir.write("parts/lamp.xml", R"(<scene version="3.0.0">
    <emitter type="point"><rgb name="intensity" value="$power"/></emitter>
    <include filename="deeper.xml"/></scene>)");
  dir.write("parts/deeper.xml", R"(<scene version="3.0.0"><shape type="cube"/></scene>)");
  const fs::path main = dir.write("main.xml", scene_xml(R"(<default name="power" value="9"/>
    <default name="power" value="1"/>
    <include filename="parts/lamp.xml"/>)"));
  const Scene s = load_scene(main);
  ASSERT_EQ(s.point_lights.size(), 1u);
  expect_near(s.point_lights[0].intensity, vec3(9));  // the first default wins
  EXPECT_EQ(s.shapes.size(), 1u);                     // included relative to lamp.xml
}

TEST(MitsubaXmlErrors, SayFileLineAndColumn) {
  // Line 6 of scene_xml's text is the first line after `body`'s leading newline.
  EXPECT_CONTAINS(error_of(scene_xml(
                      "\n<shape type=\"rectangle\"><float name=\"radius\" value=\"1\"/></shape>")),
                  "test.xml: 6:25: unsupported parameter 'radius' of <shape type=\"rectangle\">");
  EXPECT_CONTAINS(error_of(scene_xml("\n<sphere/>")),
                  "test.xml: 6:1: unsupported element <sphere> in <scene>; supported: <sensor>");
  EXPECT_CONTAINS(error_of(scene_xml("\n<shape type=\"cube\"><colour name=\"c\"/></shape>")),
                  "test.xml: 6:20: unknown element <colour> inside <shape type=\"cube\">");
  EXPECT_CONTAINS(error_of(scene_xml("\n<shape type=\"cube\" typo=\"1\"/>")),
                  "6:1: unknown attribute 'typo' on <shape>");
  EXPECT_CONTAINS(error_of(scene_xml("\n<medium type=\"homogeneous\"/>")),
                  "test.xml: 6:1: <medium type=\"homogeneous\"> is not supported");
  EXPECT_CONTAINS(error_of(scene_xml("\n<shape type=\"serialized\"/>")),
                  "6:1: <shape type=\"serialized\">: unsupported shape type; supported: 'obj'");
  EXPECT_CONTAINS(
      error_of(scene_xml("\n<shape type=\"sphere\"><float name=\"radius\" value=\"1x\"/></shape>")),
      "6:22: <float name=\"radius\">: expected a finite number in value=\"...\", got \"1x\"");
  EXPECT_CONTAINS(error_of(scene_xml("\n<shape type=\"sphere\"><ref id=\"whit\"/></shape>")),
                  "6:22: <ref id=\"whit\">: no element has this id");
  EXPECT_CONTAINS(
      error_of(scene_xml("\n<shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/></shape>")),
      "undefined parameter '$r'");
  EXPECT_CONTAINS(
      error_of(scene_xml("\n<shape type=\"sphere\"><float name=\"radius\" value=\"-1\"/></shape>")),
      "expected a number > 0, got -1");
  EXPECT_CONTAINS(error_of(scene_xml("\n<shape type=\"sphere\">\n</shap>")),
                  "test.xml: 7:3: XML syntax error: Start-end tags mismatch");
  // Found by the mitsuba_xml fuzzer: a non-UTF-8 id made the JSON document throw a
  // nlohmann type_error instead of an InputError.
  EXPECT_CONTAINS(error_of(scene_xml("\n<bsdf type=\"diffuse\" id=\"gr\x92"
                                     "en\"/>")),
                  "test.xml: 6:28: invalid UTF-8 (byte 0x92)");
  EXPECT_CONTAINS(error_of(scene_xml("\n<bsdf type=\"diffuse\" id=\"&#xD800;\"/>")),
                  "decodes to invalid UTF-8");
  EXPECT_CONTAINS(error_of("<scene version=\"0.6.0\"/>"), "Mitsuba 0.x syntax");
  EXPECT_CONTAINS(error_of("<scene/>"), "needs the attribute 'version'");
  EXPECT_CONTAINS(error_of("<scene version=\"3.0.0\"/>"), "the scene has no <sensor>");
  EXPECT_CONTAINS(
      error_of(scene_xml("\n<bsdf type=\"diffuse\" id=\"a\"/><bsdf type=\"diffuse\" id=\"a\"/>")),
      "id 'a' is already used");
  EXPECT_CONTAINS(
      error_of(scene_xml("\n<shape type=\"rectangle\"><emitter type=\"point\"/></shape>")),
      "a shape's emitter must be 'area'");
}

TEST(MitsubaXmlErrors, IncludeCycle) {
  TempDir dir;
  dir.write("b.xml", "<scene version=\"3.0.0\">\n  <include filename=\"a.xml\"/></scene>");
  const fs::path a = dir.write("a.xml", scene_xml("<include filename=\"b.xml\"/>"));
  try {
    load_scene(a);
    ADD_FAILURE() << "an include cycle loaded";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "b.xml: 2:3: include cycle:");
  }
}

TEST(MitsubaXmlErrors, JsonLoaderChecksAreReportedAtTheXmlElement) {
  // A mesh whose triangles are all degenerate is refused by the shared Scene construction.
  const std::string message = error_of(scene_xml(R"(
<shape type="rectangle"><transform name="to_world"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/><scale x="1" y="1e-40"/></transform></shape>)"));
  EXPECT_CONTAINS(message, "test.xml: 6:1: <shape type=\"rectangle\">:");
  EXPECT_CONTAINS(message, "(checked as gibench scene key shapes[0]");
}

TEST(SceneFormats, OtherFormatsAreRefusedByName) {
  try {
    load_scene("scene.pbrt");
    ADD_FAILURE() << "a .pbrt file was read";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "scene.pbrt: cannot load pbrt scenes; supported: gibench's JSON");
    EXPECT_CONTAINS(e.what(), "Mitsuba 3 XML subset (.xml)");
  }
}

// --- the JSON scenes and their XML twins -------------------------------------------------

// A material as the soups below compare it: kind, albedo and roughness.
using MaterialRecord = std::tuple<int, std::array<float, 3>, float>;
MaterialRecord material_record(const Material& m) {
  return {static_cast<int>(m.kind), std::array<float, 3>{m.albedo.x, m.albedo.y, m.albedo.z},
          m.roughness};
}

// Every triangle of a scene with its material and emission, rotated to start at its smallest
// corner (keeping the winding) and sorted: the scene's content independent of how it is split
// into shapes and vertex lists. Spheres are left to sphere_soup.
using TriangleRecord = std::tuple<std::array<float, 9>, MaterialRecord, std::array<float, 3>, bool>;

std::vector<TriangleRecord> triangle_soup(const Scene& scene) {
  std::vector<TriangleRecord> soup;
  for (const Shape& s : scene.shapes) {
    if (s.kind == ShapeKind::Sphere) continue;
    EXPECT_EQ(s.kind, ShapeKind::Mesh);
    EXPECT_TRUE(s.mesh.normals.empty());
    const Material& m = scene.materials.at(s.material);
    for (const glm::uvec3& t : s.mesh.triangles) {
      std::array<std::array<float, 3>, 3> corners;
      for (int c = 0; c < 3; ++c) {
        const vec3 p = s.mesh.positions[t[c]];
        corners[static_cast<size_t>(c)] = {p.x, p.y, p.z};
      }
      const auto smallest = std::min_element(corners.begin(), corners.end()) - corners.begin();
      std::rotate(corners.begin(), corners.begin() + smallest, corners.end());
      std::array<float, 9> flat;
      for (size_t i = 0; i < 9; ++i) flat[i] = corners[i / 3][i % 3];
      soup.emplace_back(flat, material_record(m),
                        std::array<float, 3>{s.emission.x, s.emission.y, s.emission.z},
                        s.two_sided_emission);
    }
  }
  std::sort(soup.begin(), soup.end());
  return soup;
}

// Every analytic sphere: centre, radius, material and emission, sorted.
using SphereRecord = std::tuple<std::array<float, 4>, MaterialRecord, std::array<float, 3>, bool>;
std::vector<SphereRecord> sphere_soup(const Scene& scene) {
  std::vector<SphereRecord> soup;
  for (const Shape& s : scene.shapes) {
    if (s.kind != ShapeKind::Sphere) continue;
    const Sphere& g = s.sphere;
    soup.emplace_back(std::array<float, 4>{g.center.x, g.center.y, g.center.z, g.radius},
                      material_record(scene.materials.at(s.material)),
                      std::array<float, 3>{s.emission.x, s.emission.y, s.emission.z},
                      s.two_sided_emission);
  }
  std::sort(soup.begin(), soup.end());
  return soup;
}

// Mutation check (docs/testing.md): changing one vertex coordinate in
// scenes/mitsuba/meshes/cornell-white.obj (549.6 → 549.7), the red reflectance in the XML
// (0.63 → 0.64) or the fov (39.3077 → 39.3) each made this test fail.
TEST(MitsubaXmlCornellBox, LoadsToTheSameSceneAsTheJsonCornellBox) {
  const Scene json_scene = load_scene(kScenes / "cornell-box.json");
  const Scene xml_scene = load_scene(kScenes / "mitsuba" / "cornell-box-gibench.xml");
  EXPECT_EQ(json_scene.camera.position, xml_scene.camera.position);
  expect_near(json_scene.camera.direction, xml_scene.camera.direction, 0.0f);
  EXPECT_EQ(json_scene.camera.up, xml_scene.camera.up);
  EXPECT_EQ(json_scene.camera.image_distance, xml_scene.camera.image_distance);
  EXPECT_EQ(json_scene.camera.left, xml_scene.camera.left);
  EXPECT_EQ(json_scene.camera.right, xml_scene.camera.right);
  EXPECT_EQ(json_scene.camera.top, xml_scene.camera.top);
  EXPECT_EQ(json_scene.camera.bottom, xml_scene.camera.bottom);
  EXPECT_EQ(json_scene.camera.width, xml_scene.camera.width);
  EXPECT_EQ(json_scene.camera.height, xml_scene.camera.height);
  EXPECT_EQ(json_scene.world_origin, xml_scene.world_origin);
  EXPECT_EQ(json_scene.background, xml_scene.background);
  EXPECT_TRUE(xml_scene.point_lights.empty() && xml_scene.directional_lights.empty());
  EXPECT_TRUE(xml_scene.instances.empty());
  const auto json_soup = triangle_soup(json_scene);
  const auto xml_soup = triangle_soup(xml_scene);
  EXPECT_EQ(json_soup.size(), 32u);
  ASSERT_EQ(json_soup.size(), xml_soup.size());
  for (size_t i = 0; i < json_soup.size(); ++i) {
    const auto& [corners, material, emission, two_sided] = xml_soup[i];
    EXPECT_TRUE(json_soup[i] == xml_soup[i])
        << "triangle " << i << " differs; the XML's starts at (" << corners[0] << ", " << corners[1]
        << ", " << corners[2] << "), albedo " << std::get<1>(material)[0] << ", emission "
        << emission[0] << ", kind " << std::get<0>(material) << ", two-sided " << two_sided;
  }
  EXPECT_EQ(required_features(json_scene).names(), required_features(xml_scene).names());
}

// Mutation check: the smoothest plate's alpha in the XML (0.01 → 0.02), one backdrop vertex
// in scenes/mitsuba/meshes/glossy-plates-backdrop.obj (−12 → −12.5) or the largest light's
// radius (0.9 → 0.8) each made this test fail.
TEST(MitsubaXmlGlossyPlates, LoadsToTheSameSceneAsTheJsonGlossyPlates) {
  const Scene json_scene = load_scene(kScenes / "glossy-plates.json");
  const Scene xml_scene = load_scene(kScenes / "mitsuba" / "glossy-plates.xml");
  // The XML's view direction is target − origin, normalised, and its up is made orthogonal to
  // it: the same camera frame up to rounding.
  const CameraDesc& a = json_scene.camera;
  const CameraDesc& b = xml_scene.camera;
  EXPECT_EQ(a.position, b.position);
  expect_near(a.direction, b.direction, 1e-6f);
  expect_near(glm::normalize(glm::cross(a.direction, a.up)),
              glm::normalize(glm::cross(b.direction, b.up)), 1e-6f);
  EXPECT_FLOAT_EQ(json_scene.camera.top, xml_scene.camera.top);
  EXPECT_FLOAT_EQ(json_scene.camera.right, xml_scene.camera.right);
  EXPECT_EQ(json_scene.camera.width, xml_scene.camera.width);
  EXPECT_EQ(json_scene.camera.height, xml_scene.camera.height);
  EXPECT_EQ(json_scene.background, xml_scene.background);
  EXPECT_EQ(triangle_soup(json_scene).size(), 12u);  // four plates and two backdrop quads
  EXPECT_TRUE(triangle_soup(json_scene) == triangle_soup(xml_scene));
  EXPECT_EQ(sphere_soup(json_scene).size(), 4u);
  EXPECT_TRUE(sphere_soup(json_scene) == sphere_soup(xml_scene));
  EXPECT_EQ(required_features(json_scene).names(), required_features(xml_scene).names());
}

TEST(MitsubaXmlCornellBox, MitsubasOwnCornellBoxLoads) {
  const Scene s = load_scene(kScenes / "mitsuba" / "cornell-box.xml");
  EXPECT_EQ(s.shapes.size(), 8u);  // light, 5 walls, 2 cubes
  EXPECT_EQ(s.camera.width, 256);
  expect_near(s.camera.position, {0, 0, 3.9f});
  expect_near(s.camera.direction, {0, 0, -1});
  expect_near(s.shapes.at(0).emission, {18.387f, 13.9873f, 6.75357f});
  expect_near(face_normal(s.shapes[0], 0), {0, -1, 0}, 1e-4f);  // the light faces down
  size_t triangles = 0;
  for (const Shape& shape : s.shapes) triangles += shape.mesh.triangles.size();
  EXPECT_EQ(triangles, 6u * 2 + 2u * 12);
}

}  // namespace
}  // namespace gibench
