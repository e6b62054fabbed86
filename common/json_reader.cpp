#include "common/json_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "common/counted.h"
#include "common/input_error.h"
#include "common/nearest_name.h"

namespace gibench {

using nlohmann::json;

namespace {

// fmt's "{}" is the shortest text that reads back as the same double: 0.1 stays "0.1".
std::string format_number(double v) {
  return fmt::format("{}", v);
}

// Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) on "'" + std::string(s).
std::string single_quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '\'';
  out += s;
  out += '\'';
  return out;
}

std::string join_quoted(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += single_quoted(n);
  }
  return out;
}

bool is_identifier(std::string_view key) {
  if (key.empty()) return false;
  const auto alpha = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(key[0])) return false;
  return std::all_of(key.begin(), key.end(),
                     [&](char c) { return alpha(c) || digit(c) || c == '-'; });
}

// 1-based line and column of byte `offset`; the column counts UTF-8 characters (lead bytes),
// since that is what editors show, and skips a leading byte-order mark.
std::string line_column(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1, column = 1;
  size_t i = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = std::min<size_t>(3, offset);
  for (; i < offset; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++column;
    }
  }
  return fmt::format("{}:{}", line, column);
}

// nlohmann's what() is "[json.exception.parse_error.101] parse error at line 3, column 0:
// syntax error ...". Its own line/column is unreliable (it reports column 0 after some
// tokens), so we drop the prefix and compute the position ourselves.
std::string nlohmann_detail(const std::string& what) {
  std::string s = what;
  if (!s.empty() && s[0] == '[') {
    const size_t close = s.find("] ");
    if (close != std::string::npos) s = s.substr(close + 2);
  }
  if (s.rfind("parse error", 0) == 0) {
    const size_t colon = s.find(": ");
    if (colon != std::string::npos) s = s.substr(colon + 2);
  }
  return s;
}

// Builds the DOM like nlohmann's own parser, but stops at a duplicate key: nlohmann would
// silently keep the last value, hiding a copy-paste mistake in a scene file.
class StrictDomBuilder {
 public:
  json root;

  // Set when parsing stopped.
  bool failed = false;
  std::string where, message;

