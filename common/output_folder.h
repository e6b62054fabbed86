// Refusing an output location before any work is done: a render or a run of hours must not
// end in "cannot write" with its result lost.
#pragma once

#include <filesystem>
#include <string_view>

namespace gibench {

// Creates `folder` (and its parents) and checks that a file can be written into it; throws
// InputError(option, folder, why) otherwise, also when `folder` exists and is not a folder.
void require_writable_folder(std::string_view option, const std::filesystem::path& folder);

}  // namespace gibench
