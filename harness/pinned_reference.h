// Pinned references (docs/references.md): references committed to the repository, made once
// with far more samples than anything measured against them, and never rebuilt by the code
// under test. A pin is a folder PINNED/<scene stem>-<W>x<H>/ with reference.exr (mean R, G, B
// and the variance of the mean variance.R, .G, .B) and provenance.json, which records the
// content hash of the scene it was made from (resolution applied) and the hash of the EXR's
// bytes. A pin is used only for the scene content it was made for, and only while its EXR
// still has the recorded hash.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "harness/reference_store.h"

namespace gibench {

inline constexpr int kPinFormat = 1;

// "<scene stem>-<W>x<H>", the folder a pin of `scene_file` at that resolution lives in.
std::string pin_folder_name(const std::filesystem::path& scene_file, int width, int height);

// The pin of `scene_file` at `resolution` (the scene's own when none) in `pinned_folder`: the
// folder named for the scene and resolution when its recorded content hash is the scene's,
// else any other pin with that content hash (the same scene under another file name). Renders
// nothing. InputError naming the scene file, the pinned folder and what to do when no pin
// matches (make one with `gibench reference --pin`), when the named folder was made for other
// content (stale: the scene changed since pinning), or when the matching pin is corrupt.
// The matrix and check runners use it through ReferenceRequest::pinned_folder; it is also the
// validation step to run before any cell renders.
Reference load_pinned_reference(const std::filesystem::path& scene_file,
                                const std::optional<std::pair<int, int>>& resolution,
                                const std::filesystem::path& pinned_folder);

// InputError (stale: the scene changed since it was pinned, with how to make the pin again)
// unless `scene_file`, loaded at the pin's resolution, has the content hash the pin records.
void check_pin_matches_scene(const Reference& pin, const std::filesystem::path& scene_file);

// One pin folder, without its scene: provenance.json parsed and checked (a pin of this format),
// reference.exr checked against the recorded hash and size, then loaded. InputError naming the
// file and what is wrong otherwise.
Reference read_pin_folder(const std::filesystem::path& folder);

// The folders in `pinned_folder` that hold a provenance.json, sorted by name; hidden folders
// (a pin being written) are skipped. Empty when the folder does not exist.
std::vector<std::filesystem::path> list_pin_folders(const std::filesystem::path& pinned_folder);

// The scene file a pin records ("scene_file"): relative to `source_dir` (the repository) unless
// it was recorded as an absolute path.
std::filesystem::path pinned_scene_file(const Reference& pin,
                                        const std::filesystem::path& source_dir);

// How a pin records its scene file: relative to `source_dir` when the file lies inside it,
// absolute otherwise.
std::string recorded_scene_path(const std::filesystem::path& scene_file,
                                const std::filesystem::path& source_dir);

}  // namespace gibench
