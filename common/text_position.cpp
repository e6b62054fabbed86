#include "common/text_position.h"

#include <algorithm>

namespace gibench {

std::string TextPosition::describe() const {
  return std::to_string(line) + ":" + std::to_string(column);
}

LineIndex::LineIndex(std::string_view text) : text_(text) {
  line_starts_.push_back(0);
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts_.push_back(i + 1);
}

TextPosition LineIndex::at(size_t offset) const {
  offset = std::min(offset, text_.size());
  // The last line starting at or before offset.
  const auto next = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const size_t line = static_cast<size_t>(next - line_starts_.begin());
  TextPosition position;
  position.line = line;
  for (size_t i = line_starts_[line - 1]; i < offset; ++i)
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++position.column;
  return position;
}

}  // namespace gibench
