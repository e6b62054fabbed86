#include <cstdio>

#include "harness/commands.h"
#include "reports/report_writer.h"

namespace gibench {

int report_command(const std::filesystem::path& folder,
                   const std::optional<std::filesystem::path>& output) {
  const ReportResult result = write_report(folder, output);
  std::printf("report: %zu scenes, %zu images embedded, %.1f MB -> %s\n", result.scenes,
              result.images, static_cast<double>(result.bytes) / 1e6, result.file.string().c_str());
  return 0;
}

}  // namespace gibench
