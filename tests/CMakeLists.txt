find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file, each registered with ctest test by test.
function(gibench_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE gibench_algorithms gibench_common gibench_warnings
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GIBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GIBENCH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

gibench_add_test(test_sampling test_sampling.cpp)
gibench_add_test(test_statistics test_statistics.cpp)
gibench_add_test(test_scene_loader test_scene_loader.cpp)
gibench_add_test(test_camera test_camera.cpp)
gibench_add_test(test_intersection test_intersection.cpp)
gibench_add_test(test_bsdf test_bsdf.cpp)
gibench_add_test(test_film test_film.cpp)
gibench_add_test(test_path_tracer test_path_tracer.cpp)
gibench_add_test(test_light_sampling test_light_sampling.cpp)
gibench_add_test(test_whitted test_whitted.cpp)

# The command line, end to end.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:gibench>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES TIMEOUT 300)
gibench_add_test(test_robustness test_robustness.cpp)
gibench_add_test(test_metrics test_metrics.cpp)
gibench_add_test(test_reference_store test_reference_store.cpp)
target_link_libraries(test_reference_store PRIVATE gibench_harness)
gibench_add_test(test_photon test_photon.cpp)
gibench_add_test(test_matrix test_matrix.cpp)
target_link_libraries(test_matrix PRIVATE gibench_harness)
gibench_add_test(test_radiosity test_radiosity.cpp)
gibench_add_test(test_torus test_torus.cpp)

# gibench stress (docs/stress.md): every case against every algorithm, and every mutation.
add_test(NAME stress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stress_test.sh $<TARGET_FILE:gibench>
         ${CMAKE_CURRENT_SOURCE_DIR}/stress_expected.txt)
set_tests_properties(stress PROPERTIES TIMEOUT 600)

# Bad input for every command: exit 2, a message naming the input, nothing written.
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input_test.sh
         $<TARGET_FILE:gibench> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_bad_input PROPERTIES TIMEOUT 300)
