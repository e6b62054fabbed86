# libFuzzer targets (clang only; CMakePresets.json preset "fuzz", run by scripts/fuzz.sh), one
# per input reader (docs/testing.md, "Fuzzing"). The target name minus "_fuzzer" names its
# corpus (corpus/<name>/) and dictionary (dictionaries/<name>.dict).
function(gibench_add_fuzzer name)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp ${ARGN})
  target_link_libraries(${name}_fuzzer PRIVATE gibench_common gibench_warnings)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endfunction()

gibench_add_fuzzer(scene_loader)
gibench_add_fuzzer(obj_mesh)
gibench_add_fuzzer(ply_mesh)
gibench_add_fuzzer(mitsuba_xml)
# The matrix configuration reader is built from its own sources rather than by linking
# gibench_harness, so the fuzz build does not compile the whole command-line tool (the CI
# smoke run builds every target). It needs the algorithm registry to check variants.
gibench_add_fuzzer(matrix_config ${PROJECT_SOURCE_DIR}/harness/matrix_config.cpp
                   ${PROJECT_SOURCE_DIR}/harness/budget.cpp
                   ${PROJECT_SOURCE_DIR}/harness/reference_config.cpp)
target_link_libraries(matrix_config_fuzzer PRIVATE gibench_algorithms)
gibench_add_fuzzer(results)
target_link_libraries(results_fuzzer PRIVATE gibench_reports)
