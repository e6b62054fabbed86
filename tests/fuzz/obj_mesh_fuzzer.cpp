// libFuzzer target for the OBJ reader (docs/scene-format.md, `"mesh"`; docs/testing.md,
// "Fuzzing"): any byte string must either become a triangle mesh or raise gibench::InputError
// — never crash, hang, read out of bounds (ASan), hit undefined behaviour (UBSan) or throw
// anything else. The reader takes the text itself, so no file is read or written. Run by
// scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/input_error.h"
#include "common/obj_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const gibench::ObjMesh obj = gibench::parse_obj_mesh(text, "fuzz.obj");
    (void)obj;
  } catch (const gibench::InputError&) {
    // The expected outcome for malformed input.
  }
  return 0;
}
