// Algorithm settings: each algorithm declares its settings (name, type, default, range,
// meaning); user values (`--set key=value`, or JSON from a configuration) are resolved
// against the declaration. An unknown key is an error naming it and the nearest valid key;
// a value of the wrong type or out of range is an error naming the key and the range.
// The resolved settings, defaults filled in, are written into every result.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gibench {

enum class SettingType { Integer, Real, Boolean, Choice };

struct SettingSpec {
  std::string name;
  SettingType type = SettingType::Integer;
  std::string description;
  nlohmann::json default_value;
  double minimum = -1e300, maximum = 1e300;  // Integer and Real, inclusive
  std::vector<std::string> choices;          // Choice

  static SettingSpec integer(std::string name, int64_t default_value, int64_t minimum,
                             int64_t maximum, std::string description);
  static SettingSpec real(std::string name, double default_value, double minimum, double maximum,
                          std::string description);
  static SettingSpec boolean(std::string name, bool default_value, std::string description);
  static SettingSpec choice(std::string name, std::string default_value,
                            std::vector<std::string> choices, std::string description);
  // "integer in [-1, 100000]", "one of grid, random, stratified"
  std::string describe_range() const;
};

// The `max_bounces` setting every algorithm that follows paths shares (docs/design.md,
// "Conventions"): scattering events per `counted` (default 64, −1 = unlimited), with an
// optional note appended to its meaning.
SettingSpec max_bounces_setting(const std::string& counted, const std::string& note = "");

class Settings {
 public:
  // `source` names where the values came from in messages ("--set", "config.json").
  static Settings resolve(const std::vector<SettingSpec>& specs,
                          const std::map<std::string, std::string>& text_values,
                          const std::string& owner, const std::string& source = "--set");
  static Settings resolve_json(const std::vector<SettingSpec>& specs, const nlohmann::json& values,
                               const std::string& owner, const std::string& source,
                               const std::string& json_path);

  int64_t integer(const std::string& name) const;
  double real(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& choice(const std::string& name) const;

  // Every setting with its effective value.
  const nlohmann::json& to_json() const { return values_; }

 private:
  const nlohmann::json& value(const std::string& name) const;
  nlohmann::json values_ = nlohmann::json::object();
};

// Parses "key=value" into the map, rejecting a missing '=' or an empty key; a repeated key
// is an error too (the second value would silently win otherwise).
void add_key_value(std::map<std::string, std::string>& out, const std::string& text);

}  // namespace gibench
