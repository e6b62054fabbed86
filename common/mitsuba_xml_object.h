// One Mitsuba 3 plugin element (`<shape type="obj">`, `<bsdf type="diffuse">`, ...) read
// parameter by parameter, strictly, like JsonObject for the JSON format: every parameter
// asked about is a valid one, and finish() rejects any child element that was never asked
// for, naming it, its line:column and the supported parameters. Mitsuba itself rejects
// unused parameters the same way.
//
// Parameters are child elements `<float name="fov" value="45"/>`; nested plugins are child
// elements of a plugin tag or `<ref id="..."/>` to a plugin defined elsewhere by `id`.
// Textures (`<texture>`, or a reference to one) where a colour is expected are refused by
// name: gibench materials have constant colours.
#pragma once

#include <glm/mat4x4.hpp>

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/json_reader.h"
#include "common/math.h"
#include "common/mitsuba_xml_document.h"

namespace gibench {

// The plugins of a document that carry an `id`, for `<ref id="...">`.
class MitsubaIdTable {
 public:
  // Collects every element with an `id` below `scene`; a repeated id is an error naming both.
  explicit MitsubaIdTable(const XmlElement& scene);
  // The element with that id; fails at `use` (listing the nearest ids) if there is none.
  const XmlElement& resolve(const XmlElement& use) const;

 private:
  void collect(const XmlElement& element);
  std::map<std::string, const XmlElement*> by_id_;
};

// A nested plugin, defined inline or reached through a `<ref>`.
struct MitsubaChildPlugin {
  const XmlElement* element = nullptr;  // the plugin itself
  const XmlElement* use = nullptr;      // where it is used: itself, or the <ref>
};

class MitsubaObject {
 public:
  MitsubaObject(const XmlElement& element, const MitsubaIdTable& ids);

  const XmlElement& element() const { return *element_; }
  const std::string& type() const { return type_; }
  const XmlLocation& location() const { return element_->location; }
  [[noreturn]] void fail(std::string_view message) const;

  // Declares the parameter valid; whether it is given.
  bool has(std::string_view name);
  // `<float>` (or `<integer>`), finite, in `range`.
  std::optional<double> get_float(std::string_view name, const Range& range = {});
  double get_float_or(std::string_view name, double fallback, const Range& range = {});
  // `<integer>` in `range`.
  std::optional<int64_t> get_integer(std::string_view name, const Range& range = {});
  int64_t get_integer_or(std::string_view name, int64_t fallback, const Range& range = {});
  bool get_boolean_or(std::string_view name, bool fallback);
  std::optional<std::string> get_string(std::string_view name);
  std::string get_string_or(std::string_view name, std::string fallback);
  // A colour: `<rgb value="r, g, b">` (or one value for all three), `<spectrum value="v">`
  // (a single constant), or `<float>`; each component in `range`.
  std::optional<dvec3> get_color(std::string_view name, const Range& range = {});
  dvec3 get_color_or(std::string_view name, const dvec3& fallback, const Range& range = {});
  // `<point>` / `<vector>`.
  std::optional<dvec3> get_point(std::string_view name);
  std::optional<dvec3> get_vector(std::string_view name);
  // `<transform>` (common/mitsuba_xml_transform.h).
  std::optional<glm::dmat4> get_transform(std::string_view name);
  // The nested plugins of this tag ("bsdf", "emitter", "film"...), inline or referenced.
  std::vector<MitsubaChildPlugin> plugins(std::string_view tag);
  // Accepts every child element as used (for plugins gibench records and ignores).
  void accept_everything();

  // Fails at the first child element never asked for.
  void finish() const;

 private:
  // The child `<tag name="name">` of one of `tags`; declares the name. Fails if a child of
  // that name has another tag (a texture for a colour, a string for a number).
  const XmlElement* property(std::string_view name, std::initializer_list<std::string_view> tags,
                             std::string_view expected);
  // `<point>` or `<vector>` (`tag`), as "value" or x/y/z attributes.
  std::optional<dvec3> get_triple(std::string_view name, std::string_view tag,
                                  std::string_view what);
  std::string supported_list() const;

  const XmlElement* element_;
  const MitsubaIdTable* ids_;
  std::string type_;
  std::vector<bool> used_;                // per child element
  std::vector<std::string> known_;        // parameter names asked about
  std::vector<std::string> plugin_tags_;  // nested plugin tags asked about
};

}  // namespace gibench
