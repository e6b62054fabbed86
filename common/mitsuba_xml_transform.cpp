#include "common/mitsuba_xml_transform.h"

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

#include "common/mitsuba_xml_values.h"

namespace gibench {

namespace {

// Below this sine of the angle between up and the view direction the look-at frame is
// dominated by rounding (the JSON camera uses the same bound).
constexpr double kMinUpSine = 1e-4;

dvec3 nonzero_direction(const XmlElement& op, const dvec3& v, std::string_view what) {
  const double length = std::sqrt(glm::dot(v, v));
  if (!(length > 0.0) || !std::isfinite(length))
    op.location.fail(fmt::format("{}: expected a non-zero {}", op.describe(), what));
  return v / length;
}

dvec3 attribute_triple(const XmlElement& op, std::string_view attribute) {
  const std::vector<double> v = parse_xml_number_list(op, attribute);
  if (v.size() != 3)
    op.location.fail(fmt::format("{}: expected 3 numbers in {}=\"x, y, z\", got {}", op.describe(),
                                 attribute, v.size()));
  return {v[0], v[1], v[2]};
}

glm::dmat4 look_at(const XmlElement& op) {
  op.allow_attributes({"origin", "target", "up"});
  const dvec3 origin = attribute_triple(op, "origin");
  const dvec3 target = attribute_triple(op, "target");
  const dvec3 up = nonzero_direction(op, attribute_triple(op, "up"), "up vector");
  const dvec3 forward = nonzero_direction(op, target - origin, "distance from origin to target");
  const dvec3 left_unnormalised = glm::cross(up, forward);
  if (std::sqrt(glm::dot(left_unnormalised, left_unnormalised)) < kMinUpSine)
    op.location.fail(op.describe() + ": up is parallel to the view direction");
  const dvec3 left = glm::normalize(left_unnormalised);
  const dvec3 true_up = glm::cross(forward, left);
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(left, 0.0);
  m[1] = glm::dvec4(true_up, 0.0);
  m[2] = glm::dvec4(forward, 0.0);
  m[3] = glm::dvec4(origin, 1.0);
  return m;
}

glm::dmat4 matrix(const XmlElement& op) {
  op.allow_attributes({"value"});
  const std::vector<double> v = parse_xml_number_list(op, "value");
  glm::dmat4 m(1.0);
  if (v.size() == 16) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m[c][r] = v[static_cast<size_t>(4 * r + c)];  // rows given
    if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0)
      op.location.fail(op.describe() +
                       ": the last row must be 0 0 0 1 (projective matrices are not affine)");
  } else if (v.size() == 9) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[c][r] = v[static_cast<size_t>(3 * r + c)];
  } else {
    op.location.fail(fmt::format("{}: expected 16 numbers (4x4, row by row) or 9 (3x3), got {}",
                                 op.describe(), v.size()));
  }
  return m;
}

glm::dmat4 scale(const XmlElement& op) {
  op.allow_attributes({"x", "y", "z", "value"});
  dvec3 factors(1.0);
  if (op.attribute("value") && !(op.attribute("x") || op.attribute("y") || op.attribute("z"))) {
    const std::vector<double> v = parse_xml_number_list(op, "value");
    if (v.size() == 1)
      factors = dvec3(v[0]);
    else if (v.size() == 3)
      factors = {v[0], v[1], v[2]};
    else
      op.location.fail(fmt::format("{}: expected 1 or 3 factors, got {}", op.describe(), v.size()));
  } else {
    factors = parse_xml_triple(op, dvec3(1.0));
  }
  if (factors.x == 0.0 || factors.y == 0.0 || factors.z == 0.0)
    op.location.fail(op.describe() + ": scale factors must be non-zero");
  return glm::scale(glm::dmat4(1.0), factors);
}

}  // namespace

glm::dmat4 read_mitsuba_transform(const XmlElement& transform) {
  transform.allow_attributes({"name"});
  glm::dmat4 m(1.0);
  for (const XmlElement& op : transform.children) {
    op.forbid_children();
    glm::dmat4 step(1.0);
    if (op.tag == "translate") {
      op.allow_attributes({"x", "y", "z", "value"});
      step = glm::translate(glm::dmat4(1.0), parse_xml_triple(op, dvec3(0.0)));
    } else if (op.tag == "rotate") {
      op.allow_attributes({"x", "y", "z", "value", "angle"});
      const dvec3 axis = nonzero_direction(op, parse_xml_triple(op, dvec3(0.0)), "rotation axis");
      const double degrees = parse_xml_number(op, "angle");
      step = glm::rotate(glm::dmat4(1.0), glm::radians(degrees), axis);
    } else if (op.tag == "scale") {
      step = scale(op);
    } else if (op.tag == "matrix") {
      step = matrix(op);
    } else if (op.tag == "lookat") {
      step = look_at(op);
    } else {
      op.location.fail(fmt::format(
          "unsupported transform operation <{}>; supported: <translate>, <rotate>, <scale>, "
          "<matrix>, <lookat>",
          op.tag));
    }
    m = step * m;
  }
  return m;
}

}  // namespace gibench
