find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file, each registered with ctest test by test, all its tests under one
# label (docs/testing.md, "Labels"): `unit` (deterministic, fast), `statistical` (Monte Carlo
# estimates judged by statistical tests), and for the scripts below `cli`, `browser`, `slurm`,
# `faults`.
function(gibench_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE gibench_algorithms gibench_common gibench_warnings
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GIBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GIBENCH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${label})
endfunction()

gibench_add_test(test_sampling statistical test_sampling.cpp)
gibench_add_test(test_statistics unit test_statistics.cpp)
gibench_add_test(test_scene_loader unit test_scene_loader.cpp)
gibench_add_test(test_mitsuba_xml unit test_mitsuba_xml.cpp)
gibench_add_test(test_mitsuba_xml_export unit test_mitsuba_xml_export.cpp)
gibench_add_test(test_camera unit test_camera.cpp)
gibench_add_test(test_intersection unit test_intersection.cpp)
# Its eight-lane checks return simd.h's 32-byte vectors from inline functions (-Wpsabi: the
# ABI would differ with AVX; no such call leaves the file).
set_source_files_properties(test_intersection.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
gibench_add_test(test_bsdf statistical test_bsdf.cpp)
gibench_add_test(test_glossy_bsdf statistical test_glossy_bsdf.cpp)
gibench_add_test(test_film unit test_film.cpp)
gibench_add_test(test_path_tracer statistical test_path_tracer.cpp)
gibench_add_test(test_light_sampling statistical test_light_sampling.cpp)
gibench_add_test(test_whitted_optics statistical test_whitted_optics.cpp)
gibench_add_test(test_whitted_direct_light statistical test_whitted_direct_light.cpp)
gibench_add_test(test_whitted_termination statistical test_whitted_termination.cpp)

# The command line, end to end.
# cmake --install into a scratch prefix; the installed binary finds its data beside itself.
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install PROPERTIES TIMEOUT 300 LABELS cli)
# results.json, cell.json, stress.json and check.json against docs/schemas/.
add_test(NAME json_schemas COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/json_schemas_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(json_schemas PROPERTIES TIMEOUT 300 LABELS cli)
# A matrix mixing gibench's algorithms with the peer renderer mitsuba:path (docs/peers.md).
add_test(NAME peer_matrix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/peer_matrix_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(peer_matrix PROPERTIES TIMEOUT 300 LABELS peer)
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gibench>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES TIMEOUT 300 LABELS cli)
add_test(NAME progress_interrupt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/progress_interrupt_test.sh $<TARGET_FILE:gibench>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(progress_interrupt PROPERTIES TIMEOUT 300 LABELS cli)
gibench_add_test(test_robustness unit test_robustness.cpp)
gibench_add_test(test_metrics unit test_metrics.cpp)
gibench_add_test(test_reference_store unit test_reference_store.cpp)
target_link_libraries(test_reference_store PRIVATE gibench_harness)
gibench_add_test(test_photon statistical test_photon.cpp)
gibench_add_test(test_bdpt statistical test_bdpt.cpp)
target_link_libraries(test_bdpt PRIVATE gibench_harness)
gibench_add_test(test_matrix unit test_matrix.cpp)
target_link_libraries(test_matrix PRIVATE gibench_harness)
# Needs Mitsuba 3 in .venv-mitsuba (`scripts/setup.sh --mitsuba`, which scripts/test.sh runs).
gibench_add_test(test_mitsuba_peer peer test_mitsuba_peer.cpp)
target_link_libraries(test_mitsuba_peer PRIVATE gibench_harness)
gibench_add_test(test_cell_watchdog unit test_cell_watchdog.cpp)
target_link_libraries(test_cell_watchdog PRIVATE gibench_harness)
gibench_add_test(test_time_budget unit test_time_budget.cpp)
target_link_libraries(test_time_budget PRIVATE gibench_harness)
gibench_add_test(test_progress_meter unit test_progress_meter.cpp)
target_link_libraries(test_progress_meter PRIVATE gibench_harness)
gibench_add_test(test_algorithm_docs unit test_algorithm_docs.cpp)
target_link_libraries(test_algorithm_docs PRIVATE gibench_harness)
gibench_add_test(test_radiosity statistical test_radiosity.cpp)

# Distributed runs (docs/distributed.md): the scripts `gibench slurm` writes and submits, with
# a stand-in sbatch; then a real single-node Slurm on this machine, skipped (exit 77) where
# slurm-wlm and munge are not installed (scripts/setup.sh --slurm).
gibench_add_test(test_slurm unit test_slurm.cpp)
target_link_libraries(test_slurm PRIVATE gibench_harness)
add_test(NAME slurm_scripts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_scripts_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_scripts PROPERTIES TIMEOUT 300 LABELS cli)
add_test(NAME slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS slurm RUN_SERIAL TRUE)
gibench_add_test(test_report unit test_report.cpp)
target_link_libraries(test_report PRIVATE gibench_reports gibench_harness)
gibench_add_test(test_report_tables unit test_report_tables.cpp)
target_link_libraries(test_report_tables PRIVATE gibench_reports)

# The report's page in a real browser (Debian's chromium; skipped, exit 77, without it).
add_test(NAME browser_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/artefacts)
set_tests_properties(browser_report PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS browser)
# `gibench check`: the gates, and the fault-injection proof that they work (tests/faults/).
add_subdirectory(faults)
gibench_add_test(test_check statistical test_check.cpp)
target_link_libraries(test_check PRIVATE gibench_faults gibench_harness)
target_compile_definitions(test_check PRIVATE
  GIBENCH_TEST_STORE="${PROJECT_BINARY_DIR}/test-reference-store")
gibench_add_test(test_check_aggregate unit test_check_aggregate.cpp)
target_link_libraries(test_check_aggregate PRIVATE gibench_harness)
add_test(NAME check_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(check_cli PROPERTIES TIMEOUT 300 LABELS cli)
gibench_add_test(test_torus unit test_torus.cpp)

# gibench stress (docs/stress.md): every case against every algorithm, and every mutation.
add_test(NAME stress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stress_test.sh $<TARGET_FILE:gibench>
         ${CMAKE_CURRENT_SOURCE_DIR}/stress_expected.txt)
set_tests_properties(stress PROPERTIES TIMEOUT 600 LABELS cli)

# `gibench export`: the Mitsuba XML it writes, read back, and its refusals.
add_test(NAME export_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(export_cli PROPERTIES TIMEOUT 300 LABELS cli)

# Bad input for every command: exit 2, a message naming the input, nothing written.
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_bad_input PROPERTIES TIMEOUT 300 LABELS cli)

# Pinned references (docs/references.md): making, finding and refusing pins, the closed form,
# verification with its mutation check, the command line; then the committed pins: their
# hashes (fast) and a short fresh verification of every one (`gibench reference --verify`).
gibench_add_test(test_pinned_reference unit test_pinned_reference.cpp)
target_link_libraries(test_pinned_reference PRIVATE gibench_harness)
gibench_add_test(test_pin_verification statistical test_pin_verification.cpp)
target_link_libraries(test_pin_verification PRIVATE gibench_harness)
gibench_add_test(test_committed_pins unit test_committed_pins.cpp)
target_link_libraries(test_committed_pins PRIVATE gibench_harness)
add_executable(pin_scale pin_scale.cpp)
target_link_libraries(pin_scale PRIVATE gibench_harness gibench_warnings)
add_test(NAME pin_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pin_cli_test.sh
         $<TARGET_FILE:gibench> $<TARGET_FILE:pin_scale> ${PROJECT_SOURCE_DIR})
set_tests_properties(pin_cli PROPERTIES TIMEOUT 300 LABELS cli)
add_test(NAME committed_pins_verify COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/committed_pins_verify.sh
         $<TARGET_FILE:gibench> $<TARGET_FILE:pin_scale> ${PROJECT_SOURCE_DIR})
# Labelled `statistical_power`: it renders many samples through code the other tests already
# cover, so the sanitizer run (scripts/test.sh) leaves it to the Release run.
set_tests_properties(committed_pins_verify PROPERTIES TIMEOUT 300 LABELS "statistical;statistical_power")
