#include "common/settings.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "common/input_error.h"
#include "common/nearest_name.h"

namespace gibench {

using nlohmann::json;

SettingSpec SettingSpec::integer(std::string name, int64_t default_value, int64_t minimum,
                                 int64_t maximum, std::string description) {
  SettingSpec s;
  s.name = std::move(name);
  s.type = SettingType::Integer;
  s.default_value = default_value;
  s.minimum = static_cast<double>(minimum);
  s.maximum = static_cast<double>(maximum);
  s.description = std::move(description);
  return s;
}

SettingSpec SettingSpec::real(std::string name, double default_value, double minimum,
                              double maximum, std::string description) {
  SettingSpec s;
  s.name = std::move(name);
  s.type = SettingType::Real;
  s.default_value = default_value;
  s.minimum = minimum;
  s.maximum = maximum;
  s.description = std::move(description);
  return s;
}

SettingSpec SettingSpec::boolean(std::string name, bool default_value, std::string description) {
  SettingSpec s;
  s.name = std::move(name);
  s.type = SettingType::Boolean;
  s.default_value = default_value;
  s.description = std::move(description);
  return s;
}

SettingSpec SettingSpec::choice(std::string name, std::string default_value,
                                std::vector<std::string> choices, std::string description) {
  SettingSpec s;
  s.name = std::move(name);
  s.type = SettingType::Choice;
  s.default_value = std::move(default_value);
  s.choices = std::move(choices);
  s.description = std::move(description);
  return s;
}

SettingSpec max_bounces_setting(const std::string& counted, const std::string& note) {
  return SettingSpec::integer("max_bounces", 64, -1, 1000000,
                              "scattering events per " + counted + "; -1 = unlimited" +
                                  (note.empty() ? "" : " (" + note + ")") +
                                  "; 0 = emitters seen directly only, 1 = direct light");
}

std::string SettingSpec::describe_range() const {
  auto number = [](double v) {
    json j = v;
    if (std::floor(v) == v && std::fabs(v) < 1e15) j = static_cast<int64_t>(v);
    return j.dump();
  };
  switch (type) {
    case SettingType::Integer:
      return "integer in [" + number(minimum) + ", " + number(maximum) + "]";
    case SettingType::Real:
      return "number in [" + number(minimum) + ", " + number(maximum) + "]";
    case SettingType::Boolean:
      return "true or false";
    case SettingType::Choice: {
      std::string out = "one of ";
      for (size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + choices[i];
      return out;
    }
  }
  return "";
}

namespace {

const SettingSpec& find_spec(const std::vector<SettingSpec>& specs, const std::string& key,
                             const std::string& owner, const std::string& source,
                             const std::string& where) {
  for (const SettingSpec& s : specs)
    if (s.name == key) return s;
  std::vector<std::string> names;
  std::string listed;
  for (const SettingSpec& s : specs) {
    names.push_back(s.name);
    listed += (listed.empty() ? "" : ", ") + s.name;
  }
  throw InputError(source, where,
                   "'" + owner + "' has no setting '" + key + "'" + did_you_mean(key, names) +
                       "; its settings are: " + (listed.empty() ? "(none)" : listed));
}

// Checks a JSON value against the spec and returns it in canonical form.
json check_value(const SettingSpec& spec, const json& value, const std::string& source,
                 const std::string& where) {
  auto fail = [&](const std::string& got) -> json {
    throw InputError(source, where, "expected " + spec.describe_range() + ", got " + got);
  };
  switch (spec.type) {
    case SettingType::Integer: {
      if (!value.is_number()) return fail(value.dump());
      const double v = value.get<double>();
      if (std::floor(v) != v) return fail(value.dump());
      if (v < spec.minimum || v > spec.maximum) return fail(value.dump());
      return static_cast<int64_t>(v);
    }
    case SettingType::Real: {
      if (!value.is_number()) return fail(value.dump());
      const double v = value.get<double>();
      if (!std::isfinite(v) || v < spec.minimum || v > spec.maximum) return fail(value.dump());
      return v;
    }
    case SettingType::Boolean:
      if (!value.is_boolean()) return fail(value.dump());
      return value;
    case SettingType::Choice: {
      if (!value.is_string()) return fail(value.dump());
      const std::string s = value.get<std::string>();
      for (const std::string& c : spec.choices)
        if (c == s) return value;
      throw InputError(source, where,
                       "expected " + spec.describe_range() + ", got '" + s + "'" +
                           did_you_mean(s, spec.choices));
    }
  }
  return fail(value.dump());
}

// Text from the command line to JSON, typed by the spec.
json parse_text(const SettingSpec& spec, const std::string& text, const std::string& source,
                const std::string& where) {
  auto fail = [&]() -> json {
    throw InputError(source, where, "expected " + spec.describe_range() + ", got '" + text + "'");
  };
  switch (spec.type) {
    case SettingType::Integer: {
      int64_t v = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (error != std::errc() || end != text.data() + text.size()) return fail();
      return v;
    }
    case SettingType::Real: {
      double v = 0.0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (error != std::errc() || end != text.data() + text.size()) return fail();
      return v;
    }
    case SettingType::Boolean:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      return fail();
    case SettingType::Choice:
      return text;
  }
  return fail();
}

}  // namespace

Settings Settings::resolve(const std::vector<SettingSpec>& specs,
                           const std::map<std::string, std::string>& text_values,
                           const std::string& owner, const std::string& source) {
  Settings out;
  for (const SettingSpec& s : specs) out.values_[s.name] = s.default_value;
  for (const auto& [key, text] : text_values) {
    const std::string where = key + "=" + text;
    const SettingSpec& spec = find_spec(specs, key, owner, source, where);
    out.values_[key] = check_value(spec, parse_text(spec, text, source, where), source, where);
  }
  return out;
}

Settings Settings::resolve_json(const std::vector<SettingSpec>& specs, const json& values,
                                const std::string& owner, const std::string& source,
                                const std::string& json_path) {
  if (!values.is_object())
    throw InputError(source, json_path, "expected an object of settings, got " + values.dump());
  Settings out;
  for (const SettingSpec& s : specs) out.values_[s.name] = s.default_value;
  for (const auto& [key, value] : values.items()) {
    const std::string where = json_path.empty() ? key : json_path + "." + key;
    const SettingSpec& spec = find_spec(specs, key, owner, source, where);
    out.values_[key] = check_value(spec, value, source, where);
  }
  return out;
}

const json& Settings::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("setting '" + name + "' read but never declared");
  return *it;
}

int64_t Settings::integer(const std::string& name) const {
  return value(name).get<int64_t>();
}
double Settings::real(const std::string& name) const {
  return value(name).get<double>();
}
bool Settings::boolean(const std::string& name) const {
  return value(name).get<bool>();
}
const std::string& Settings::choice(const std::string& name) const {
  return value(name).get_ref<const std::string&>();
}

void add_key_value(std::map<std::string, std::string>& out, const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0)
    throw InputError("--set", text, "expected key=value");
  const std::string key = text.substr(0, equals);
  if (out.count(key)) throw InputError("--set", text, "setting '" + key + "' given twice");
  out[key] = text.substr(equals + 1);
}

}  // namespace gibench
