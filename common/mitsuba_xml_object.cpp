#include "common/mitsuba_xml_object.h"

#include <fmt/format.h>

#include <algorithm>

#include "common/mitsuba_xml_transform.h"
#include "common/mitsuba_xml_values.h"
#include "common/nearest_name.h"

namespace gibench {

namespace {

const std::vector<std::string_view> kPluginTags = {"shape",   "bsdf",    "emitter",    "sensor",
                                                   "film",    "sampler", "integrator", "rfilter",
                                                   "texture", "medium",  "phase",      "volume"};

bool is_plugin_tag(std::string_view tag) {
  return std::find(kPluginTags.begin(), kPluginTags.end(), tag) != kPluginTags.end();
}

const std::vector<std::string_view> kValueTags = {
    "float", "integer", "boolean", "string", "rgb", "spectrum", "point", "vector", "transform"};

bool is_value_tag(std::string_view tag) {
  return std::find(kValueTags.begin(), kValueTags.end(), tag) != kValueTags.end();
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "'" : ", '") + n + "'";
  return out.empty() ? "none" : out;
}

[[noreturn]] void refuse_texture(const XmlElement& texture, const XmlElement& use) {
  use.location.fail(fmt::format(
      "textures are not supported ({} defined at {}): gibench materials and emitters take "
      "constant colours; give an <rgb>, a one-value <spectrum> or a <float>",
      texture.describe(), texture.location.describe()));
}

}  // namespace

// --- MitsubaIdTable --------------------------------------------------------------------------

MitsubaIdTable::MitsubaIdTable(const XmlElement& scene) {
  collect(scene);
}

void MitsubaIdTable::collect(const XmlElement& element) {
  for (const XmlElement& child : element.children) {
    if (child.tag != "ref")
      if (const std::string* id = child.attribute("id")) {
        if (id->empty()) child.location.fail(child.describe() + ": an id must not be empty");
        const auto [it, inserted] = by_id_.emplace(*id, &child);
        if (!inserted)
          child.location.fail(fmt::format("id '{}' is already used by {} at {}", *id,
                                          it->second->describe(), it->second->location.describe()));
      }
    collect(child);
  }
}

const XmlElement& MitsubaIdTable::resolve(const XmlElement& use) const {
  use.allow_attributes({"id", "name"});
  use.forbid_children();
  const std::string& id = use.required_attribute("id");
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) {
    std::vector<std::string> ids;
    for (const auto& entry : by_id_) ids.push_back(entry.first);
    use.location.fail(fmt::format("<ref id=\"{}\">: no element has this id{}; defined ids: {}", id,
                                  did_you_mean(id, ids), quoted_list(ids)));
  }
  return *it->second;
}

// --- MitsubaObject ---------------------------------------------------------------------------

MitsubaObject::MitsubaObject(const XmlElement& element, const MitsubaIdTable& ids)
    : element_(&element), ids_(&ids), used_(element.children.size(), false) {
  element.allow_attributes({"type", "id", "name"});
  type_ = element.required_attribute("type");
  // A parameter given twice would leave one of them unread.
  for (size_t i = 0; i < element.children.size(); ++i) {
    const std::string* name = element.children[i].attribute("name");
    if (!name) continue;
    for (size_t j = 0; j < i; ++j) {
      const std::string* earlier = element.children[j].attribute("name");
      if (earlier && *earlier == *name)
        element.children[i].location.fail(
            fmt::format("parameter '{}' of {} is given twice (first at {})", *name,
                        element.describe(), element.children[j].location.describe()));
    }
  }
}

void MitsubaObject::fail(std::string_view message) const {
  location().fail(element_->describe() + ": " + std::string(message));
}

const XmlElement* MitsubaObject::property(std::string_view name,
                                          std::initializer_list<std::string_view> tags,
                                          std::string_view expected) {
  if (std::find(known_.begin(), known_.end(), name) == known_.end()) known_.emplace_back(name);
  for (size_t i = 0; i < element_->children.size(); ++i) {
    const XmlElement& child = element_->children[i];
    const std::string* child_name = child.attribute("name");
    if (!child_name || *child_name != name) continue;
    if (std::find(tags.begin(), tags.end(), child.tag) != tags.end()) {
      used_[i] = true;
      return &child;
    }
    if (child.tag == "texture") refuse_texture(child, child);
    if (child.tag == "ref") {
      const XmlElement& target = ids_->resolve(child);
      if (target.tag == "texture") refuse_texture(target, child);
    }
    child.location.fail(fmt::format("parameter '{}' of {}: expected {}, got {}", name,
                                    element_->describe(), expected, child.describe()));
  }
  return nullptr;
}

