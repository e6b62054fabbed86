#include "reports/table_cells.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "common/reference_noise.h"
#include "reports/html_escape.h"

namespace gibench {

using nlohmann::json;

std::string format_number(double value) {
  if (!std::isfinite(value)) return kMissingValue;
  return fmt::format("{:.3g}", value);
}

std::string format_seconds(double seconds) {
  if (!std::isfinite(seconds)) return kMissingValue;
  if (seconds < 1e-3) return fmt::format("{:.3g} µs", seconds * 1e6);
  if (seconds < 1.0) return fmt::format("{:.3g} ms", seconds * 1e3);
  return fmt::format("{:.3g} s", seconds);
}

std::string format_bytes(double bytes) {
  if (!std::isfinite(bytes)) return kMissingValue;
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  size_t unit = 0;
  while (bytes >= 1024.0 && unit + 1 < std::size(units)) {
    bytes /= 1024.0;
    ++unit;
  }
  return unit == 0 ? fmt::format("{:.0f} B", bytes) : fmt::format("{:.3g} {}", bytes, units[unit]);
}

std::string format_spread(double mean, double min, double max, std::string (*format)(double)) {
  const std::string low = format(min), high = format(max);
  if (low == high || !std::isfinite(min) || !std::isfinite(max)) return format(mean);
  return format(mean) + " (" + low + " – " + high + ")";
}

std::string text_cell(const std::string& text) {
  return "<td>" + escape_html(text) + "</td>";
}

std::string number_cell(const std::string& formatted) {
  return "<td class=\"num\">" + formatted + "</td>";
}

std::string header_row(std::initializer_list<const char*> names) {
  std::string out = "<tr>";
  for (const char* name : names) out += std::string("<th>") + name + "</th>";
  return out + "</tr>";
}

std::string rule_line(const std::string& rule_html) {
  return "<p class=\"rule\">" + rule_html + "</p>";
}

std::string json_text(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return kMissingValue;
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

double json_number(const json& object, const char* key) {
  if (!object.is_object()) return std::nan("");
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : std::nan("");
}

std::string json_string(const json& object, const char* key) {
  if (!object.is_object()) return "";
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : "";
}

std::string error_cell(double rel_mse, double noise_floor) {
  if (!std::isfinite(rel_mse)) return number_cell(kMissingValue);
  if (within_reference_noise(rel_mse, noise_floor))
    return "<td class=\"num below-floor\" title=\"below 10× the reference's noise floor (" +
           format_number(noise_floor) + "): not distinguishable from the reference\">" +
           format_number(rel_mse) + " <span class=\"floor-mark\">" + kReferenceNoiseMark +
           "</span></td>";
  return number_cell(format_number(rel_mse));
}

void ValueSpread::add(double v) {
  if (!std::isfinite(v)) return;
  sum += v;
  min = std::min(min, v);
  max = std::max(max, v);
  ++n;
}

double ValueSpread::mean() const {
  return n ? sum / static_cast<double>(n) : std::nan("");
}

}  // namespace gibench