  bool null() { return add(json(nullptr)); }
  bool boolean(bool v) { return add(json(v)); }
  bool number_integer(json::number_integer_t v) { return add(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return add(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return add(json(v)); }
  bool string(json::string_t& v) { return add(json(std::move(v))); }
  bool binary(json::binary_t& v) { return add(json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    const Open& top = stack_.back();
    if (top.node->contains(k)) {
      failed = true;
      where = json_child_path(top.path, k);
      message = "duplicate key " + single_quoted(k) + " (each key may appear once per object)";
      return false;
    }
    pending_key_ = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& e) {
    failed = true;
    error_position = position;
    error_token = last_token;
    error_id = e.id;
    message = nlohmann_detail(e.what());
    return false;
  }

  size_t error_position = 0;
  std::string error_token;
  int error_id = 0;

 private:
  struct Open {
    json* node;
    std::string path;
  };

  // Where the next value goes, and its path.
  std::pair<json*, std::string> slot() {
    if (stack_.empty()) return {&root, std::string()};
    Open& top = stack_.back();
    if (top.node->is_array()) {
      const std::string path = json_index_path(top.path, top.node->size());
      top.node->push_back(nullptr);
      return {&top.node->back(), path};
    }
    return {&(*top.node)[pending_key_], json_child_path(top.path, pending_key_)};
  }

  bool add(json&& v) {
    *slot().first = std::move(v);
    return true;
  }

  bool open(json&& container) {
    auto [node, path] = slot();
    *node = std::move(container);
    // Pointers stay valid: a parent only grows after this child is closed.
    stack_.push_back({node, std::move(path)});
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  std::vector<Open> stack_;
  std::string pending_key_;
};

}  // namespace

// ---------------------------------------------------------------------------------------
// Range

bool Range::contains(double v) const {
  const bool above = min_inclusive ? v >= min : v > min;
  const bool below = max_inclusive ? v <= max : v < max;
  return above && below;  // false for NaN
}

bool Range::bounded() const {
  return std::isfinite(min) || std::isfinite(max);
}

std::string Range::describe() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max) {
    if (min == max && min_inclusive && max_inclusive) return " equal to " + format_number(min);
    return fmt::format(" in {}{}, {}{}", min_inclusive ? '[' : '(', format_number(min),
                       format_number(max), max_inclusive ? ']' : ')');
  }
  if (has_min) return (min_inclusive ? " >= " : " > ") + format_number(min);
  if (has_max) return (max_inclusive ? " <= " : " < ") + format_number(max);
  return "";
}

Range Range::clamped_to(double lo, double hi) const {
  Range r = *this;
  if (lo > r.min) {
    r.min = lo;
    r.min_inclusive = true;
  }
  if (hi < r.max) {
    r.max = hi;
    r.max_inclusive = true;
  }
  return r;
}

// ---------------------------------------------------------------------------------------
// Paths, descriptions, files

std::string json_child_path(std::string_view parent, std::string_view key) {
  if (is_identifier(key)) {
    return parent.empty() ? std::string(key) : std::string(parent) + "." + std::string(key);
  }
  return std::string(parent) + "[" + json(std::string(key)).dump() + "]";
}

std::string json_index_path(std::string_view parent, size_t index) {
  return std::string(parent) + "[" + std::to_string(index) + "]";
}

std::string describe_json_value(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return value.dump();
    case json::value_t::number_float: {
      // dump() would print NaN and infinities as "null".
      const double v = value.get<double>();
      if (std::isnan(v)) return "NaN";
      if (std::isinf(v)) return v > 0 ? "infinity" : "-infinity";
      return format_number(v);
    }
    case json::value_t::string: {
      std::string s = value.dump();
      if (s.size() > 42) s = s.substr(0, 39) + "...\"";
      return "a string " + s;
    }
    case json::value_t::array:
      return value.empty() ? "an empty array" : "an array of " + counted(value.size(), "element");
    case json::value_t::object:
      return "an object";
    case json::value_t::binary:
      return "binary data";
    case json::value_t::discarded:
      break;
  }
  return "an invalid value";
}

// Refuses arrays and objects nested deeper than kMaxJsonNesting before the parser sees them:
// a DOM path per open level would make a file of a hundred thousand nested objects take
// seconds and gigabytes to refuse. One linear scan, outside strings (and their escapes).
void check_json_nesting(std::string_view text, const std::string& file) {
  size_t depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonNesting)
        throw InputError(file, line_column(text, i),
                         "arrays and objects nested more than " + std::to_string(kMaxJsonNesting) +
                             " levels deep (no gibench file needs more than a few)");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

json parse_json_text(std::string_view text, const std::string& file) {
  check_json_nesting(text, file);
  StrictDomBuilder builder;
  const char* begin = text.data();
  const bool ok = json::sax_parse(begin, begin + text.size(), &builder);
  if (ok && !builder.failed) return std::move(builder.root);
  if (!builder.where.empty()) throw InputError(file, builder.where, builder.message);
  // nlohmann's position is the number of characters read: the last one read (where the
  // parser noticed the problem) sits at position - 1. An overflowing number is reported
  // once it has been read completely, so point at its first character instead.
  size_t offset = builder.error_position > 0 ? builder.error_position - 1 : 0;
  std::string message = builder.message;
  if (builder.error_id == 406) {
    offset = builder.error_position >= builder.error_token.size()
                 ? builder.error_position - builder.error_token.size()
                 : 0;
    message += " (numbers must be finite and fit in a double)";
  }
  throw InputError(file, line_column(text, offset), message);
}

