// `gibench report`: reads a matrix output folder and writes its report.html, copying each
// scene's reference EXR (and provenance) into report-files/ beside it so every image the
// page shows has its EXR next to the report.
#pragma once

#include <filesystem>
#include <optional>

#include "reports/report_html.h"

namespace gibench {

struct ReportResult {
  std::filesystem::path file;
  uintmax_t bytes = 0;
  size_t scenes = 0, images = 0;  // images embedded, references included
};

// `output` defaults to FOLDER/report.html. InputError for a folder that is not a matrix
// output or a malformed results.json; an unreadable image or reference becomes a note in
// the page, not a failure. The file is written atomically.
ReportResult write_report(const std::filesystem::path& folder,
                          const std::optional<std::filesystem::path>& output = std::nullopt);

// The viewer images of one scene: the reference from its store folder (copied to
// `report_files`/…) and the first seed's final image of every variant and budget. Hrefs
// are relative to `report_dir`.
SceneImages load_scene_images(const ReportData& data, size_t scene,
                              const std::filesystem::path& report_dir,
                              const std::filesystem::path& report_files);

}  // namespace gibench
