// Byte offsets in a text file turned into the 1-based line:column that error messages give.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gibench {

struct TextPosition {
  size_t line = 1;
  size_t column = 1;             // counts UTF-8 characters, like the JSON reader's syntax errors
  std::string describe() const;  // "12:5"
};

// The start of every line of a text, so that many offsets can be located without rescanning
// it (an XML scene locates every element). Lines end at '\n'; a '\r' before it belongs to the
// line. Refers to the text, which must outlive it.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  // The position of the byte at `offset`; an offset at or past the end is the position just
  // after the last character.
  TextPosition at(size_t offset) const;

 private:
  std::string_view text_;
  std::vector<size_t> line_starts_;
};

}  // namespace gibench
