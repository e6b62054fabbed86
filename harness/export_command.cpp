// `gibench export --format mitsuba SCENE -o FILE.xml` (docs/scene-format.md, "Exporting to
// Mitsuba 3").
#include <cstdio>
#include <string>
#include <system_error>

#include "common/counted.h"
#include "common/input_error.h"
#include "common/mitsuba_xml_export.h"
#include "common/scene_loader.h"
#include "harness/commands.h"

namespace gibench {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string>& export_formats() {
  static const std::vector<std::string> formats = {"mitsuba"};
  return formats;
}

}  // namespace

int export_command(const fs::path& scene_file, const std::string& format, const fs::path& out) {
  // Every check comes before the first file is written.
  bool known = false;
  std::string supported;
  for (const std::string& f : export_formats()) {
    known = known || f == format;
    supported += (supported.empty() ? "'" : ", '") + f + "'";
  }
  if (!known)
    throw InputError("--format", format, "unknown export format; supported: " + supported);
  std::error_code ec;
  if (out.empty() || out.filename().empty() || fs::is_directory(out, ec))
    throw InputError("--out", out.string(), "expected a file name (FILE.xml), not a folder");
  const Scene scene = load_scene(scene_file);
  for (const std::string& w : scene.load_report.warnings)
    std::fprintf(stderr, "gibench: warning: %s\n", w.c_str());
  const bool replacing = fs::exists(out, ec);
  const std::vector<fs::path> written = export_mitsuba_xml(scene, out);
  const size_t meshes = written.size() - 1;  // the XML is the last file written
  const std::string mesh_part = meshes == 0 ? std::string()
                                            : " and " + counted(meshes, "mesh", "meshes") + " in " +
                                                  written.front().parent_path().string();
  std::printf("%s: wrote %s%s%s\n", scene_file.string().c_str(), out.string().c_str(),
              mesh_part.c_str(), replacing ? " (replaced the file that was there)" : "");
  return 0;
}

}  // namespace gibench
