find_package(benchmark REQUIRED)

# Google Benchmark cases; results and how to reproduce them: docs/performance.md.
add_executable(gibench_bench bench_rays.cpp bench_whitted.cpp bench_photon.cpp bench_radiosity.cpp)
target_link_libraries(gibench_bench PRIVATE gibench_algorithms gibench_common gibench_warnings
                      benchmark::benchmark)
target_compile_definitions(gibench_bench PRIVATE GIBENCH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
