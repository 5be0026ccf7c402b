# Sanitizer builds (issue 6), label "sanitize": each test configures and builds this source tree
# again under ${CMAKE_BINARY_DIR}/sanitize-* with SWARM_SANITIZE (cmake/Sanitizers.cmake), runs a
# chosen set of its tests and fails on a failed test or on any sanitizer report (see
# run_sanitized.sh and docs/sanitizers.md). RUN_SERIAL: the sub-builds' DDS tests use the same
# domains as the dds and runtime tests of this build, and each build already uses both cores.
if(NOT SWARM_SANITIZE)
  set(swarm_sanitize_script ${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized.sh)
  # asan_long (the 32-vehicle negotiation and the handshake sweeps) shares the ASan sub-build.
  foreach(mode asan asan_long tsan)
    string(REGEX REPLACE "_long$" "" build_mode ${mode})
    add_test(NAME sanitize_${mode}
             COMMAND bash ${swarm_sanitize_script} ${mode} ${PROJECT_SOURCE_DIR}
                     ${CMAKE_BINARY_DIR}/sanitize-${build_mode} ${CMAKE_CXX_COMPILER})
    set_tests_properties(sanitize_${mode} PROPERTIES LABELS sanitize RUN_SERIAL TRUE
                                                     TIMEOUT 1800)
  endforeach()
  set_tests_properties(sanitize_asan_long PROPERTIES LABELS "sanitize;long")
  return()
endif()

# In a sanitizer build: what run_sanitized.sh builds, so that only the tests it runs get compiled.
# ASan+UBSan: every test executable of tests/, tests/grid and tests/dds (the unit tests of labels
# core and grid and the dds tests, new ones included), except the full MovingAI run (label long),
# and the corridor5 swarm run of tests/runtime with the processes it starts.
set(swarm_asan_targets swarm_agent swarm_monitor swarm_launch test_swarm_runtime)
foreach(dir tests tests/agent tests/grid tests/dds tests/delay)
  get_property(targets DIRECTORY ${PROJECT_SOURCE_DIR}/${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE" AND NOT target STREQUAL "movingai_full_test")
      list(APPEND swarm_asan_targets ${target})
    endif()
  endforeach()
endforeach()
add_custom_target(swarm_sanitize_asan_targets)
add_dependencies(swarm_sanitize_asan_targets ${swarm_asan_targets})

# TSan: the multi-threaded parts (roadmap edge checks, in-process negotiation, DDS transport).
add_custom_target(swarm_sanitize_tsan_targets)
add_dependencies(swarm_sanitize_tsan_targets test_roadmap test_negotiation dds_transport_test
                 dds_multiprocess_test)
