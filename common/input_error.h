// The one exception type for bad user input (scene files, settings, command-line values).
// It always says where: the file, then a line:column (JSON syntax) or a JSON path (content),
// then what was expected. The CLI turns it into exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace gibench {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, std::string what)
      : std::runtime_error(format(file, where, what)),
        file_(std::move(file)),
        where_(std::move(where)),
        detail_(std::move(what)) {}

  const std::string& file() const { return file_; }
  // "12:5" for syntax errors, "materials.white.albedo" for content errors, or empty.
  const std::string& where() const { return where_; }
  const std::string& detail() const { return detail_; }

 private:
  static std::string format(const std::string& file, const std::string& where,
                            const std::string& what) {
    std::string out = file;
    if (!where.empty()) out += (out.empty() ? "" : ": ") + where;
    return out + (out.empty() ? "" : ": ") + what;
  }
  std::string file_, where_, detail_;
};

}  // namespace gibench
