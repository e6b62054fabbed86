// libFuzzer target for the PLY reader (common/ply_mesh.h; docs/testing.md, "Fuzzing"): any
// byte string must either become a triangle mesh or raise gibench::InputError — never crash,
// hang, read out of bounds (ASan), hit undefined behaviour (UBSan) or throw anything else.
// The reader takes the bytes themselves, so no file is read or written. Run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/input_error.h"
#include "common/ply_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const gibench::TriangleMesh mesh = gibench::parse_ply_mesh(bytes, "fuzz.ply");
    (void)mesh;
  } catch (const gibench::InputError&) {
    // The expected outcome for malformed input.
  }
  return 0;
}
