#include "common/mitsuba_xml_document.h"

#include <fmt/format.h>
#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <map>
#include <memory>
#include <optional>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "common/nearest_name.h"

namespace gibench {

namespace fs = std::filesystem;

void XmlLocation::fail(std::string_view message) const {
  throw InputError(file, position.describe(), std::string(message));
}

const std::string* XmlElement::attribute(std::string_view name) const {
  for (const auto& [key, value] : attributes)
    if (key == name) return &value;
  return nullptr;
}

const std::string& XmlElement::required_attribute(std::string_view name) const {
  if (const std::string* value = attribute(name)) return *value;
  location.fail(fmt::format("<{}> needs the attribute '{}'", tag, name));
}

void XmlElement::allow_attributes(std::initializer_list<std::string_view> allowed) const {
  for (const auto& [key, value] : attributes) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::vector<std::string> names(allowed.begin(), allowed.end());
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
    location.fail(fmt::format("unknown attribute '{}' on <{}>{}; allowed: {}", key, tag,
                              did_you_mean(key, names), list.empty() ? "none" : list));
  }
}

void XmlElement::forbid_children() const {
  if (!children.empty())
    children.front().location.fail(
        fmt::format("<{}> cannot contain elements ({} found)", tag, children.front().describe()));
}

std::string XmlElement::describe() const {
  std::string out = "<" + tag;
  for (const char* key : {"type", "name", "id"})
    if (const std::string* v = attribute(key)) out += fmt::format(" {}=\"{}\"", key, *v);
  return out + ">";
}

namespace {

// pugixml gives an element's offset at its name; messages point at its '<'.
size_t element_start(const pugi::xml_node& node, std::string_view text) {
  const auto offset = static_cast<size_t>(std::max<ptrdiff_t>(node.offset_debug(), 0));
  return offset > 0 && offset <= text.size() && text[offset - 1] == '<' ? offset - 1 : offset;
}

// The offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF), or nullopt. Names and values from
// the XML go into JSON documents and messages, which must be valid UTF-8.
std::optional<size_t> first_invalid_utf8(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    size_t length = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    if (byte(i + 1) < lo || byte(i + 1) > hi) return i;
    for (size_t k = 2; k < length; ++k)
      if ((byte(i + k) & 0xC0) != 0x80) return i;
    i += length;
  }
  return std::nullopt;
}

bool is_parameter_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// Reads one file and everything it includes. `<default>` parameters are shared by all files
// of the scene, in document order (an earlier default wins over a later one).
class DocumentReader {
 public:
  XmlElement read(std::string_view text, const fs::path& file, const XmlLocation* included_from) {
    const std::string name = file.lexically_normal().string();
    std::error_code ec;
    const fs::path identity = fs::weakly_canonical(file, ec);
    const std::string key = ec ? name : identity.string();
    if (std::find(include_stack_.begin(), include_stack_.end(), key) != include_stack_.end()) {
      std::string chain;
      for (const std::string& f : include_stack_) chain += f + " -> ";
      included_from->fail("include cycle: " + chain + key);
    }
    if (include_stack_.size() >= kMaxIncludeDepth)
      included_from->fail(fmt::format("includes nested deeper than {}", kMaxIncludeDepth));
    include_stack_.push_back(key);

    if (const auto bad = first_invalid_utf8(text))
      throw InputError(name, LineIndex(text).at(*bad).describe(),
                       fmt::format("invalid UTF-8 (byte 0x{:02X}): scene files are UTF-8 text",
                                   static_cast<unsigned char>(text[*bad])));
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed =
        doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
    const LineIndex lines(text);
    if (!parsed)
      throw InputError(name, lines.at(static_cast<size_t>(parsed.offset)).describe(),
                       std::string("XML syntax error: ") + parsed.description());

    const pugi::xml_node root = doc.document_element();
    const XmlLocation root_location{name, lines.at(element_start(root, text))};
    if (std::string_view(root.name()) != "scene")
      root_location.fail(fmt::format(
          "expected the root element <scene version=\"3.0.0\">, got <{}>", root.name()));
    XmlElement scene = convert(root, text, name, lines, file.parent_path(), 0);
    check_version(scene);
    include_stack_.pop_back();
    return scene;
  }

