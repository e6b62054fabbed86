// Strict, path-tracking reading of JSON input (scene files, configs, suites).
//
// Every problem becomes an InputError that names the file, the JSON path of the offending
// value (`materials.white.albedo`, `shapes[3].radius`) and what was expected. Objects are
// read through JsonObject, which remembers every key the code asked about; finish() then
// rejects any other key, lists the valid ones and suggests the nearest (a typo in an
// optional key would otherwise be silently ignored and its default used).
//
// Typical use:
//   JsonObject o = JsonValue(json, file, "camera").as_object();
//   vec3 p = o.get_vec3("position");
//   float fov = o.get_float_or("fov_y", 45.0f, Range::open(0, 180));
//   o.finish();
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/math.h"

namespace gibench {

// A numeric interval, each end inclusive or exclusive; the one place where range checks and
// their wording ("in [0, 1]", "> 0") are defined.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  static Range any() { return {}; }
  static Range closed(double lo, double hi) { return {lo, hi, true, true}; }       // [lo, hi]
  static Range open(double lo, double hi) { return {lo, hi, false, false}; }       // (lo, hi)
  static Range left_open(double lo, double hi) { return {lo, hi, false, true}; }   // (lo, hi]
  static Range right_open(double lo, double hi) { return {lo, hi, true, false}; }  // [lo, hi)
  static Range at_least(double lo) { return {lo, any().max, true, true}; }         // >= lo
  static Range greater_than(double lo) { return {lo, any().max, false, true}; }    // > lo
  static Range at_most(double hi) { return {any().min, hi, true, true}; }          // <= hi
  static Range less_than(double hi) { return {any().min, hi, true, false}; }       // < hi

  bool contains(double v) const;
  bool bounded() const;
  // " in [0, 1]", " > 0", or "" when unbounded: ready to append to "a number".
  std::string describe() const;
  // The intersection with [lo, hi] (used to keep integer getters inside their type).
  Range clamped_to(double lo, double hi) const;
};

// Path syntax: `a.b`, `a[3]`; keys that are not identifiers are quoted: `materials["my mat"]`.
std::string json_child_path(std::string_view parent, std::string_view key);
std::string json_index_path(std::string_view parent, size_t index);

// Short description of a value for "got ..." in messages: `-3`, `a string "red"`, `null`.
std::string describe_json_value(const nlohmann::json& value);

// Strict JSON text parsing: RFC 8259 syntax (no comments, no trailing commas), no duplicate
// keys, no number literal that overflows a double (1e999). Syntax errors are InputError(file,
// "line:column", ...), 1-based, the column counting UTF-8 characters; the position is the
// character at which the parser noticed the error (the start of an overflowing number).
nlohmann::json parse_json_text(std::string_view text, const std::string& file);

// parse_json_text refuses arrays and objects nested deeper than this (an InputError at the
// line:column of the first one too deep), in one linear pass before parsing.
inline constexpr size_t kMaxJsonNesting = 64;

// The whole file, or nullopt with `why` set (missing, a directory, unreadable).
std::optional<std::string> try_read_text_file(const std::filesystem::path& path,
                                              std::string* why = nullptr);
// The whole file; InputError(path, "", "cannot read file: <why>") if it cannot be read.
std::string read_text_file(const std::filesystem::path& path);
// read_text_file + parse_json_text, the file named as given.
nlohmann::json load_json_file(const std::filesystem::path& path);

class JsonObject;

// One value in a JSON document together with where it is (file and path). Cheap to copy;
// refers to the nlohmann::json it was made from, which must outlive it.
class JsonValue {
 public:
  JsonValue(const nlohmann::json& value, std::string file, std::string path = {});