std::optional<std::string> try_read_text_file(const std::filesystem::path& path, std::string* why) {
  const auto fail = [&](std::string reason) -> std::optional<std::string> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return fail("no such file");
  if (std::filesystem::is_directory(status)) return fail("it is a directory");
  // A FIFO, socket or device would block or never end: only regular files are input.
  if (!std::filesystem::is_regular_file(status)) return fail("not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::strerror(errno));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) return fail("read error");
  return text;
}

std::string read_text_file(const std::filesystem::path& path) {
  std::string why;
  auto text = try_read_text_file(path, &why);
  if (!text) throw InputError(path.string(), "", "cannot read file: " + why);
  return std::move(*text);
}

json load_json_file(const std::filesystem::path& path) {
  return parse_json_text(read_text_file(path), path.string());
}

// ---------------------------------------------------------------------------------------
// JsonValue

JsonValue::JsonValue(const nlohmann::json& value, std::string file, std::string path)
    : value_(&value),
      file_(std::make_shared<const std::string>(std::move(file))),
      path_(std::move(path)) {}

JsonValue::JsonValue(const nlohmann::json& value, std::shared_ptr<const std::string> file,
                     std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

JsonValue JsonValue::child(const nlohmann::json& value, std::string path) const {
  return JsonValue(value, file_, std::move(path));
}

void JsonValue::fail(std::string_view message) const {
  throw InputError(*file_, path_, std::string(message));
}

void JsonValue::fail_expected(std::string_view expected) const {
  fail("expected " + std::string(expected) + ", got " + describe_json_value(*value_));
}

double JsonValue::as_double(const Range& range) const {
  if (!value_->is_number()) fail_expected("a number" + range.describe());
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail_expected("a finite number" + range.describe());
  if (!range.contains(v)) fail_expected("a number" + range.describe());
  return v;
}

float JsonValue::as_float(const Range& range) const {
  const double v = as_double(range);
  if (std::fabs(v) > static_cast<double>(std::numeric_limits<float>::max()))
    fail_expected("a number" + range.describe() + " that fits in a 32-bit float");
  const auto f = static_cast<float>(v);
  // Rounding can push a value out of range, e.g. 1e-50 > 0 becomes 0.0f.
  if (!range.contains(static_cast<double>(f)))
    fail(fmt::format("expected a number{}, got {}, which rounds to {} as a 32-bit float",
                     range.describe(), describe_json_value(*value_),
                     format_number(static_cast<double>(f))));
  return f;
}

int64_t JsonValue::as_int64(const Range& range) const {
  // [-2^63, 2^63): the doubles that convert to int64 without overflow.
  const Range limits = Range::right_open(-0x1p63, 0x1p63);
  const Range effective = range.clamped_to(-0x1p63, 0x1p63);
  const auto expect = [&]() -> std::string {
    return "an integer" + (range.bounded() ? range.describe() : limits.describe());
  };
  int64_t v = 0;
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) fail_expected(expect());
    v = static_cast<int64_t>(u);
  } else if (value_->is_number_integer()) {
    v = value_->get<int64_t>();
  } else if (value_->is_number_float()) {
    // JSON does not distinguish 2 from 2.0; accept any number with an integral value.
    const double d = value_->get<double>();
    if (!std::isfinite(d) || std::trunc(d) != d || !limits.contains(d)) fail_expected(expect());
    v = static_cast<int64_t>(d);
  } else {
    fail_expected(expect());
  }
  const auto d = static_cast<double>(v);
  if (!range.contains(d) || !effective.contains(d)) fail_expected(expect());
  return v;
}

int JsonValue::as_int(const Range& range) const {
  const double lo = std::numeric_limits<int>::min(), hi = std::numeric_limits<int>::max();
  const Range effective = range.clamped_to(lo, hi);
  const auto expect = [&]() -> std::string {
    return "an integer" + (range.bounded() ? range.describe() : effective.describe());
  };
  if (!value_->is_number()) fail_expected(expect());
  const double d = value_->get<double>();
  if (!std::isfinite(d) || std::trunc(d) != d || !effective.contains(d) || !range.contains(d))
    fail_expected(expect());
  return static_cast<int>(d);
}

bool JsonValue::as_bool() const {
  if (!value_->is_boolean()) fail_expected("true or false");
  return value_->get<bool>();
}

std::string JsonValue::as_string() const {
  if (!value_->is_string()) fail_expected("a string");
  return value_->get<std::string>();
}

std::string JsonValue::as_nonempty_string() const {
  if (!value_->is_string() || value_->get_ref<const std::string&>().empty())
    fail_expected("a non-empty string");
  return value_->get<std::string>();
}

namespace {
std::string vec3_expected(const Range& range) {
  return "an array of 3 numbers" + (range.bounded() ? " each" + range.describe() : "");
}
}  // namespace

