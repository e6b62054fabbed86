# Test-only faulty algorithms for the tests of `gibench check` (fault_algorithms.h). Nothing
# here is linked into gibench itself.
#
# The Russian-roulette fault is a copy of the production path tracer made at configure time:
# the class is renamed and the line that weights roulette survivors is changed, in the scalar
# steps (path_tracer.cpp) and in the lane kernel (diffuse_vertices_lanes.cpp), so the copy
# follows every other change to the production files. Configuration stops if either line is
# no longer there (the fault would silently stop being injected).
set(path_dir ${PROJECT_SOURCE_DIR}/algorithms/path)
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated/tests/faults)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${path_dir}/path_tracer.h ${path_dir}/path_tracer.cpp
             ${path_dir}/diffuse_vertices_lanes.cpp)

# Writes ${generated}/roulette_fault_<name> from algorithms/path/<name> with `line` replaced.
function(copy_with_roulette_fault name line replacement)
  file(READ ${path_dir}/${name} source)
  string(FIND "${source}" "${line}" position)
  if(position EQUAL -1)
    message(FATAL_ERROR "tests/faults: '${line}' not found in ${path_dir}/${name}; "
                        "update the Russian-roulette fault")
  endif()
  string(REPLACE "${line}" "${replacement}" source "${source}")
  string(REPLACE "#include \"algorithms/path/path_tracer.h\""
                 "#include \"tests/faults/roulette_fault_path_tracer.h\"\n\nnamespace gibench::faults {\nextern float roulette_weight_factor;\n}"
                 source "${source}")
  string(REPLACE "PathTracer" "RouletteFaultPathTracer" source "${source}")
  file(CONFIGURE OUTPUT ${generated}/roulette_fault_${name} CONTENT "${source}" @ONLY)
endfunction()
copy_with_roulette_fault(path_tracer.cpp "throughput /= q;"
                         "throughput *= faults::roulette_weight_factor / q;")
copy_with_roulette_fault(diffuse_vertices_lanes.cpp "weighted / q"
                         "weighted * (faults::roulette_weight_factor / q)")
file(READ ${path_dir}/path_tracer.h header)
string(REPLACE "PathTracer" "RouletteFaultPathTracer" header "${header}")
file(CONFIGURE OUTPUT ${generated}/roulette_fault_path_tracer.h CONTENT "${header}" @ONLY)

add_library(gibench_faults STATIC fault_algorithms.cpp ${generated}/roulette_fault_path_tracer.cpp
                                  ${generated}/roulette_fault_diffuse_vertices_lanes.cpp)
