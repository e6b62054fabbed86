# Test-only faulty algorithms for the tests of `gibench check` (fault_algorithms.h). Nothing
# here is linked into gibench itself.
#
# The Russian-roulette fault is a copy of the production path tracer made at configure time:
# the class is renamed and the line that weights roulette survivors is changed, in the scalar
# steps (path_tracer.cpp) and in the four-lane kernel (diffuse_vertices_x4.cpp), so the copy
# follows every other change to the production files. Configuration stops if either line is
# no longer there (the fault would silently stop being injected).
set(path_dir ${PROJECT_SOURCE_DIR}/algorithms/path)
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated/tests/faults)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${path_dir}/path_tracer.h ${path_dir}/path_tracer.cpp
             ${path_dir}/diffuse_vertices_x4.cpp)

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
copy_with_roulette_fault(diffuse_vertices_x4.cpp "weighted / q"
                         "weighted * (faults::roulette_weight_factor / q)")
file(READ ${path_dir}/path_tracer.h header)
string(REPLACE "PathTracer" "RouletteFaultPathTracer" header "${header}")
file(CONFIGURE OUTPUT ${generated}/roulette_fault_path_tracer.h CONTENT "${header}" @ONLY)

add_library(gibench_faults STATIC fault_algorithms.cpp ${generated}/roulette_fault_path_tracer.cpp
                                  ${generated}/roulette_fault_diffuse_vertices_x4.cpp)
target_include_directories(gibench_faults PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(gibench_faults PUBLIC gibench_harness PRIVATE gibench_warnings)
