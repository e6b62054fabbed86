// libFuzzer target for the results.json reader of `gibench report` (docs/results-schema.md,
// "`results.json`"; docs/testing.md, "Fuzzing"): any byte string must either be read and
// turned into a report page or raise gibench::InputError — never crash, hang, read out of
// bounds (ASan), hit undefined behaviour (UBSan) or throw anything else. Run by
// scripts/fuzz.sh.
//
// The report also reads files that results.json names (references, cell images, stress.json);
// the fuzzer reads none: parse_report_results checks the file alone, and every scene gets the
// image set load_scene_images gives a scene whose reference is missing. The page is then
// rendered in memory, so the tables that read `derived` and the cell records are fuzzed too.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "reports/report_data.h"
#include "reports/report_html.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const std::string file = "/nonexistent-fuzz-dir/results.json";
    const gibench::ReportData report = gibench::parse_report_results(
        gibench::parse_json_text(text, file), file, "/nonexistent-fuzz-dir");
    std::vector<gibench::SceneImages> images(report.scenes.size());
    for (gibench::SceneImages& scene : images) scene.problem = "no reference (fuzzing)";
    const std::string html = gibench::render_report_html(report, images, {"fuzz", "fuzz"});
    (void)html;
  } catch (const gibench::InputError&) {
    // The expected outcome for malformed input.
  }
  return 0;
}
