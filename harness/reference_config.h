// The "reference" object of a matrix configuration and of a check suite: either the
// reference store's {"samples": N, "seed": S} or the pinned references {"pinned": FOLDER}
// (docs/references.md), never both.
#pragma once

#include <filesystem>
#include <optional>

#include "common/json_reader.h"

namespace gibench {

// The pinned folder, resolved against `base_folder` when relative, if `reference` has
// "pinned"; nothing otherwise (the caller reads "samples" and "seed"). InputError with the
// JSON path when "pinned" comes with "samples" or "seed", or is not a non-empty string.
std::optional<std::filesystem::path> read_pinned_reference_folder(
    JsonObject& reference, const std::filesystem::path& base_folder);

}  // namespace gibench
