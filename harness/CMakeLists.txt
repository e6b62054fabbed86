# The gibench command-line tool.
add_library(gibench_harness STATIC
  algorithm_docs.cpp
  budget.cpp
  cell_watchdog.cpp
  check_baselines.cpp
  check_command.cpp
  check_runner.cpp
  check_suite.cpp
  child_process.cpp
  cli_spelling.cpp
  closed_form_reference.cpp
  export_command.cpp
  gate_aggregate.cpp
  gate_baseline_comparison.cpp
  gate_consistency.cpp
  gate_convergence.cpp
  gate_sensitivity.cpp
  interrupt.cpp
  listing_commands.cpp
  matrix_bias_variance.cpp
  matrix_command.cpp
  matrix_config.cpp
  matrix_derived.cpp
  matrix_ranking.cpp
  matrix_runner.cpp
  mitsuba_peer.cpp
  pin_commands.cpp
  pin_maker.cpp
  pin_verification.cpp
  pinned_reference.cpp
  peer_cell.cpp
  peer_renderer.cpp
  progress_meter.cpp
  reference_command.cpp
  reference_config.cpp
  reference_exr.cpp
  reference_store.cpp
  render_command.cpp
  render_job.cpp
  render_session.cpp
  report_command.cpp
  shipped_data.cpp
  slurm_command.cpp
  slurm_manifest.cpp
  slurm_script.cpp
  slurm_submit.cpp
  stress_command.cpp
  stress_geometry_cases.cpp
  stress_measure.cpp
  stress_registry.cpp
  stress_runner.cpp
  stress_scale_cases.cpp
  stress_transport_cases.cpp
  time_budget.cpp
  version_info.cpp
)
target_link_libraries(gibench_harness PUBLIC gibench_algorithms gibench_common gibench_reports
                      PRIVATE gibench_warnings)

add_executable(gibench main.cpp)
target_link_libraries(gibench PRIVATE gibench_harness gibench_warnings)
# The source tree, where an uninstalled binary finds its shipped scenes (shipped_data.h).
set_source_files_properties(shipped_data.cpp PROPERTIES COMPILE_DEFINITIONS
                            GIBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The binary lands at the top of the build tree: build/gibench.
set_target_properties(gibench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
