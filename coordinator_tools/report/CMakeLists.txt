# swarm_report: the HTML report and the MCAP (Foxglove) export of a recording.
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(assets_header ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.h)
set(asset_pairs "kReportCss=${web}/report.css|kReportBody=${web}/body.html|kReportJs=${web}/report.js")
add_custom_command(
  OUTPUT ${assets_header}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${assets_header}" "-DIN=${asset_pairs}" -P
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${web}/report.css ${web}/body.html ${web}/report.js ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report page's script and style"
  VERBATIM)

add_library(swarm_report_core src/recording.cpp src/report_data.cpp src/html_page.cpp
                              src/mcap_writer.cpp src/foxglove_export.cpp ${assets_header})
target_include_directories(swarm_report_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(swarm_report_core PUBLIC swarm_common swarm_run_report nlohmann_json::nlohmann_json)

add_executable(swarm_report src/main.cpp)
target_link_libraries(swarm_report PRIVATE swarm_report_core swarm_cli CLI11::CLI11)