bool MitsubaObject::has(std::string_view name) {
  if (std::find(known_.begin(), known_.end(), name) == known_.end()) known_.emplace_back(name);
  for (const XmlElement& child : element_->children) {
    const std::string* child_name = child.attribute("name");
    if (child_name && *child_name == name) return true;
  }
  return false;
}

namespace {

void check_range(const XmlElement& e, double value, const Range& range) {
  if (!range.contains(value))
    e.location.fail(
        fmt::format("{}: expected a number{}, got {}", e.describe(), range.describe(), value));
}

}  // namespace

std::optional<double> MitsubaObject::get_float(std::string_view name, const Range& range) {
  const XmlElement* e = property(name, {"float", "integer"}, "a <float>");
  if (!e) return std::nullopt;
  e->allow_attributes({"name", "value"});
  e->forbid_children();
  const double value = parse_xml_number(*e, "value");
  check_range(*e, value, range);
  return value;
}

double MitsubaObject::get_float_or(std::string_view name, double fallback, const Range& range) {
  return get_float(name, range).value_or(fallback);
}

std::optional<int64_t> MitsubaObject::get_integer(std::string_view name, const Range& range) {
  const XmlElement* e = property(name, {"integer"}, "an <integer>");
  if (!e) return std::nullopt;
  e->allow_attributes({"name", "value"});
  e->forbid_children();
  const int64_t value = parse_xml_integer(*e, "value");
  check_range(*e, static_cast<double>(value), range);
  return value;
}

int64_t MitsubaObject::get_integer_or(std::string_view name, int64_t fallback, const Range& range) {
  return get_integer(name, range).value_or(fallback);
}

bool MitsubaObject::get_boolean_or(std::string_view name, bool fallback) {
  const XmlElement* e = property(name, {"boolean"}, "a <boolean>");
  if (!e) return fallback;
  e->allow_attributes({"name", "value"});
  e->forbid_children();
  return parse_xml_boolean(*e, "value");
}

std::optional<std::string> MitsubaObject::get_string(std::string_view name) {
  const XmlElement* e = property(name, {"string"}, "a <string>");
  if (!e) return std::nullopt;
  e->allow_attributes({"name", "value"});
  e->forbid_children();
  return e->required_attribute("value");
}

std::string MitsubaObject::get_string_or(std::string_view name, std::string fallback) {
  return get_string(name).value_or(std::move(fallback));
}

std::optional<dvec3> MitsubaObject::get_color(std::string_view name, const Range& range) {
  const XmlElement* e =
      property(name, {"rgb", "spectrum", "float"}, "an <rgb>, a one-value <spectrum> or a <float>");
  if (!e) return std::nullopt;
  e->forbid_children();
  dvec3 color(0.0);
  if (e->tag == "rgb") {
    e->allow_attributes({"name", "value"});
    const std::vector<double> v = parse_xml_number_list(*e, "value");
    if (v.size() == 1)
      color = dvec3(v[0]);
    else if (v.size() == 3)
      color = {v[0], v[1], v[2]};
    else
      e->location.fail(
          fmt::format("{}: expected 3 numbers (or 1 for grey), got {}", e->describe(), v.size()));
  } else if (e->tag == "spectrum") {
    e->allow_attributes({"name", "value", "filename"});
    if (e->attribute("filename"))
      e->location.fail(e->describe() +
                       ": spectra from files are not supported; gibench renders in RGB: give "
                       "an <rgb>");
    const std::string& text = e->required_attribute("value");
    if (text.find(':') != std::string::npos)
      e->location.fail(e->describe() +
                       ": spectral curves (wavelength:value pairs) are not supported; gibench "
                       "renders in RGB: give an <rgb> or a single value");
    color = dvec3(parse_xml_number(*e, "value"));
  } else {
    e->allow_attributes({"name", "value"});
    color = dvec3(parse_xml_number(*e, "value"));
  }
  for (int c = 0; c < 3; ++c)
    if (!range.contains(color[c]))
      e->location.fail(fmt::format("{}: expected each component{}, got {}", e->describe(),
                                   range.describe(), color[c]));
  return color;
}

