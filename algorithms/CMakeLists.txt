# gibench_algorithms: every light-transport algorithm plus the registry table that names them.
add_library(gibench_algorithms STATIC
  registry.cpp
  path/path_tracer.cpp
)
target_link_libraries(gibench_algorithms PUBLIC gibench_common PRIVATE gibench_warnings)
