# Test-only faulty algorithms for the tests of `gibench check` (fault_algorithms.h). Nothing
# here is linked into gibench itself.
#
# The Russian-roulette fault is a copy of the production path tracer made at configure time:
# the class is renamed and the one line that weights roulette survivors is changed, so the
# copy follows every other change to the production file. Configuration stops if that line
# is no longer there (the fault would silently stop being injected).
set(path_dir ${PROJECT_SOURCE_DIR}/algorithms/path)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${path_dir}/path_tracer.h ${path_dir}/path_tracer.cpp)
file(READ ${path_dir}/path_tracer.h header)
file(READ ${path_dir}/path_tracer.cpp source)
set(roulette_line "throughput /= q;")
string(FIND "${source}" "${roulette_line}" position)
if(position EQUAL -1)
  message(FATAL_ERROR "tests/faults: '${roulette_line}' not found in ${path_dir}/path_tracer.cpp; "
                      "update the Russian-roulette fault")
endif()
string(REPLACE "${roulette_line}" "throughput *= faults::roulette_weight_factor / q;" source
       "${source}")
string(REPLACE "#include \"algorithms/path/path_tracer.h\""
               "#include \"tests/faults/roulette_fault_path_tracer.h\"\n\nnamespace gibench::faults {\nextern float roulette_weight_factor;\n}"
               source "${source}")
string(REPLACE "PathTracer" "RouletteFaultPathTracer" source "${source}")
string(REPLACE "PathTracer" "RouletteFaultPathTracer" header "${header}")
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated/tests/faults)
file(CONFIGURE OUTPUT ${generated}/roulette_fault_path_tracer.h CONTENT "${header}" @ONLY)
file(CONFIGURE OUTPUT ${generated}/roulette_fault_path_tracer.cpp CONTENT "${source}" @ONLY)

add_library(gibench_faults STATIC fault_algorithms.cpp ${generated}/roulette_fault_path_tracer.cpp)
target_include_directories(gibench_faults PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(gibench_faults PUBLIC gibench_harness PRIVATE gibench_warnings)
