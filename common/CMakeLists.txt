# gibench_common: math and sampling, the scene model and loader, the Embree view, film and
# image I/O, settings, and the Algorithm interface. Everything else depends on it.
add_library(gibench_common STATIC
  accel.cpp
  bsdf.cpp
  ggx.cpp
  microfacet_bsdf.cpp
  camera.cpp
  content_hash.cpp
  direct_light.cpp
  features.cpp
  film.cpp
  film_z_test.cpp
  image_io.cpp
  json_reader.cpp
  light_emission.cpp
  lights.cpp
  metrics.cpp
  mitsuba_builtin_meshes.cpp
  mitsuba_xml_document.cpp
  mitsuba_xml_export.cpp
  mitsuba_xml_loader.cpp
  mitsuba_xml_object.cpp
  mitsuba_xml_transform.cpp
  mitsuba_xml_values.cpp
  nearest_name.cpp
  obj_mesh.cpp
  primary_samples.cpp
  standard_normal.cpp
  output_folder.cpp
  ply_mesh.cpp
  sampling.cpp
  scene.cpp
  refractive_index_table.cpp
  render_frame.cpp
  scene_extent.cpp
  scene_loader.cpp
  settings.cpp
  sphere_geometry.cpp
  splat_pass.cpp
  torus_geometry.cpp
  statistics.cpp
  text_position.cpp
  tile_renderer.cpp
  vertex_normals.cpp
)
target_include_directories(gibench_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
add_dependencies(gibench_common gibench_version_header)
target_link_libraries(gibench_common
  PUBLIC embree TBB::tbb nlohmann_json::nlohmann_json glm::glm fmt::fmt PkgConfig::XXHASH
  PRIVATE gibench_warnings PkgConfig::OIIO tinyobjloader::tinyobjloader pugixml::pugixml)
