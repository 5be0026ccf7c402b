# Sanitizer builds (issue 6): SWARM_SANITIZE selects "" (off), "address,undefined" (ASan, LSan
# and UBSan) or "thread" (TSan). The flags go to every target of this project through directory
# compile and link options; system libraries (Fast DDS, yaml-cpp, OMPL, libstdc++) stay as
# Debian built them. Included from the top-level CMakeLists.txt before any target is defined.
# The tests under label "sanitize" (tests/sanitize) configure such builds of this source tree.
set(swarm_sanitize_choices "" "address,undefined" "thread")
set_property(CACHE SWARM_SANITIZE PROPERTY STRINGS ${swarm_sanitize_choices})
if(NOT SWARM_SANITIZE IN_LIST swarm_sanitize_choices)
  message(FATAL_ERROR "SWARM_SANITIZE='${SWARM_SANITIZE}': expected one of \"\", "
                      "\"address,undefined\" or \"thread\"")
endif()

if(SWARM_SANITIZE)
  # -O1 comes after CMAKE_CXX_FLAGS_<CONFIG> on the command line, so it wins over Release's -O3:
  # fast enough to run the integration tests, readable stacks with the frame pointers and -g.
  add_compile_options(-fsanitize=${SWARM_SANITIZE} -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=${SWARM_SANITIZE})
  if(SWARM_SANITIZE MATCHES "undefined")
    # Undefined behaviour aborts the process (and fails its test) instead of printing and going on.
    add_compile_options(-fno-sanitize-recover=undefined)
    add_link_options(-fno-sanitize-recover=undefined)
  endif()
  if(SWARM_SANITIZE STREQUAL "thread")
    # Makes Fast DDS's timed mutex locks visible to TSan (see the file's comment).
    add_library(swarm_tsan_clocklock OBJECT ${PROJECT_SOURCE_DIR}/tests/sanitize/tsan_clocklock.cpp)
    link_libraries(swarm_tsan_clocklock)
  endif()
  message(STATUS "Sanitizers: ${SWARM_SANITIZE} (-O1 -g, our targets only)")
endif()
