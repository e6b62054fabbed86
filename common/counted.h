// A count with its noun in the right number, for messages: "1 sample", "2 samples",
// "1 pass", "3 passes".
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

namespace gibench {

// `plural_form` defaults to `singular` + "s".
inline std::string counted(uint64_t n, std::string_view singular,
                           std::string_view plural_form = {}) {
  std::string out = std::to_string(n);
  out += ' ';
  if (n == 1) {
    out += singular;
  } else if (!plural_form.empty()) {
    out += plural_form;
  } else {
    out += singular;
    out += 's';
  }
  return out;
}

// A count of an algorithm's passes in its `pass_unit` ("sample per pixel", "pass (visible
// points and a photon pass)"): the noun before the first " per " or " (" takes the plural,
// "2 samples per pixel", "3 passes (visible points and a photon pass)".
inline std::string counted_unit(uint64_t n, std::string_view unit) {
  std::string out = std::to_string(n) + ' ';
  size_t head = std::min(unit.find(" per "), unit.find(" ("));
  if (head == std::string_view::npos) head = unit.size();
  out += unit.substr(0, head);
  if (n != 1) out += unit.substr(0, head).ends_with('s') ? "es" : "s";
  out += unit.substr(head);
  return out;
}

}  // namespace gibench