target_include_directories(gibench_faults PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
# As for the production kernel (algorithms/CMakeLists.txt): its inline double lanes.
set_source_files_properties(${generated}/roulette_fault_diffuse_vertices_lanes.cpp
                            PROPERTIES COMPILE_OPTIONS -Wno-psabi)
target_link_libraries(gibench_faults PUBLIC gibench_harness PRIVATE gibench_warnings)

# ---------------------------------------------------------------- faults in the real binary
#
# gibench_fault_<name> is the gibench command line (harness/main.cpp) built with one production
# source file replaced by a copy in which one exact line differs (docs/check.md, "Faults in
# the real binary"). The copy is compiled into the executable, which is linked against the
# normal static libraries: it defines every symbol of the library member it copies, so the
# linker never pulls that member from the archive (and if anything did, the link would fail
# with duplicate symbols rather than silently keep the original). The test faults_link_maps
# reads each executable's link map to show the member was left out. Configuration stops when
# a faulted line is no longer in its file exactly `COUNT` times (default once), so a fault
# cannot silently disappear when the production code changes.
#
# Not in the sanitizer build: these tests run real check cases, several times slower under
# ASan, and the faulty copies are production code with one line changed, which the
# sanitizers already see in the ordinary tests (scripts/test.sh also excludes the label).
if(GIBENCH_SANITIZE)
  return()
endif()
find_package(nanoflann REQUIRED)
add_library(gibench_fault_main OBJECT ${PROJECT_SOURCE_DIR}/harness/main.cpp)
target_link_libraries(gibench_fault_main PRIVATE gibench_harness gibench_warnings)
target_compile_definitions(gibench_fault_main PRIVATE GIBENCH_DEFAULT_SCENES_DIR="scenes"
                           GIBENCH_SOURCE_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
set(fault_binaries ${PROJECT_BINARY_DIR}/faults)
set(fault_link_checks)

# gibench_add_fault(NAME n SOURCE file LINE text REPLACEMENT text [COUNT n] [EXPECT case:gate...])
#   SOURCE: the production file, relative to the repository. EXPECT: the gates of the default
#   suite the fault must fail; the ctest test fault_<NAME> runs only their cases. Without
#   EXPECT only the binary is built, for a test of its own.
function(gibench_add_fault)
  cmake_parse_arguments(PARSE_ARGV 0 fault "" "NAME;SOURCE;LINE;REPLACEMENT;COUNT" "EXPECT")
  if(NOT fault_COUNT)
    set(fault_COUNT 1)
  endif()
  set(original ${PROJECT_SOURCE_DIR}/${fault_SOURCE})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${original})
  file(READ ${original} text)
  string(LENGTH "${text}" length_before)
  string(LENGTH "${fault_LINE}" line_length)
  string(REPLACE "${fault_LINE}" "" without "${text}")
  string(LENGTH "${without}" length_without)
  math(EXPR found "(${length_before} - ${length_without}) / ${line_length}")
  if(NOT found EQUAL fault_COUNT)
    message(FATAL_ERROR "tests/faults: fault '${fault_NAME}': '${fault_LINE}' is in "
                        "${fault_SOURCE} ${found} times, expected ${fault_COUNT}; update the fault")
  endif()
  string(REPLACE "${fault_LINE}" "${fault_REPLACEMENT}" text "${text}")
  set(copy ${generated}/fault_${fault_NAME}/${fault_SOURCE})
  # Rewritten only when it changes, so a reconfigure does not rebuild every fault.
  set(previous "")
  if(EXISTS ${copy})
    file(READ ${copy} previous)
  endif()
  if(NOT previous STREQUAL text)
    file(WRITE ${copy} "${text}")
  endif()

  set(target gibench_fault_${fault_NAME})
  add_executable(${target} ${copy} $<TARGET_OBJECTS:gibench_fault_main>)
  target_link_libraries(${target} PRIVATE gibench_harness gibench_warnings nanoflann::nanoflann)
  set(map ${CMAKE_CURRENT_BINARY_DIR}/${target}.map)
  target_link_options(${target} PRIVATE -Wl,-Map=${map})
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${fault_binaries})
  get_filename_component(member ${fault_SOURCE} NAME)
  set(fault_link_checks ${fault_link_checks} ${map}=${member}.o PARENT_SCOPE)

  # A fault without EXPECT is not about the gates: its own test uses the binary.
  if(fault_EXPECT)
    add_test(NAME fault_${fault_NAME}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_check_test.sh
                     $<TARGET_FILE:${target}> ${fault_EXPECT})
    set_tests_properties(fault_${fault_NAME} PROPERTIES TIMEOUT 600 LABELS faults)
  endif()
endfunction()

# The shared core (common/): what every algorithm and the reference algorithm read.
gibench_add_fault(NAME emitter_radiance SOURCE common/accel.cpp COUNT 2
  LINE "      e.radiance = shape.emission;"
  REPLACEMENT "      e.radiance = 0.97f * shape.emission;"
  EXPECT path-furnace:image_mean path-cornell-box:image_mean
         whitted-cornell-box:bias)
gibench_add_fault(NAME camera_fov SOURCE common/camera.cpp
  LINE "  corner_offset_ = desc.image_distance * w_ + desc.left * u_ + desc.top * v_;"
  REPLACEMENT "  corner_offset_ = 1.03f * desc.image_distance * w_ + desc.left * u_ + desc.top * v_;"
  EXPECT path-cornell-box:consistency path-cornell-box:image_mean)
gibench_add_fault(NAME bsdf_evaluate SOURCE common/bsdf.cpp
  LINE "  return hit.material->albedo * kInvPi;"
  REPLACEMENT "  return 0.97f * hit.material->albedo * kInvPi;"
  EXPECT path-furnace:image_mean photon-furnace-rho09:image_mean)
gibench_add_fault(NAME bsdf_sample_weight SOURCE common/bsdf.cpp
  LINE "      out.specular = false;"
  REPLACEMENT "      out.specular = false;\n      out.weight *= 0.97f;"
  EXPECT path-furnace:image_mean path-furnace-rho09:image_mean)
gibench_add_fault(NAME light_selection_pdf SOURCE common/lights.cpp
  LINE "    probability_.push_back(static_cast<float>(p / total));"
  REPLACEMENT "    probability_.push_back(1.03f * static_cast<float>(p / total));"
  EXPECT path-furnace:image_mean path-cornell-box:block_means)
gibench_add_fault(NAME light_area_pdf SOURCE common/lights.cpp
  LINE "  out.pdf = direction.pdf;"
  REPLACEMENT "  out.pdf = 1.03f * direction.pdf;"
  EXPECT sppm-cornell-box:block_means)
gibench_add_fault(NAME film_sample_weight SOURCE common/film.cpp
  LINE "    p.sum[c] += v;"
  REPLACEMENT "    p.sum[c] += 0.97 * v;"
  EXPECT path-furnace:image_mean radiosity-furnace:image_mean)

