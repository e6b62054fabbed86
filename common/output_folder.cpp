#include "common/output_folder.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>

#include "common/input_error.h"

namespace gibench {

namespace fs = std::filesystem;

void require_writable_folder(std::string_view option, const fs::path& folder) {
  const std::string name(option);
  const fs::path where = folder.empty() ? fs::path(".") : folder;
  std::error_code error;
  if (fs::exists(where, error) && !fs::is_directory(where, error))
    throw InputError(name, where.string(), "exists and is not a folder");
  fs::create_directories(where, error);
  if (error) throw InputError(name, where.string(), "cannot create the folder: " + error.message());
  const fs::path probe = where / fmt::format(".gibench-write-test-{}", getpid());
  bool writable = false;
  {
    std::ofstream out(probe);
    writable = static_cast<bool>(out << "x");
  }
  fs::remove(probe, error);
  if (!writable) throw InputError(name, where.string(), "cannot write into the folder");
}

}  // namespace gibench
