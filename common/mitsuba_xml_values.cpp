#include "common/mitsuba_xml_values.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace gibench {

namespace {

const std::string& attribute_text(const XmlElement& element, std::string_view attribute) {
  return element.required_attribute(attribute);
}

bool is_separator(char c) {
  return c == ',' || c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// Parses one number from `text` at `pos`; false when there is none or it is not finite.
bool read_number(const std::string& text, size_t& pos, double& out) {
  const char* begin = text.c_str() + pos;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE || !std::isfinite(out)) return false;
  // strtod also reads "inf", "nan" and hexadecimal; only decimal literals are numbers here.
  for (const char* c = begin; c < end; ++c)
    if (!(std::isdigit(static_cast<unsigned char>(*c)) || *c == '.' || *c == '-' || *c == '+' ||
          *c == 'e' || *c == 'E'))
      return false;
  pos += static_cast<size_t>(end - begin);
  return true;
}

}  // namespace

double parse_xml_number(const XmlElement& element, std::string_view attribute) {
  const std::string& text = attribute_text(element, attribute);
  size_t pos = 0;
  while (pos < text.size() && text[pos] == ' ') ++pos;
  double value = 0.0;
  const bool ok = read_number(text, pos, value);
  while (pos < text.size() && text[pos] == ' ') ++pos;
  if (!ok || pos != text.size())
    element.location.fail(fmt::format("{}: expected a finite number in {}=\"...\", got \"{}\"",
                                      element.describe(), attribute, text));
  return value;
}

int64_t parse_xml_integer(const XmlElement& element, std::string_view attribute) {
  const std::string& text = attribute_text(element, attribute);
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(begin, &end, 10);
  if (end == begin || *end != '\0' || errno == ERANGE)
    element.location.fail(fmt::format("{}: expected a whole number in {}=\"...\", got \"{}\"",
                                      element.describe(), attribute, text));
  return static_cast<int64_t>(value);
}

bool parse_xml_boolean(const XmlElement& element, std::string_view attribute) {
  const std::string& text = attribute_text(element, attribute);
  if (text == "true") return true;
  if (text == "false") return false;
  element.location.fail(fmt::format("{}: expected {}=\"true\" or \"false\", got \"{}\"",
                                    element.describe(), attribute, text));
}

std::vector<double> parse_xml_number_list(const XmlElement& element, std::string_view attribute) {
  const std::string& text = attribute_text(element, attribute);
  std::vector<double> values;
  size_t pos = 0;
  while (true) {
    while (pos < text.size() && is_separator(text[pos])) ++pos;
    if (pos == text.size()) break;
    double value = 0.0;
    if (!read_number(text, pos, value) || (pos < text.size() && !is_separator(text[pos])))
      element.location.fail(fmt::format(
          "{}: expected finite numbers separated by commas or spaces in {}=\"...\", got \"{}\"",
          element.describe(), attribute, text));
    values.push_back(value);
  }
  return values;
}

dvec3 parse_xml_triple(const XmlElement& element, const dvec3& fallback,
                       std::string_view value_attribute) {
  const bool has_components =
      element.attribute("x") || element.attribute("y") || element.attribute("z");
  if (element.attribute(value_attribute)) {
    if (has_components)
      element.location.fail(fmt::format("{}: give either {}=\"x, y, z\" or x/y/z, not both",
                                        element.describe(), value_attribute));
    const std::vector<double> v = parse_xml_number_list(element, value_attribute);
    if (v.size() != 3)
      element.location.fail(fmt::format("{}: expected 3 numbers in {}=\"...\", got {}",
                                        element.describe(), value_attribute, v.size()));
    return {v[0], v[1], v[2]};
  }
  dvec3 out = fallback;
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    if (element.attribute(names[i])) out[i] = parse_xml_number(element, names[i]);
  return out;
}

}  // namespace gibench
