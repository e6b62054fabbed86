// libFuzzer target for the matrix configuration reader (docs/results-schema.md, "Configuration";
// docs/testing.md, "Fuzzing"): any byte string must either parse and validate
// or raise gibench::InputError — never crash, hang, read out of bounds (ASan), hit undefined
// behaviour (UBSan) or throw anything else. Run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/input_error.h"
#include "common/json_reader.h"
#include "harness/matrix_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    // The same two steps as load_matrix_config, less the file read. Scene and reference paths
    // only resolve against a folder that does not exist; the reader never opens them (the
    // matrix runner loads the scenes later).
    const nlohmann::json json = gibench::parse_json_text(text, "/nonexistent-fuzz-dir/fuzz.json");
    const gibench::MatrixConfig config = gibench::parse_matrix_config(
        json, "/nonexistent-fuzz-dir/fuzz.json", "/nonexistent-fuzz-dir");
    (void)config;
  } catch (const gibench::InputError&) {
    // The expected outcome for malformed input.
  }
  return 0;
}
