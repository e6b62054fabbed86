#include "harness/reference_config.h"

namespace gibench {

std::optional<std::filesystem::path> read_pinned_reference_folder(
    JsonObject& reference, const std::filesystem::path& base_folder) {
  const auto pinned = reference.optional("pinned");
  if (!pinned) return std::nullopt;
  for (const char* key : {"samples", "seed"})
    if (reference.has(key))
      reference.required(key).fail(
          "a pinned reference was made with its own samples and seed: give either "
          "{\"pinned\": FOLDER} or {\"samples\": N, \"seed\": S}, not both");
  std::filesystem::path folder = pinned->as_nonempty_string();
  if (folder.is_relative()) folder = base_folder / folder;
  return folder.lexically_normal();
}

}  // namespace gibench