  const nlohmann::json& json() const { return *value_; }
  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }

  // InputError(file, path, message).
  [[noreturn]] void fail(std::string_view message) const;
  // InputError(file, path, "expected <expected>, got <value>").
  [[noreturn]] void fail_expected(std::string_view expected) const;

  // A finite number in `range` (integers are numbers too).
  double as_double(const Range& range = {}) const;
  // As as_double, and representable as a finite float.
  float as_float(const Range& range = {}) const;
  // An integral number (1 and 1.0 both qualify) in `range` and in the type's range.
  int as_int(const Range& range = {}) const;
  int64_t as_int64(const Range& range = {}) const;
  bool as_bool() const;
  std::string as_string() const;
  std::string as_nonempty_string() const;
  // An array of exactly 3 numbers, each in `component_range`.
  vec3 as_vec3(const Range& component_range = {}) const;
  // An array of exactly 3 finite numbers, kept in double (positions, before the render frame
  // rounds them to float: common/render_frame.h).
  dvec3 as_dvec3() const;
  // A vec3 with non-zero (finite) length, returned normalised.
  vec3 as_direction() const;
  // A string from `choices`; returns its index. Misspellings get a suggestion.
  size_t as_choice(const std::vector<std::string>& choices) const;
  template <class T>
  T as_enum(const std::vector<std::pair<std::string, T>>& table) const {
    std::vector<std::string> names;
    names.reserve(table.size());
    for (const auto& entry : table) names.push_back(entry.first);
    return table[as_choice(names)].second;
  }

  // An array with a size in [min_size, max_size]; elements carry paths `path[i]`.
  std::vector<JsonValue> as_array(size_t min_size = 0,
                                  size_t max_size = std::numeric_limits<size_t>::max()) const;
  // An object, read key by key (see JsonObject).
  JsonObject as_object() const;

 private:
  const nlohmann::json* value_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  JsonValue(const nlohmann::json& value, std::shared_ptr<const std::string> file, std::string path);
  JsonValue child(const nlohmann::json& value, std::string path) const;
  friend class JsonObject;
};

// An object read key by key. Every key asked about (present or not) is a valid key; finish()
// rejects the rest. Call finish() once all keys have been read (it cannot run in the
// destructor, which must not throw).
class JsonObject {
 public:
  explicit JsonObject(const JsonValue& value);  // fails unless value is an object

  const JsonValue& value() const { return value_; }
  const std::string& path() const { return value_.path(); }
  const std::string& file() const { return value_.file(); }
  [[noreturn]] void fail(std::string_view message) const { value_.fail(message); }

  // Declares `key` valid and says whether it is present.
  bool has(std::string_view key);
  // Declares `key` valid; the value if present.
  std::optional<JsonValue> optional(std::string_view key);
  // Declares `key` valid; fails if absent ("missing required key 'k' (expected ...)", with a
  // hint when a present, undeclared key looks like a misspelling of it).
  JsonValue required(std::string_view key, std::string_view expected = {});
  // Declares all `keys` valid; exactly one must be present; returns it.
  std::string exactly_one_of(std::initializer_list<std::string_view> keys);
  // Declares all `keys` valid; at most one may be present; returns it if any.
  std::optional<std::string> at_most_one_of(std::initializer_list<std::string_view> keys);

  // Required values.
  double get_double(std::string_view key, const Range& range = {});
  float get_float(std::string_view key, const Range& range = {});
  int get_int(std::string_view key, const Range& range = {});
  bool get_bool(std::string_view key);
  std::string get_string(std::string_view key);
  std::string get_nonempty_string(std::string_view key);
  vec3 get_vec3(std::string_view key, const Range& component_range = {});
  dvec3 get_dvec3(std::string_view key);
  vec3 get_direction(std::string_view key);
  template <class T>
  T get_enum(std::string_view key, const std::vector<std::pair<std::string, T>>& table) {
    return required(key, expected_choice(table)).as_enum(table);
  }

  // Optional values with a default (the default itself is not range-checked).
  double get_double_or(std::string_view key, double fallback, const Range& range = {});
  float get_float_or(std::string_view key, float fallback, const Range& range = {});
  int get_int_or(std::string_view key, int fallback, const Range& range = {});
  bool get_bool_or(std::string_view key, bool fallback);
  std::string get_string_or(std::string_view key, std::string fallback);
  vec3 get_vec3_or(std::string_view key, vec3 fallback, const Range& component_range = {});
  template <class T>
  T get_enum_or(std::string_view key, T fallback,
                const std::vector<std::pair<std::string, T>>& table) {
    const auto v = optional(key);
    return v ? v->as_enum(table) : fallback;
  }

  // All members, for objects used as maps (name → thing); every key is valid.
  std::vector<std::pair<std::string, JsonValue>> members();

  // Fails on the first key that was never declared, naming its path, the valid keys and the
  // nearest valid key.
  void finish() const;

 private:
  void declare(std::string_view key);
  template <class T>
  static std::string expected_choice(const std::vector<std::pair<std::string, T>>& table) {
    std::vector<std::string> names;
    for (const auto& entry : table) names.push_back(entry.first);
    return choice_list(names);
  }
  static std::string choice_list(const std::vector<std::string>& names);

  JsonValue value_;
  std::vector<std::string> known_;  // declared keys, in the order asked
  bool all_known_ = false;          // members() was called
};

}  // namespace gibench