vec3 JsonValue::as_vec3(const Range& component_range) const {
  if (!value_->is_array() || value_->size() != 3) fail_expected(vec3_expected(component_range));
  vec3 out;
  for (int i = 0; i < 3; ++i) {
    const auto index = static_cast<size_t>(i);
    out[i] = child((*value_)[index], json_index_path(path_, index)).as_float(component_range);
  }
  return out;
}

dvec3 JsonValue::as_dvec3() const {
  if (!value_->is_array() || value_->size() != 3) fail_expected(vec3_expected({}));
  dvec3 out;
  for (int i = 0; i < 3; ++i) {
    const auto index = static_cast<size_t>(i);
    out[i] = child((*value_)[index], json_index_path(path_, index)).as_double();
  }
  return out;
}

vec3 JsonValue::as_direction() const {
  const vec3 v = as_vec3();
  // Length in double: a float dot product can overflow (1e20) or underflow (1e-20) although
  // the direction is perfectly well defined.
  const dvec3 d(v);
  const double length = std::sqrt(glm::dot(d, d));
  if (!(length > 0.0) || !std::isfinite(length))
    fail("expected a vector of non-zero length, got " + value_->dump());
  const vec3 n(d / length);
  if (!is_finite(n)) fail("expected a vector of non-zero length, got " + value_->dump());
  return n;
}

size_t JsonValue::as_choice(const std::vector<std::string>& choices) const {
  const std::string expected = "one of " + join_quoted(choices);
  if (!value_->is_string()) fail_expected(expected);
  const auto& s = value_->get_ref<const std::string&>();
  const auto it = std::find(choices.begin(), choices.end(), s);
  if (it == choices.end())
    fail("expected " + expected + ", got " + single_quoted(s) + did_you_mean(s, choices));
  return static_cast<size_t>(it - choices.begin());
}

std::vector<JsonValue> JsonValue::as_array(size_t min_size, size_t max_size) const {
  constexpr size_t kUnbounded = std::numeric_limits<size_t>::max();
  std::string expected = "an array";
  if (min_size == max_size) {
    expected += " of " + counted(min_size, "element");
  } else if (max_size == kUnbounded) {
    if (min_size > 0) expected += " of at least " + counted(min_size, "element");
  } else {
    expected += fmt::format(" of {} to {} elements", min_size, max_size);
  }
  if (!value_->is_array() || value_->size() < min_size || value_->size() > max_size)
    fail_expected(expected);
  std::vector<JsonValue> out;
  out.reserve(value_->size());
  for (size_t i = 0; i < value_->size(); ++i)
    out.push_back(child((*value_)[i], json_index_path(path_, i)));
  return out;
}

JsonObject JsonValue::as_object() const {
  return JsonObject(*this);
}

// ---------------------------------------------------------------------------------------
// JsonObject

JsonObject::JsonObject(const JsonValue& value) : value_(value) {
  if (!value.json().is_object()) value.fail_expected("an object");
}

void JsonObject::declare(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
}

bool JsonObject::has(std::string_view key) {
  declare(key);
  return value_.json().contains(key);
}

std::optional<JsonValue> JsonObject::optional(std::string_view key) {
  declare(key);
  const auto it = value_.json().find(key);
  if (it == value_.json().end()) return std::nullopt;
  return value_.child(*it, json_child_path(value_.path(), key));
}

JsonValue JsonObject::required(std::string_view key, std::string_view expected) {
  if (auto v = optional(key)) return *v;
  std::string message = "missing required key " + single_quoted(key);
  if (!expected.empty()) message += " (" + std::string(expected) + ")";
  // A required key is usually missing because it is misspelled: point at the culprit.
  const std::vector<std::string> wanted{std::string(key)};
  for (const auto& item : value_.json().items()) {
    if (std::find(known_.begin(), known_.end(), item.key()) != known_.end()) continue;
    if (nearest_name(item.key(), wanted)) {
      message += "; found key " + single_quoted(item.key()) + did_you_mean(item.key(), wanted);
      break;
    }
  }
  fail(message);
}

