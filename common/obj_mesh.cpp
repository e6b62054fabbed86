#include "common/obj_mesh.h"

#include <tiny_obj_loader.h>

#include <fmt/format.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <unordered_map>

#include "common/input_error.h"

namespace gibench {

namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '.'))
      line.pop_back();
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

// tinyobjloader reports some index problems only as warnings and then skips the face or keeps
// a dangling index; for a benchmark scene both would silently change the geometry.
bool is_index_warning(const std::string& line) {
  return line.find("out of bounds") != std::string::npos ||
         line.find("invalid vertex index") != std::string::npos;
}

// tinyobjloader reads a number it cannot parse ("nan", "inf", "1e999", "1,5") as 0 and says
// nothing, which would silently move a vertex. Every number of every v, vn and vt line is
// therefore read here first: it must be a finite number written out in full, or the line is
// an error that names its line and the text.
void check_obj_numbers(std::string_view text, const std::string& file) {
  size_t line_number = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    std::string line(text.substr(start, end - start));
    start = end + 1;
    if (const size_t comment = line.find('#'); comment != std::string::npos) line.resize(comment);
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || (keyword != "v" && keyword != "vn" && keyword != "vt")) continue;
    std::string word;
    while (words >> word) {
      const char* first = word.c_str();
      char* last = nullptr;
      const double value = std::strtod(first, &last);
      // Meshes hold single precision: a double beyond its range would become infinite.
      if (last != first + word.size() || !(std::fabs(value) <= FLT_MAX))
        throw InputError(file, fmt::format("line {}", line_number),
                         fmt::format("'{}' in a '{}' line is not a finite number (meshes are "
                                     "single precision: |x| <= 3.4e38)",
                                     word, keyword));
    }
  }
}

}  // namespace

ObjMesh parse_obj_mesh(std::string_view text, const std::string& file) {
  check_obj_numbers(text, file);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream stream{std::string(text)};
  // No material reader: mtllib lines are skipped, materials come from the scene file.
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream, nullptr,
                                   /*triangulate=*/true, /*default_vcols_fallback=*/false);
  const auto fail = [&](const std::string& message) { throw InputError(file, "", message); };
  if (!ok || !err.empty()) {
    const auto lines = split_lines(err);
    fail(lines.empty() ? std::string("cannot parse OBJ") : "cannot parse OBJ: " + lines.front());
  }

  const size_t vertex_count = attrib.vertices.size() / 3;
  const size_t normal_count = attrib.normals.size() / 3;

  // Normals only if every corner of every face has one: a partial set cannot be interpolated.
  bool every_corner_has_normal = normal_count > 0;
  size_t corner_count = 0;
  for (const auto& shape : shapes) {
    for (unsigned char n : shape.mesh.num_face_vertices)
      if (n != 3) fail(fmt::format("a face has {} corners after triangulation", n));
    for (const auto& index : shape.mesh.indices) {
      ++corner_count;
      if (index.vertex_index < 0 || static_cast<size_t>(index.vertex_index) >= vertex_count)
        fail(fmt::format("a face refers to vertex {} but the file has {} vertices",
                         index.vertex_index + 1, vertex_count));
      if (index.normal_index < 0) {
        every_corner_has_normal = false;
      } else if (static_cast<size_t>(index.normal_index) >= normal_count) {
        fail(fmt::format("a face refers to normal {} but the file has {} normals",
                         index.normal_index + 1, normal_count));
      }
    }
  }
  // After our own index checks, which name the index; tinyobjloader's only name the last line.
  ObjMesh out;
  for (const std::string& line : split_lines(warn)) {
    if (is_index_warning(line)) fail("cannot parse OBJ: " + line);
    out.warnings.push_back(line);
  }
  if (corner_count == 0) fail("no faces (the OBJ has no 'f' lines)");
  if (normal_count > 0 && !every_corner_has_normal)
    out.warnings.push_back("vertex normals ignored: not every face corner has one");

  // One output vertex per distinct (position, normal) pair used by the faces.
  std::unordered_map<uint64_t, uint32_t> remap;
  TriangleMesh& mesh = out.mesh;
  const auto vertex_of = [&](const tinyobj::index_t& index) -> uint32_t {
    const auto v = static_cast<uint64_t>(index.vertex_index);
    const uint64_t n = every_corner_has_normal ? static_cast<uint64_t>(index.normal_index) : 0;
    const auto [it, inserted] =
        remap.try_emplace((v << 32) | n, static_cast<uint32_t>(mesh.positions.size()));
    if (inserted) {
      const vec3 p(static_cast<float>(attrib.vertices[3 * v + 0]),
                   static_cast<float>(attrib.vertices[3 * v + 1]),
                   static_cast<float>(attrib.vertices[3 * v + 2]));
      if (!is_finite(p)) fail(fmt::format("vertex {} has a non-finite coordinate", v + 1));
      mesh.positions.push_back(p);
      if (every_corner_has_normal) {
        const dvec3 d(attrib.normals[3 * n + 0], attrib.normals[3 * n + 1],
                      attrib.normals[3 * n + 2]);
        const double length = std::sqrt(glm::dot(d, d));
        if (!(length > 0.0) || !std::isfinite(length))
          fail(fmt::format("normal {} (vn) is zero-length or not finite", n + 1));
        mesh.normals.push_back(vec3(d / length));
      }
    }
    return it->second;
  };
  for (const auto& shape : shapes) {
    const auto& indices = shape.mesh.indices;
    for (size_t i = 0; i + 2 < indices.size(); i += 3)
      mesh.triangles.emplace_back(vertex_of(indices[i]), vertex_of(indices[i + 1]),
                                  vertex_of(indices[i + 2]));
  }
  return out;
}

}  // namespace gibench
