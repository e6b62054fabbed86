# gibench_algorithms: every light-transport algorithm plus the registry table that names them.
add_library(gibench_algorithms STATIC
  registry.cpp
  bdpt/bidirectional_path_tracer.cpp
  bdpt/connection.cpp
  bdpt/mis_weight.cpp
  bdpt/subpath_sampler.cpp
  mlt/metropolis_light_transport.cpp
  mlt/path_depth_distribution.cpp
  path/diffuse_vertices_lanes.cpp
  path/path_tracer.cpp
  radiosity/coincident_surfaces.cpp
  radiosity/form_factors.cpp
  radiosity/hierarchical_solver.cpp
  radiosity/patch_hierarchy.cpp
  radiosity/patch_locator.cpp
  radiosity/progressive_solver.cpp
  radiosity/radiosity.cpp
  photon/photon_emission.cpp
  photon/photon_map.cpp
  photon/photon_memory.cpp
  photon/photon_mapper.cpp
  photon/photon_tracer.cpp
  photon/sppm.cpp
  photon/visible_point.cpp
  whitted/direct_lighting.cpp
  whitted/emitter_integration.cpp
  whitted/specular_branches.cpp
  whitted/whitted_ray_tracer.cpp
)
# The lane kernel's double lanes (simd.h's Double, for the ray-sphere quadratic) are 32- and
# 64-byte vectors passed by value between inline functions, which GCC notes (-Wpsabi) would
# change the ABI between builds with and without AVX; no such call leaves this translation
# unit.
set_source_files_properties(path/diffuse_vertices_lanes.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
target_link_libraries(gibench_algorithms PUBLIC gibench_common PRIVATE gibench_warnings)
# Photon maps: nanoflann's header-only kd-tree (Debian libnanoflann-dev).
find_package(nanoflann REQUIRED)
target_link_libraries(gibench_algorithms PRIVATE nanoflann::nanoflann)
