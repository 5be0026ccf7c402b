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
