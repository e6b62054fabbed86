#include "harness/shipped_data.h"

#include <system_error>

#ifndef GIBENCH_SOURCE_DIR
#define GIBENCH_SOURCE_DIR "."
#endif

namespace gibench {

namespace fs = std::filesystem;

fs::path shipped_data_root() {
  std::error_code error;
  const fs::path binary = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    // <prefix>/bin/gibench → <prefix>/share/gibench (CMakeLists.txt, install rules).
    const fs::path installed = binary.parent_path().parent_path() / "share" / "gibench";
    if (fs::is_directory(installed / "scenes", error)) return installed;
  }
  return fs::path(GIBENCH_SOURCE_DIR);
}

fs::path shipped_scenes_folder() {
  return shipped_data_root() / "scenes";
}

}  // namespace gibench
