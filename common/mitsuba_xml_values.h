// Attribute text of a Mitsuba 3 XML scene read as numbers, lists of numbers and booleans,
// strictly: the whole text must be the value (no trailing characters), numbers must be finite.
// Errors name the element's file and line:column and the attribute.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/math.h"
#include "common/mitsuba_xml_document.h"

namespace gibench {

// A finite number (`1`, `-0.5`, `2e3`), in double.
double parse_xml_number(const XmlElement& element, std::string_view attribute);
// A whole number that fits in int64.
int64_t parse_xml_integer(const XmlElement& element, std::string_view attribute);
// `true` or `false`.
bool parse_xml_boolean(const XmlElement& element, std::string_view attribute);
// Finite numbers separated by commas and/or white space ("1, 2, 3", "1 2 3").
std::vector<double> parse_xml_number_list(const XmlElement& element, std::string_view attribute);

// A point or vector: either `value="x, y, z"` or the attributes `x`, `y`, `z` (each
// defaulting to `fallback`'s component), never both.
dvec3 parse_xml_triple(const XmlElement& element, const dvec3& fallback,
                       std::string_view value_attribute = "value");

}  // namespace gibench
