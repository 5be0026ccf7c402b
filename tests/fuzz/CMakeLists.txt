# libFuzzer harnesses (issue 6, hostile input) for the message validators, the scenario
# loader and the map readers (issue 16), label "fuzz". The project builds with gcc, so
# fuzz_build compiles the harnesses and the swarm_common sources with clang (-fsanitize=fuzzer,address,undefined) into this binary
# directory as a ctest fixture; it skips (77) when clang or libFuzzer is missing.
set(swarm_fuzz_dir ${CMAKE_CURRENT_BINARY_DIR}/bin)
set(swarm_fuzz_seconds 30 CACHE STRING "Wall seconds each fuzz_* ctest fuzzes")

add_test(NAME fuzz_build
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_fuzzers.sh ${PROJECT_SOURCE_DIR}
                 ${swarm_fuzz_dir})
set_tests_properties(fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP swarm_fuzzers
                                           SKIP_RETURN_CODE 77 TIMEOUT 900)

foreach(name_labels "scenario|fuzz" "message|fuzz" "maps|fuzz")
  string(REPLACE "|" ";" name_labels "${name_labels}")
  list(POP_FRONT name_labels name)
  add_test(NAME fuzz_${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh ${PROJECT_SOURCE_DIR}
                   ${swarm_fuzz_dir} ${name} ${swarm_fuzz_seconds})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS "${name_labels}"
                                               FIXTURES_REQUIRED swarm_fuzzers
                                               SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

add_test(NAME fuzz_regression
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_regression.sh ${PROJECT_SOURCE_DIR}
                 ${swarm_fuzz_dir})
set_tests_properties(fuzz_regression PROPERTIES LABELS fuzz FIXTURES_REQUIRED swarm_fuzzers
                                                SKIP_RETURN_CODE 77 TIMEOUT 300)
