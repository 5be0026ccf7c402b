# The report and MCAP export (label "report"): one real corridor5 run on DDS domain 69 (outside the delay sweep's 84-99) is the
# fixture; the page is checked in headless Chromium, the MCAP file with @mcap/core.
set(report_test ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh)
set(report_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(report_args ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${report_work})

add_test(NAME report_swarm_run COMMAND bash ${report_test} run ${report_args})
set_tests_properties(report_swarm_run PROPERTIES LABELS report TIMEOUT 115 FIXTURES_SETUP report_recording)

add_test(NAME report_html_in_chromium COMMAND bash ${report_test} html ${report_args})
set_tests_properties(report_html_in_chromium PROPERTIES LABELS report TIMEOUT 115 FIXTURES_REQUIRED report_recording)

add_test(NAME report_mcap_read_back COMMAND bash ${report_test} mcap ${report_args})
set_tests_properties(report_mcap_read_back PROPERTIES LABELS report TIMEOUT 90 FIXTURES_REQUIRED report_recording)

add_test(NAME report_bad_input COMMAND bash ${report_test} bad_input ${report_args})
set_tests_properties(report_bad_input PROPERTIES LABELS report TIMEOUT 60)

# Unit tests of the MCAP writer and the shared sampling (label report, well under a second).
include(GoogleTest)
add_executable(report_core_test ${CMAKE_CURRENT_SOURCE_DIR}/report_core_test.cpp)
target_link_libraries(report_core_test PRIVATE swarm_report_core GTest::gtest_main)
gtest_discover_tests(report_core_test PROPERTIES LABELS report DISCOVERY_TIMEOUT 60)

# The "Knot vectors: ours vs <source>" table (issue 14): a real thesis_table41 run (domain 67,
# ~15 s) whose report shows Table 4-1 beside the run's final knots, all five matched.
add_test(NAME report_reference_run COMMAND bash ${report_test} reference_run ${report_args})
set_tests_properties(report_reference_run PROPERTIES LABELS report TIMEOUT 115 FIXTURES_SETUP report_reference_recording)

add_test(NAME report_reference_table COMMAND bash ${report_test} reference_html ${report_args})
set_tests_properties(report_reference_table PROPERTIES LABELS report TIMEOUT 115 FIXTURES_REQUIRED report_reference_recording)
