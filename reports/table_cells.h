// The building blocks of the report's tables: number formats as the tables print them, HTML
// cells, and lenient reads of numbers from results JSON. Text from a results file goes only
// through text_cell (or escape_html), never through number_cell (docs/report.md,
// "Escaping").
#pragma once

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

namespace gibench {

inline constexpr const char* kMissingValue = "—";

// 3 significant digits; "—" for a missing (non-finite) value.
std::string format_number(double value);
std::string format_seconds(double seconds);
std::string format_bytes(double bytes);
// "mean (min – max)", or just the mean when min and max agree; `format` is one of the above.
std::string format_spread(double mean, double min, double max,
                          std::string (*format)(double) = format_number);

std::string text_cell(const std::string& text);         // escaped
std::string number_cell(const std::string& formatted);  // gibench's own formatting only
std::string header_row(std::initializer_list<const char*> names);
// A one-line statement of the rule a table follows, under it.
std::string rule_line(const std::string& rule_html);

// A JSON value as table text: strings as they are, null as "—", anything else as compact
// JSON (invalid UTF-8 replaced rather than thrown on: a report must not fail on a machine
// string). Escape before placing it.
std::string json_text(const nlohmann::json& value);
// object[key] as a number; NaN when absent or not a number.
double json_number(const nlohmann::json& object, const char* key);
// object[key] as a string; "" when absent or not a string (null included).
std::string json_string(const nlohmann::json& object, const char* key);

// An error with its reference-noise mark: below kReferenceNoiseFactor × the reference's
// noise floor (common/reference_noise.h) it cannot be told from the reference's own noise,
// so it is never shown as a measured win.
std::string error_cell(double rel_mse, double noise_floor);
inline constexpr const char* kReferenceNoiseMark = "&lt; 10× floor";

// Mean, min and max of the finite values added.
struct ValueSpread {
  double sum = 0.0, min = INFINITY, max = -INFINITY;
  size_t n = 0;
  void add(double v);
  double mean() const;
};

}  // namespace gibench
