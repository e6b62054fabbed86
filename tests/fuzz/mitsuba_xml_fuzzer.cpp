// libFuzzer target for the Mitsuba 3 XML importer (common/mitsuba_xml_loader.h;
// docs/testing.md, "Fuzzing"): any byte string must either load or raise gibench::InputError
// — never crash, hang, read out of bounds (ASan), hit undefined behaviour (UBSan) or throw
// anything else. Run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/input_error.h"
#include "common/mitsuba_xml_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    // Includes and mesh files resolve against a folder that does not exist, so the fuzzer
    // never reads files of this machine; they fail as InputError like any missing file.
    const gibench::Scene scene =
        gibench::parse_mitsuba_xml_scene(text, "/nonexistent-fuzz-dir/fuzz.xml");
    (void)gibench::required_features(scene);
  } catch (const gibench::InputError&) {
    // The expected outcome for malformed input.
  }
  return 0;
}
