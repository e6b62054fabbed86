cmake_minimum_required(VERSION 3.25)
project(gibench VERSION 0.1.0 LANGUAGES CXX)

# Release by default: gibench measures speed, and a Debug build would measure the wrong thing.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GIBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GIBENCH_BUILD_BENCHMARKS "Build the Google Benchmark cases" ON)
option(GIBENCH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(GIBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GIBENCH_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(GIBENCH_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GIBENCH_BUILD_FUZZERS needs clang (use the 'fuzz' preset)")
  endif()
  # Coverage instrumentation everywhere, so the fuzzer sees the loader's branches.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GIBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# GCC's generic x86-64 tuning inlines a memset of known size from 33 bytes up as `rep stosq`,
# whose start-up costs tens of cycles on AMD Zen: every default-constructed path vertex (136
# bytes) paid it. Unrolled vector stores up to 256 bytes instead (docs/performance.md,
# "Round 8").
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-mmemset-strategy=unrolled_loop:256:noalign,libcall:-1:noalign)
endif()

# One INTERFACE target carries the warning flags; every gibench target links it.
add_library(gibench_warnings INTERFACE)
target_compile_options(gibench_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion-null)
if(GIBENCH_WARNINGS_AS_ERRORS)
  target_compile_options(gibench_warnings INTERFACE -Werror)
endif()

find_package(PkgConfig REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(pugixml REQUIRED)  # Mitsuba 3 XML scenes (libpugixml-dev)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)  # the report's packed images (reports/half_float.h)
# OpenImageIO's CMake config is broken on Debian 12: its imported target lists
# /usr/include/opencv4 as an include folder, which exists only when OpenCV's headers are
# installed, so CMake's generate step fails. Its pkg-config file is correct; use that.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# The code version (git describe, "-dirty" when the tree has changes) is regenerated on every
# build so results never carry a stale version.
add_custom_target(gibench_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CMAKE_BINARY_DIR}/generated/gibench_version.h
          -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/gibench_version.h
  COMMENT "Recording the code version")

add_subdirectory(common)
add_subdirectory(algorithms)
add_subdirectory(reports)
add_subdirectory(harness)

# `cmake --install build --prefix P`: P/bin/gibench, its shipped scenes, pins and check suite
# in P/share/gibench (where the binary looks first, harness/shipped_data.h; the suite's
# baselines live under tests/ there too, as in the source tree), the documentation in
# P/share/doc/gibench.
include(GNUInstallDirs)
install(TARGETS gibench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/gibench)
install(DIRECTORY tests/baselines DESTINATION ${CMAKE_INSTALL_DATADIR}/gibench/tests)
# The driver of the peer renderer mitsuba:path (harness/mitsuba_peer.h).
install(FILES scripts/mitsuba_render.py DESTINATION ${CMAKE_INSTALL_DATADIR}/gibench/scripts)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(GIBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GIBENCH_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(GIBENCH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
