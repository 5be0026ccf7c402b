# Issue 15: a second vendor's reader (Eclipse Cyclone DDS 0.10, Debian's cyclonedds-dev and
# cyclonedds-tools for idlc) decodes the swarm's wire during a real corridor5 run. Default suite,
# about 20 s; domain 94. Without Cyclone DDS (scripts/setup.sh installs it) the test is absent
# and configuring says so.
find_package(CycloneDDS CONFIG QUIET)
if(NOT CycloneDDS_FOUND)
  message(WARNING "Cyclone DDS not found: the second-vendor interop test is not built "
                  "(scripts/setup.sh installs cyclonedds-dev and cyclonedds-tools)")
  return()
endif()
enable_language(C)
idlc_generate(TARGET swarm_idl_cyclone FILES ${PROJECT_SOURCE_DIR}/idl/swarm.idl
              DEFAULT_EXTENSIBILITY final)
add_executable(cyclone_reader cyclone_reader.c)
target_link_libraries(cyclone_reader PRIVATE swarm_idl_cyclone CycloneDDS::ddsc)

add_executable(test_cyclone_interop test_cyclone_interop.cpp)
target_include_directories(test_cyclone_interop PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
target_link_libraries(test_cyclone_interop PRIVATE swarm_process swarm_run_report nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(test_cyclone_interop PRIVATE
                           SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_cyclone_interop cyclone_reader swarm_launch swarm_agent swarm_monitor)
gtest_discover_tests(test_cyclone_interop PROPERTIES TIMEOUT 300 DISCOVERY_TIMEOUT 60)