# Every algorithm: the reference algorithm (path) and each one it is compared with.
gibench_add_fault(NAME path_mis_weight SOURCE algorithms/path/path_tracer.cpp
  LINE "        weight = sampling::power_heuristic(path.previous_bsdf_pdf, light_pdf);"
  REPLACEMENT "        weight = 0.97f * sampling::power_heuristic(path.previous_bsdf_pdf, light_pdf);"
  EXPECT path-furnace:image_mean)
gibench_add_fault(NAME whitted_area_light SOURCE algorithms/whitted/direct_lighting.cpp
  LINE "    sum += emitter.radiance * (cos_surface_over_distance * cos_light_over_distance);"
  REPLACEMENT "    sum += 0.97f * emitter.radiance * (cos_surface_over_distance * cos_light_over_distance);"
  EXPECT whitted-cornell-box:bias)
gibench_add_fault(NAME photon_density SOURCE algorithms/photon/photon_map.cpp
  LINE "  return sum / (normalisation * kPi * radius * radius);"
  REPLACEMENT "  return 0.97f * sum / (normalisation * kPi * radius * radius);"
  EXPECT photon-furnace-rho09:image_mean photon-furnace-rho09:bias)
gibench_add_fault(NAME sppm_density SOURCE algorithms/photon/sppm.cpp
  LINE "      const dvec3 estimate = state.direct / n + state.flux / (n * area);"
  REPLACEMENT "      const dvec3 estimate = state.direct / n + 0.97 * state.flux / (n * area);"
  EXPECT sppm-furnace-rho09:image_mean)
gibench_add_fault(NAME bdpt_mis_weight SOURCE algorithms/bdpt/mis_weight.cpp
  LINE "  return 1.0f / (1.0f + camera_sum + light_sum);"
  REPLACEMENT "  return 1.0f / (1.0f + 0.9f * (camera_sum + light_sum));"
  EXPECT bdpt-cornell-box:image_mean bdpt-caustic-point:image_mean)
# The camera's reverse density 3% high, seen only by the light-tracing strategies' weights.
gibench_add_fault(NAME bdpt_camera_reverse_density SOURCE algorithms/bdpt/mis_weight.cpp
  LINE "      y_reverse = across(edge.camera_pdf, edge, *y);"
  REPLACEMENT "      y_reverse = across(1.03f * edge.camera_pdf, edge, *y);"
  EXPECT bdpt-cornell-box:image_mean)
gibench_add_fault(NAME mlt_normalisation SOURCE algorithms/mlt/metropolis_light_transport.cpp
  LINE "  return y_count ? y_sum / static_cast<double>(y_count) : 0.0;"
  REPLACEMENT "  return y_count ? 0.97 * y_sum / static_cast<double>(y_count) : 0.0;"
  EXPECT mlt-cornell-box:image_mean)
gibench_add_fault(NAME radiosity_progressive_reflectance
  SOURCE algorithms/radiosity/progressive_solver.cpp
  LINE "      const Color gain = hierarchy_.patch_albedo(j) * (share / hierarchy_.patch_area(j));"
  REPLACEMENT "      const Color gain = 0.97f * hierarchy_.patch_albedo(j) * (share / hierarchy_.patch_area(j));"
  EXPECT radiosity-furnace:image_mean radiosity-furnace:block_means)
gibench_add_fault(NAME radiosity_hierarchical_form_factor
  SOURCE algorithms/radiosity/form_factors.cpp
  LINE "  out.with_visibility = static_cast<float>(visible / samples);"
  REPLACEMENT "  out.with_visibility = static_cast<float>(0.97 * visible / samples);"
  EXPECT radiosity-hierarchical-furnace:image_mean
         radiosity-hierarchical-furnace:block_means)

# A render that never returns, for the test of the matrix watchdog (docs/results-schema.md,
# "The watchdog"): Whitted's advance spins forever, as a hung Embree query would, and every
# other algorithm is the production one, so a matrix of path and whitted cells has one cell
# that hangs and one that completes. This is the only way to hang a cell: nothing in gibench
# itself can be told to.
gibench_add_fault(NAME whitted_hangs SOURCE algorithms/whitted/whitted_ray_tracer.cpp
  LINE "void WhittedRayTracer::advance(Film& film, int passes) {"
  REPLACEMENT "void WhittedRayTracer::advance(Film& film, int passes) {\n  for (volatile bool hang = true; hang;) {\n  }")
add_test(NAME matrix_watchdog
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/matrix_watchdog_test.sh $<TARGET_FILE:gibench>
                 $<TARGET_FILE:gibench_fault_whitted_hangs> ${PROJECT_SOURCE_DIR})
set_tests_properties(matrix_watchdog PROPERTIES TIMEOUT 120 LABELS watchdog)

add_test(NAME faults_link_maps
         COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_link_maps.cmake
                 ${fault_link_checks})
set_tests_properties(faults_link_maps PROPERTIES LABELS faults)