std::optional<std::string> JsonObject::at_most_one_of(
    std::initializer_list<std::string_view> keys) {
  std::vector<std::string> names, present;
  for (std::string_view k : keys) {
    names.emplace_back(k);
    if (has(k)) present.emplace_back(k);
  }
  if (present.size() > 1)
    fail(fmt::format("{} and {} cannot both be given (expected {} of {})",
                     single_quoted(present[0]), single_quoted(present[1]),
                     names.size() == 2 ? "one" : "at most one", join_quoted(names)));
  if (present.empty()) return std::nullopt;
  return present[0];
}

std::string JsonObject::exactly_one_of(std::initializer_list<std::string_view> keys) {
  if (auto key = at_most_one_of(keys)) return *key;
  std::vector<std::string> names(keys.begin(), keys.end());
  std::string message = "expected exactly one of " + join_quoted(names);
  for (const auto& item : value_.json().items()) {
    if (std::find(known_.begin(), known_.end(), item.key()) != known_.end()) continue;
    if (nearest_name(item.key(), names)) {
      message += "; found key " + single_quoted(item.key()) + did_you_mean(item.key(), names);
      break;
    }
  }
  fail(message);
}

double JsonObject::get_double(std::string_view key, const Range& range) {
  return required(key, "a number" + range.describe()).as_double(range);
}
float JsonObject::get_float(std::string_view key, const Range& range) {
  return required(key, "a number" + range.describe()).as_float(range);
}
int JsonObject::get_int(std::string_view key, const Range& range) {
  return required(key, "an integer" + range.describe()).as_int(range);
}
bool JsonObject::get_bool(std::string_view key) {
  return required(key, "true or false").as_bool();
}
std::string JsonObject::get_string(std::string_view key) {
  return required(key, "a string").as_string();
}
std::string JsonObject::get_nonempty_string(std::string_view key) {
  return required(key, "a non-empty string").as_nonempty_string();
}
vec3 JsonObject::get_vec3(std::string_view key, const Range& component_range) {
  return required(key, vec3_expected(component_range)).as_vec3(component_range);
}
dvec3 JsonObject::get_dvec3(std::string_view key) {
  return required(key, vec3_expected({})).as_dvec3();
}
vec3 JsonObject::get_direction(std::string_view key) {
  return required(key, "an array of 3 numbers, not all zero").as_direction();
}

double JsonObject::get_double_or(std::string_view key, double fallback, const Range& range) {
  const auto v = optional(key);
  return v ? v->as_double(range) : fallback;
}
float JsonObject::get_float_or(std::string_view key, float fallback, const Range& range) {
  const auto v = optional(key);
  return v ? v->as_float(range) : fallback;
}
int JsonObject::get_int_or(std::string_view key, int fallback, const Range& range) {
  const auto v = optional(key);
  return v ? v->as_int(range) : fallback;
}
bool JsonObject::get_bool_or(std::string_view key, bool fallback) {
  const auto v = optional(key);
  return v ? v->as_bool() : fallback;
}
std::string JsonObject::get_string_or(std::string_view key, std::string fallback) {
  const auto v = optional(key);
  return v ? v->as_string() : fallback;
}
vec3 JsonObject::get_vec3_or(std::string_view key, vec3 fallback, const Range& component_range) {
  const auto v = optional(key);
  return v ? v->as_vec3(component_range) : fallback;
}

std::vector<std::pair<std::string, JsonValue>> JsonObject::members() {
  all_known_ = true;
  std::vector<std::pair<std::string, JsonValue>> out;
  for (const auto& item : value_.json().items())
    out.emplace_back(item.key(),
                     value_.child(item.value(), json_child_path(value_.path(), item.key())));
  return out;
}

void JsonObject::finish() const {
  if (all_known_) return;
  for (const auto& item : value_.json().items()) {
    const std::string& key = item.key();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string message = "unknown key " + single_quoted(key) + did_you_mean(key, known_);
    message +=
        known_.empty() ? "; no keys are allowed here" : "; valid keys: " + join_quoted(known_);
    throw InputError(value_.file(), json_child_path(value_.path(), key), message);
  }
}

std::string JsonObject::choice_list(const std::vector<std::string>& names) {
  return "one of " + join_quoted(names);
}

}  // namespace gibench
