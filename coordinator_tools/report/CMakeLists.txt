# swarm_report: the HTML report and the MCAP (Foxglove) export of a recording.
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(embed ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake)
set(assets_header ${generated}/report_assets.h)
set(asset_pairs "kReportCss=${web}/report.css|kReportBody=${web}/body.html|kReportJs=${web}/report.js")
add_custom_command(
  OUTPUT ${assets_header}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${assets_header}" "-DIN=${asset_pairs}" -P ${embed}
  DEPENDS ${web}/report.css ${web}/body.html ${web}/report.js ${embed}
  COMMENT "Embedding the report page's script and style"
  VERBATIM)

# The official Foxglove JSON Schemas the MCAP export embeds, taken at build time from the npm
# package @foxglove/schemas (version pinned in tests/report/package.json, installed by
# scripts/setup.sh); never transcribed or committed. The build fails, naming the fix, when the
# package is missing or not the pinned version.
find_program(SWARM_NODE node)
if(NOT SWARM_NODE)
  message(FATAL_ERROR "swarm_report needs Node.js (node) to take the official Foxglove schemas "
                      "from the npm package @foxglove/schemas: run scripts/setup.sh")
endif()
set(SWARM_FOXGLOVE_SCHEMAS_DIR ${PROJECT_SOURCE_DIR}/tests/report/node_modules/@foxglove/schemas
    CACHE PATH "The installed npm package @foxglove/schemas")
set(schema_pin ${PROJECT_SOURCE_DIR}/tests/report/package.json)
set(schema_names SceneUpdate PoseInFrame PointCloud FrameTransform Log)
set(schema_dir ${generated}/foxglove_schemas)
set(schemas_header ${generated}/foxglove_schemas.h)
set(schema_pairs "kVersion=${schema_dir}/version.txt")
foreach(name IN LISTS schema_names)
  string(APPEND schema_pairs "|k${name}=${schema_dir}/${name}.json")
endforeach()
set(schema_exporter ${CMAKE_CURRENT_SOURCE_DIR}/export_foxglove_schemas.cjs)
add_custom_command(
  OUTPUT ${schemas_header}
  COMMAND ${SWARM_NODE} ${schema_exporter} ${SWARM_FOXGLOVE_SCHEMAS_DIR} ${schema_pin} ${schema_dir}
          ${schema_names}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${schemas_header}" "-DIN=${schema_pairs}"
          -DNAMESPACE=swarm::report::foxglove_schemas "-DFROM=the npm package @foxglove/schemas"
          -P ${embed}
  DEPENDS ${schema_exporter} ${schema_pin} ${PROJECT_SOURCE_DIR}/tests/report/package-lock.json
          ${embed}
  COMMENT "Embedding the official Foxglove JSON Schemas from @foxglove/schemas"
  VERBATIM)

# The git version the MCAP metadata names, refreshed at every build.
set(version_header ${generated}/git_version.h)
add_custom_target(swarm_report_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${version_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_version.cmake
  BYPRODUCTS ${version_header}
  COMMENT "Reading the git version for swarm_report"
  VERBATIM)

add_library(swarm_report_core src/recording.cpp src/report_data.cpp src/html_page.cpp
                              src/mcap_writer.cpp src/foxglove_export.cpp ${assets_header}
                              ${schemas_header})
target_include_directories(swarm_report_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${generated})
target_link_libraries(swarm_report_core PUBLIC swarm_common swarm_run_report nlohmann_json::nlohmann_json)

add_executable(swarm_report src/main.cpp)
add_dependencies(swarm_report swarm_report_git_version)
target_include_directories(swarm_report PRIVATE ${generated})
target_link_libraries(swarm_report PRIVATE swarm_report_core swarm_cli CLI11::CLI11)