dvec3 MitsubaObject::get_color_or(std::string_view name, const dvec3& fallback,
                                  const Range& range) {
  return get_color(name, range).value_or(fallback);
}

std::optional<dvec3> MitsubaObject::get_triple(std::string_view name, std::string_view tag,
                                               std::string_view what) {
  const XmlElement* e = property(name, {tag}, what);
  if (!e) return std::nullopt;
  e->allow_attributes({"name", "value", "x", "y", "z"});
  e->forbid_children();
  return parse_xml_triple(*e, dvec3(0.0));
}

std::optional<dvec3> MitsubaObject::get_point(std::string_view name) {
  return get_triple(name, "point", "a <point>");
}

std::optional<dvec3> MitsubaObject::get_vector(std::string_view name) {
  return get_triple(name, "vector", "a <vector>");
}

std::optional<glm::dmat4> MitsubaObject::get_transform(std::string_view name) {
  const XmlElement* e = property(name, {"transform"}, "a <transform>");
  if (!e) return std::nullopt;
  return read_mitsuba_transform(*e);
}

std::vector<MitsubaChildPlugin> MitsubaObject::plugins(std::string_view tag) {
  if (std::find(plugin_tags_.begin(), plugin_tags_.end(), tag) == plugin_tags_.end())
    plugin_tags_.emplace_back(tag);
  std::vector<MitsubaChildPlugin> out;
  for (size_t i = 0; i < element_->children.size(); ++i) {
    const XmlElement& child = element_->children[i];
    if (child.tag == tag) {
      used_[i] = true;
      out.push_back({&child, &child});
    } else if (child.tag == "ref") {
      const XmlElement& target = ids_->resolve(child);
      if (target.tag == tag) {
        used_[i] = true;
        out.push_back({&target, &child});
      }
    }
  }
  return out;
}

void MitsubaObject::accept_everything() {
  std::fill(used_.begin(), used_.end(), true);
}

std::string MitsubaObject::supported_list() const {
  std::string out = "parameters " + quoted_list(known_);
  if (!plugin_tags_.empty()) {
    std::string tags;
    for (const auto& t : plugin_tags_) tags += (tags.empty() ? "<" : ", <") + t + ">";
    out += "; nested " + tags;
  }
  return out;
}

void MitsubaObject::finish() const {
  for (size_t i = 0; i < element_->children.size(); ++i) {
    if (used_[i]) continue;
    const XmlElement& child = element_->children[i];
    if (child.tag == "texture") refuse_texture(child, child);
    const XmlElement* target = &child;
    if (child.tag == "ref") {
      target = &ids_->resolve(child);
      if (target->tag == "texture") refuse_texture(*target, child);
    }
    const std::string* name = child.attribute("name");
    if (!is_plugin_tag(child.tag) && !is_value_tag(child.tag) && child.tag != "ref")
      child.location.fail(fmt::format(
          "unknown element <{}> inside {}; parameters are <float>, <integer>, <boolean>, "
          "<string>, <rgb>, <spectrum>, <point>, <vector>, <transform>",
          child.tag, element_->describe()));
    if (is_plugin_tag(target->tag) || child.tag == "ref")
      child.location.fail(
          fmt::format("{} cannot contain {}{}; it takes {}", element_->describe(), child.describe(),
                      child.tag == "ref" ? " (" + target->describe() + ")" : "", supported_list()));
    if (!name)
      child.location.fail(fmt::format("{} inside {} needs a name=\"...\" attribute",
                                      child.describe(), element_->describe()));
    child.location.fail(fmt::format("unsupported parameter '{}' of {}{}; supported: {}", *name,
                                    element_->describe(), did_you_mean(*name, known_),
                                    supported_list()));
  }
}

}  // namespace gibench
