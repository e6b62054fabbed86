# The gibench command-line tool.
add_library(gibench_harness STATIC
  algorithm_docs.cpp
  budget.cpp
  render_session.cpp
  time_budget.cpp
  render_job.cpp
  version_info.cpp
  cli_spelling.cpp
  render_command.cpp
  listing_commands.cpp
  matrix_command.cpp
  matrix_config.cpp
  matrix_bias_variance.cpp
  matrix_derived.cpp
  matrix_ranking.cpp
  matrix_runner.cpp
  cell_watchdog.cpp
  child_process.cpp
  reference_command.cpp
  reference_exr.cpp
  reference_store.cpp
  pinned_reference.cpp
  pin_maker.cpp
  pin_verification.cpp
  pin_commands.cpp
  closed_form_reference.cpp
  reference_config.cpp
  slurm_command.cpp
  slurm_manifest.cpp
  slurm_script.cpp
  slurm_submit.cpp
  report_command.cpp
  check_suite.cpp
  check_baselines.cpp
  check_runner.cpp
  check_command.cpp
  gate_aggregate.cpp
  gate_consistency.cpp
  gate_convergence.cpp
  gate_baseline_comparison.cpp
  gate_sensitivity.cpp
  stress_command.cpp
  stress_geometry_cases.cpp
  stress_measure.cpp
  stress_registry.cpp
  stress_runner.cpp
  stress_scale_cases.cpp
  stress_transport_cases.cpp
)
target_link_libraries(gibench_harness PUBLIC gibench_algorithms gibench_common gibench_reports
                      PRIVATE gibench_warnings)

add_executable(gibench main.cpp)
target_link_libraries(gibench PRIVATE gibench_harness gibench_warnings)
target_compile_definitions(gibench PRIVATE GIBENCH_DEFAULT_SCENES_DIR="scenes"
                           GIBENCH_SOURCE_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
                           GIBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The binary lands at the top of the build tree: build/gibench.
set_target_properties(gibench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
