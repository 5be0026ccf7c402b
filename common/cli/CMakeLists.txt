# Process-level helpers shared by the executables: logging facade, wall clock, exit codes and the
# error-to-exit-code ladder of every main().
add_library(swarm_cli src/runtime.cpp)
target_include_directories(swarm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_cli PUBLIC spdlog::spdlog CLI11::CLI11 PRIVATE swarm_common)
target_compile_definitions(swarm_cli PRIVATE SWARM_VERSION="${PROJECT_VERSION}")
