// The XML layer of the Mitsuba 3 scene importer (docs/scene-format.md, "Mitsuba 3 XML
// scenes"): reads a scene file with pugixml into a plain element tree with every element's
// file and line:column, checks the `<scene version>`, expands `<include>` (relative to the
// including file; cycles are errors), records `<default>` parameters and substitutes `$name`
// in attribute values. What the elements mean is the loader's business
// (common/mitsuba_xml_loader.h).
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/text_position.h"

namespace gibench {

struct XmlLocation {
  std::string file;
  TextPosition position;
  std::string describe() const { return file + ":" + position.describe(); }
  // InputError(file, "line:column", message).
  [[noreturn]] void fail(std::string_view message) const;
};

struct XmlElement {
  std::string tag;
  XmlLocation location;
  std::vector<std::pair<std::string, std::string>> attributes;  // `$name` already substituted
  std::vector<XmlElement> children;  // elements only: includes spliced in, defaults consumed

  // The value of attribute `name`, or null.
  const std::string* attribute(std::string_view name) const;
  // The value of attribute `name`; fails at this element if it is absent.
  const std::string& required_attribute(std::string_view name) const;
  // Fails on the first attribute not in `allowed`, naming it and the allowed ones.
  void allow_attributes(std::initializer_list<std::string_view> allowed) const;
  // Fails if this element has children (for value elements such as `<float>`).
  void forbid_children() const;
  // "<shape type="obj">" or "<float name="fov">", for messages.
  std::string describe() const;
};

// Elements nested deeper than this are refused (one recursion level per element).
inline constexpr size_t kMaxXmlNesting = 64;
// Includes nested deeper than this are refused, even without a cycle.
inline constexpr size_t kMaxIncludeDepth = 16;

// The root `<scene>` element with every include expanded.
XmlElement read_mitsuba_document(const std::filesystem::path& file);
// Same, from text already in memory; `file` names it in messages and anchors includes.
XmlElement parse_mitsuba_document(std::string_view text, const std::filesystem::path& file);

}  // namespace gibench
