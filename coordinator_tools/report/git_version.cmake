# Writes a header with the source tree's `git describe` (or "unknown" outside a git checkout):
#   cmake -DSRC=source_dir -DOUT=header.h -P this. Rewritten only when the version changes.
execute_process(COMMAND git -C "${SRC}" describe --always --dirty --tags
                OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE status ERROR_QUIET)
if(NOT status EQUAL 0 OR version STREQUAL "")
  set(version unknown)
endif()
file(WRITE "${OUT}.tmp" "#pragma once\n// Generated at build time by git_version.cmake.\nnamespace swarm::report {\n/// `git describe --always --dirty --tags` of the tree swarm_report was built from.\ninline constexpr const char* kGitVersion = \"${version}\";\n}  // namespace swarm::report\n")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.tmp" "${OUT}")
