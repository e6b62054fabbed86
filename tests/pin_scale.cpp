// pin_scale FOLDER FACTOR: the mutation of tests/pin_cli_test.sh. Scales a pin's image by
// FACTOR and records the new EXR hash, so the pin still loads as intact and only its numbers
// are wrong; `gibench reference --verify` must then disagree.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "pin_fixtures.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: pin_scale FOLDER FACTOR\n");
    return 2;
  }
  try {
    gibench::testing_pins::scale_pin_image(argv[1], std::strtod(argv[2], nullptr));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pin_scale: %s\n", e.what());
    return 1;
  }
  return 0;
}
