// A count with its noun in the right number, for messages: "1 sample", "2 samples",
// "1 pass", "3 passes".
#pragma once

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

}  // namespace gibench
