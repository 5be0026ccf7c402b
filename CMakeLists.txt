cmake_minimum_required(VERSION 3.22)
project(uav_swarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)
set(SWARM_SANITIZE "" CACHE STRING "Sanitizers for our targets: \"\", \"address,undefined\" or \"thread\"")
include(cmake/Sanitizers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(octomap REQUIRED)

# OMPL 1.5 ships no imported target: wrap its variables once.
add_library(ompl_iface INTERFACE)
target_include_directories(ompl_iface SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ompl_iface INTERFACE ${OMPL_LIBRARIES})
# OctoMap 1.9 (map files, issue 16) likewise sets only variables.
add_library(octomap_iface INTERFACE)
target_include_directories(octomap_iface SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(octomap_iface INTERFACE ${OCTOMAP_LIBRARIES})

set(SWARM_VERSION ${PROJECT_VERSION})
enable_testing()

# Fails the build when a middleware-free target (its sources and the headers under
# header_dir) includes Fast DDS or the DDS adapter.
function(swarm_forbid_dds target header_dir)
  get_target_property(sources ${target} SOURCES)
  get_target_property(source_dir ${target} SOURCE_DIR)
  string(REPLACE ";" "," sources "${sources}")
  add_custom_target(${target}_no_dds
    COMMAND ${CMAKE_COMMAND} "-DFILES=${sources}" -DBASE=${source_dir} -DDIR=${header_dir}
            -P ${PROJECT_SOURCE_DIR}/cmake/forbid_dds.cmake
    VERBATIM
    COMMENT "checking ${target} has no DDS include")
  add_dependencies(${target} ${target}_no_dds)
endfunction()

add_subdirectory(common)
add_subdirectory(idl)
add_subdirectory(agent)
add_subdirectory(coordinator_tools)
add_subdirectory(bench)
add_subdirectory(tests)
