# libFuzzer targets (clang only; CMakePresets.json preset "fuzz", run by scripts/fuzz.sh).
add_executable(scene_loader_fuzzer scene_loader_fuzzer.cpp)
target_link_libraries(scene_loader_fuzzer PRIVATE gibench_common gibench_warnings)
target_link_options(scene_loader_fuzzer PRIVATE -fsanitize=fuzzer)
