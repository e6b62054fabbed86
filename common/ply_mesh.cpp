#include "common/ply_mesh.h"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "common/input_error.h"

namespace gibench {

namespace {

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyType {
  const char* names[2];
  size_t size;
  bool is_float;
  bool is_signed;
};

const PlyType kPlyTypes[] = {
    {{"char", "int8"}, 1, false, true},    {{"uchar", "uint8"}, 1, false, false},
    {{"short", "int16"}, 2, false, true},  {{"ushort", "uint16"}, 2, false, false},
    {{"int", "int32"}, 4, false, true},    {{"uint", "uint32"}, 4, false, false},
    {{"float", "float32"}, 4, true, true}, {{"double", "float64"}, 8, true, true},
};

struct PlyProperty {
  std::string name;
  const PlyType* type = nullptr;        // the value type (of the items, for a list)
  const PlyType* count_type = nullptr;  // non-null for a list
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  size_t header_line = 0;
};

std::vector<std::string> split_words(std::string_view line) {
  std::vector<std::string> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    size_t end = i;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != '\r') ++end;
    if (end > i) words.emplace_back(line.substr(i, end - i));
    i = end;
  }
  return words;
}

// The values of the body, one at a time, from ascii words or binary bytes.
class PlyValueReader {
 public:
  PlyValueReader(std::string_view bytes, size_t start, PlyFormat format, const std::string& file,
                 size_t first_line)
      : bytes_(bytes), pos_(start), format_(format), file_(file), line_(first_line) {}

  // One value of `type`. Integer types must hold whole numbers in their range.
  double read(const PlyType& type, std::string_view what) {
    return format_ == PlyFormat::Ascii ? read_ascii(type, what) : read_binary(type, what);
  }

  void expect_end() {
    if (format_ == PlyFormat::Ascii) {
      skip_space();
      if (pos_ < bytes_.size()) fail("unexpected data after the last element");
    } else if (pos_ != bytes_.size()) {
      fail(fmt::format("{} bytes after the last element", bytes_.size() - pos_));
    }
  }

  [[noreturn]] void fail(std::string_view message) const {
    const std::string where =
        format_ == PlyFormat::Ascii ? fmt::format("line {}", line_) : fmt::format("byte {}", pos_);
    throw InputError(file_, where, std::string(message));
  }

 private:
  void skip_space() {
    while (pos_ < bytes_.size() && (bytes_[pos_] == ' ' || bytes_[pos_] == '\t' ||
                                    bytes_[pos_] == '\r' || bytes_[pos_] == '\n')) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  double read_ascii(const PlyType& type, std::string_view what) {
    skip_space();
    size_t end = pos_;
    while (end < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[end]))) ++end;
    if (end == pos_) fail(fmt::format("the file ends where {} was expected", what));
    const std::string word(bytes_.substr(pos_, end - pos_));
    char* stop = nullptr;
    errno = 0;
    double value = 0.0;
    if (type.is_float) {
      value = std::strtod(word.c_str(), &stop);
      if (*stop != '\0' || errno == ERANGE || !std::isfinite(value))
        fail(fmt::format("expected a finite number for {}, got \"{}\"", what, word));
    } else {
      const long long v = std::strtoll(word.c_str(), &stop, 10);
      if (*stop != '\0' || errno == ERANGE)
        fail(fmt::format("expected a whole number for {}, got \"{}\"", what, word));
      value = static_cast<double>(v);
      const double bits = 8.0 * static_cast<double>(type.size);
      const double lo = type.is_signed ? -std::pow(2.0, bits - 1) : 0.0;
      const double hi = type.is_signed ? std::pow(2.0, bits - 1) - 1 : std::pow(2.0, bits) - 1;
      if (value < lo || value > hi)
        fail(fmt::format("{} = {} does not fit its type {}", what, word, type.names[0]));
    }
    pos_ = end;
    return value;
  }

  double read_binary(const PlyType& type, std::string_view what) {
    if (bytes_.size() - pos_ < type.size)
      fail(fmt::format("the file ends where {} was expected (truncated binary data)", what));
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, type.size);
    const bool little_endian_host = [] {
      const uint16_t one = 1;
      unsigned char first;
      std::memcpy(&first, &one, 1);
      return first == 1;
    }();
    const bool file_little = format_ == PlyFormat::BinaryLittleEndian;
    if (little_endian_host != file_little)
      for (size_t i = 0; i < type.size / 2; ++i) std::swap(raw[i], raw[type.size - 1 - i]);
    double value = 0.0;
    if (type.is_float) {
      if (type.size == 4) {
        float f;
        std::memcpy(&f, raw, 4);
        value = f;
      } else {
        std::memcpy(&value, raw, 8);
      }
      if (!std::isfinite(value)) fail(fmt::format("{} is not a finite number", what));
    } else {
      uint64_t bits = 0;
      for (size_t i = 0; i < type.size; ++i) bits |= uint64_t(raw[i]) << (8 * i);  // now LE
      if (type.is_signed && (bits >> (8 * type.size - 1)) != 0)
        value = static_cast<double>(bits) - std::pow(2.0, 8.0 * static_cast<double>(type.size));
      else
        value = static_cast<double>(bits);
    }
    pos_ += type.size;
    return value;
  }

  std::string_view bytes_;
  size_t pos_;
  PlyFormat format_;
  const std::string& file_;
  size_t line_;
};

