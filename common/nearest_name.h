// "Did you mean ...?" for misspelled keys, setting names and algorithm names.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gibench {

// Levenshtein distance (insertions, deletions, substitutions each cost 1).
size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `name`, if it is close enough to be a plausible typo: distance at
// most max(2, |name| / 3).
std::optional<std::string> nearest_name(std::string_view name,
                                        const std::vector<std::string>& candidates);

// " (did you mean 'albedo'?)" or "" — ready to append to a message.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace gibench
