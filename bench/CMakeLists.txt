find_package(benchmark REQUIRED)

# gibench_micro: every Google Benchmark case in one executable; results and how to
# reproduce them: docs/performance.md. bench/fit_growth.py fits growth exponents from its
# JSON output.
add_executable(gibench_micro
  bench_main.cpp
  bench_scenes.cpp
  bench_rays.cpp
  bench_bvh.cpp
  bench_whitted.cpp
  bench_photon.cpp
  bench_radiosity.cpp
  bench_metrics.cpp
  bench_scaling.cpp
  bench_memory.cpp
)
target_include_directories(gibench_micro PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(gibench_micro PRIVATE gibench_algorithms gibench_common gibench_warnings
                      benchmark::benchmark)
target_compile_definitions(gibench_micro PRIVATE GIBENCH_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
