# gibench_reports: the HTML report. It reads only results files (results.json, cell records,
# images, the references they name) and links gibench_common for JSON and image reading —
# never an algorithm (docs/design.md, "Layers and data flow").
# The page's script is these files concatenated in this order (report_html.cpp).
set(report_asset_names dom_helpers_js hdr_image_js error_maps_js image_viewer_js viewer_crops_js
                       plots_js self_test_js report_main_js report_css)
set(report_asset_files "")
foreach(name ${report_asset_names})
  string(REGEX REPLACE "_(js|css)$" ".\\1" file ${name})
  list(APPEND report_asset_files ${CMAKE_CURRENT_SOURCE_DIR}/assets/${file})
endforeach()
set(report_assets_header ${PROJECT_BINARY_DIR}/generated/reports/report_assets.h)
add_custom_command(
  OUTPUT ${report_assets_header}
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${report_asset_files}" "-DNAMES=${report_asset_names}"
          -DOUTPUT=${report_assets_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text_assets.cmake
  DEPENDS ${report_asset_files} ${PROJECT_SOURCE_DIR}/cmake/embed_text_assets.cmake
  COMMENT "Embedding the report's JavaScript and CSS"
  VERBATIM)

add_library(gibench_reports STATIC
  base64.cpp
  convergence.cpp
  half_float.cpp
  html_escape.cpp
  report_data.cpp
  report_html.cpp
  report_rankings.cpp
  report_robustness.cpp
  report_summary.cpp
  report_tables.cpp
  report_writer.cpp
  table_cells.cpp
  ${report_assets_header}
)
target_link_libraries(gibench_reports PUBLIC gibench_common PRIVATE ZLIB::ZLIB gibench_warnings)
add_dependencies(gibench_reports gibench_version_header)
# The report links docs/stress.md of this source tree when it is there (report_writer.cpp).
target_compile_definitions(gibench_reports PRIVATE
                           GIBENCH_REPORT_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