 private:
  static void check_version(const XmlElement& scene) {
    scene.allow_attributes({"version"});
    const std::string& version = scene.required_attribute("version");
    int major = -1, minor = -1, patch = -1;
    char tail = 0;
    if (std::sscanf(version.c_str(), "%d.%d.%d%c", &major, &minor, &patch, &tail) != 3 ||
        major < 0 || minor < 0 || patch < 0)
      scene.location.fail("expected version=\"MAJOR.MINOR.PATCH\", got \"" + version + "\"");
    if (major < 2)
      scene.location.fail("scene version " + version +
                          " uses the Mitsuba 0.x syntax (camelCase names), which this importer "
                          "does not read; it reads version 2.x and 3.x files");
    if (major > 3)
      scene.location.fail("scene version " + version +
                          " is newer than the Mitsuba 3 syntax this importer reads");
  }

  std::string substitute(const std::string& value, const XmlLocation& where) const {
    std::string out;
    for (size_t i = 0; i < value.size(); ++i) {
      if (value[i] != '$') {
        out += value[i];
        continue;
      }
      size_t end = i + 1;
      while (end < value.size() && is_parameter_char(value[end])) ++end;
      const std::string name = value.substr(i + 1, end - i - 1);
      if (name.empty()) where.fail("'$' must start a parameter name in \"" + value + "\"");
      const auto it = parameters_.find(name);
      if (it == parameters_.end()) {
        std::vector<std::string> known;
        for (const auto& entry : parameters_) known.push_back(entry.first);
        where.fail("undefined parameter '$" + name + "'" + did_you_mean(name, known) +
                   "; define it with <default name=\"" + name + "\" value=\"...\"/> before use");
      }
      out += it->second;
      i = end - 1;
    }
    return out;
  }

  XmlElement convert(const pugi::xml_node& node, std::string_view text, const std::string& file,
                     const LineIndex& lines, const fs::path& folder, size_t depth) {
    XmlElement element;
    element.tag = node.name();
    element.location = {file, lines.at(element_start(node, text))};
    if (depth >= kMaxXmlNesting)
      element.location.fail(fmt::format("elements nested deeper than {}", kMaxXmlNesting));
    for (const pugi::xml_attribute& a : node.attributes()) {
      element.attributes.emplace_back(a.name(), substitute(a.value(), element.location));
      // A character reference (&#xD800;) can decode to something that is not UTF-8.
      if (first_invalid_utf8(element.attributes.back().second))
        element.location.fail(fmt::format(
            "attribute '{}' of <{}> decodes to invalid UTF-8 (a character reference to a "
            "surrogate or beyond U+10FFFF?)",
            a.name(), element.tag));
    }

    for (const pugi::xml_node& child : node.children()) {
      if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
        const XmlLocation where{file, lines.at(static_cast<size_t>(child.offset_debug()))};
        where.fail(
            fmt::format("unexpected text inside <{}>: Mitsuba scenes give values as "
                        "attributes",
                        element.tag));
      }
      if (child.type() != pugi::node_element) continue;  // comments, processing instructions
      const std::string_view tag = child.name();
      if (tag == "default") {
        XmlElement d = convert(child, text, file, lines, folder, depth + 1);
        d.allow_attributes({"name", "value"});
        d.forbid_children();
        const std::string& name = d.required_attribute("name");
        if (name.empty() || !std::all_of(name.begin(), name.end(), is_parameter_char))
          d.location.fail("a <default> name must be letters, digits and '_', got \"" + name + "\"");
        parameters_.emplace(name, d.required_attribute("value"));
      } else if (tag == "include") {
        XmlElement include = convert(child, text, file, lines, folder, depth + 1);
        include.allow_attributes({"filename"});
        include.forbid_children();
        fs::path path(include.required_attribute("filename"));
        if (path.is_relative()) path = folder / path;
        std::string why;
        const auto included_text = try_read_text_file(path, &why);
        if (!included_text)
          include.location.fail("cannot read included file '" + path.lexically_normal().string() +
                                "': " + why);
        XmlElement included = read(*included_text, path, &include.location);
        for (XmlElement& grandchild : included.children)
          element.children.push_back(std::move(grandchild));
      } else {
        element.children.push_back(convert(child, text, file, lines, folder, depth + 1));
      }
    }
    return element;
  }

  std::map<std::string, std::string> parameters_;
  std::vector<std::string> include_stack_;  // the files being read, outermost first
};

}  // namespace

XmlElement read_mitsuba_document(const fs::path& file) {
  return parse_mitsuba_document(read_text_file(file), file);
}

XmlElement parse_mitsuba_document(std::string_view text, const fs::path& file) {
  return DocumentReader().read(text, file, nullptr);
}

}  // namespace gibench
