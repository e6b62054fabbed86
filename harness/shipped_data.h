// Where the shipped scenes, pins and check suite are: beside an installed binary
// (<prefix>/share/gibench, put there by `cmake --install`), else in the source tree the
// binary was built from. Found at run time from the binary's own path, so an installed
// gibench works after the source tree is gone.
#pragma once

#include <filesystem>

namespace gibench {

// The folder holding scenes/ (and tests/baselines/, which the check suite refers to).
std::filesystem::path shipped_data_root();
// shipped_data_root() / "scenes".
std::filesystem::path shipped_scenes_folder();

}  // namespace gibench