const PlyType* find_type(std::string_view name) {
  for (const PlyType& t : kPlyTypes)
    if (name == t.names[0] || name == t.names[1]) return &t;
  return nullptr;
}

}  // namespace

TriangleMesh parse_ply_mesh(std::string_view bytes, const std::string& file) {
  // --- header: text lines up to "end_header" ---
  size_t pos = 0, line_number = 0;
  std::optional<PlyFormat> format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (!ended) {
    if (pos >= bytes.size())
      throw InputError(file, fmt::format("line {}", line_number),
                       "the PLY header has no end_header line");
    const size_t newline = bytes.find('\n', pos);
    const size_t end = newline == std::string_view::npos ? bytes.size() : newline;
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = newline == std::string_view::npos ? bytes.size() : newline + 1;
    ++line_number;
    const std::string where = fmt::format("line {}", line_number);
    const std::vector<std::string> w = split_words(line);
    if (line_number == 1) {
      if (w.size() != 1 || w[0] != "ply")
        throw InputError(file, where, "not a PLY file: the first line must be \"ply\"");
      continue;
    }
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0")
        throw InputError(file, where, "expected \"format <ascii|binary_little_endian|...> 1.0\"");
      if (w[1] == "ascii")
        format = PlyFormat::Ascii;
      else if (w[1] == "binary_little_endian")
        format = PlyFormat::BinaryLittleEndian;
      else if (w[1] == "binary_big_endian")
        format = PlyFormat::BinaryBigEndian;
      else
        throw InputError(file, where,
                         "unknown PLY format '" + w[1] +
                             "'; expected ascii, binary_little_endian or binary_big_endian");
    } else if (w[0] == "element") {
      char* stop = nullptr;
      const unsigned long long count = w.size() == 3 ? std::strtoull(w[2].c_str(), &stop, 10) : 0;
      if (w.size() != 3 || *stop != '\0' || w[2][0] == '-')
        throw InputError(file, where, "expected \"element <name> <count>\"");
      elements.push_back({w[1], count, {}, line_number});
    } else if (w[0] == "property") {
      if (elements.empty())
        throw InputError(file, where, "a property line must follow an element line");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.count_type = find_type(w[2]);
        p.type = find_type(w[3]);
        p.name = w[4];
        if (!p.count_type || !p.type || p.count_type->is_float)
          throw InputError(file, where, "expected \"property list <integer type> <type> <name>\"");
      } else if (w.size() == 3) {
        p.type = find_type(w[1]);
        p.name = w[2];
        if (!p.type) throw InputError(file, where, "unknown property type '" + w[1] + "'");
      } else {
        throw InputError(file, where, "expected \"property <type> <name>\" or a list property");
      }
      elements.back().properties.push_back(p);
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      throw InputError(file, where, "unexpected PLY header line \"" + std::string(line) + "\"");
    }
  }
  if (!format) throw InputError(file, "line 2", "the PLY header has no format line");

  // --- body ---
  PlyValueReader in(bytes, pos, *format, file, line_number + 1);
  TriangleMesh mesh;
  bool has_vertices = false, has_faces = false;
  std::vector<vec3> normals;
  bool with_normals = false;
  for (const PlyElement& element : elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    int xyz[3] = {-1, -1, -1}, nxyz[3] = {-1, -1, -1}, indices = -1;
    for (size_t k = 0; k < element.properties.size(); ++k) {
      const PlyProperty& p = element.properties[k];
      const char* axes[3] = {"x", "y", "z"};
      const char* normal_axes[3] = {"nx", "ny", "nz"};
      for (int a = 0; a < 3; ++a) {
        if (p.name == axes[a] && !p.count_type) xyz[a] = static_cast<int>(k);
        if (p.name == normal_axes[a] && !p.count_type) nxyz[a] = static_cast<int>(k);
      }
      if ((p.name == "vertex_indices" || p.name == "vertex_index") && p.count_type)
        indices = static_cast<int>(k);
    }
    if (is_vertex) {
      if (has_vertices) in.fail("more than one vertex element");
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
        throw InputError(file, fmt::format("line {}", element.header_line),
                         "the vertex element needs the scalar properties x, y and z");
      has_vertices = true;
      with_normals = nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0;
    }
    if (is_face) {
      if (has_faces) in.fail("more than one face element");
      if (indices < 0)
        throw InputError(file, fmt::format("line {}", element.header_line),
                         "the face element needs a list property vertex_indices");
      has_faces = true;
    }
    // An element without properties holds no data, however large its count.
    const uint64_t instances = element.properties.empty() ? 0 : element.count;
    for (uint64_t i = 0; i < instances; ++i) {
      dvec3 p(0.0), n(0.0);
      for (size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& prop = element.properties[k];
        const std::string what = fmt::format("{} {} property '{}'", element.name, i, prop.name);
        if (prop.count_type) {
          const double count = in.read(*prop.count_type, what + " (list length)");
          if (is_face && static_cast<int>(k) == indices) {
            if (count < 3)
              in.fail(fmt::format("face {} has {} vertices; at least 3 are needed", i, count));
            std::vector<uint32_t> polygon;
            for (double c = 0; c < count; ++c) {
              const double index = in.read(*prop.type, what);
              if (index != std::floor(index) || index < 0)
                in.fail(fmt::format("{}: expected a vertex index, got {}", what, index));
              polygon.push_back(static_cast<uint32_t>(std::min(index, 4294967295.0)));
            }
            for (size_t c = 1; c + 1 < polygon.size(); ++c)
              mesh.triangles.push_back({polygon[0], polygon[c], polygon[c + 1]});
          } else {
            for (double c = 0; c < count; ++c) in.read(*prop.type, what);
          }
        } else {
          const double value = in.read(*prop.type, what);
          for (int a = 0; a < 3; ++a) {
            if (static_cast<int>(k) == xyz[a]) p[a] = value;
            if (static_cast<int>(k) == nxyz[a]) n[a] = value;
          }
        }
      }
      if (is_vertex) {
        if (!is_finite(vec3(p))) in.fail(fmt::format("vertex {} does not fit in a float", i));
        mesh.positions.push_back(vec3(p));
        if (with_normals) {
          const double length = glm::length(n);
          if (!(length > 0.0) || !std::isfinite(length))
            in.fail(fmt::format("vertex {} has a zero-length or non-finite normal", i));
          normals.push_back(vec3(n / length));
        }
      }
    }
  }
  in.expect_end();
  if (!has_vertices || !has_faces || mesh.triangles.empty())
    throw InputError(file, "", "a PLY mesh needs a vertex element and at least one face");
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (mesh.triangles[t][c] >= mesh.positions.size())
        throw InputError(file, "",
                         fmt::format("face index {} is out of range: the file has {} vertices",
                                     mesh.triangles[t][c], mesh.positions.size()));
  if (with_normals) mesh.normals = std::move(normals);
  return mesh;
}

}  // namespace gibench
