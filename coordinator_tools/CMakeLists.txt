# Tools for people (not a coordinator): monitor, launcher, report.
# The typed run report (report.json, the recording's summary): written by the monitor, read by
# the launcher, the report tool, the tests and the benches. Small on purpose: no planner, no DDS.
add_library(swarm_run_report monitor/src/run_report.cpp)
target_include_directories(swarm_run_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/monitor/include)
target_link_libraries(swarm_run_report PUBLIC swarm_common nlohmann_json::nlohmann_json)
swarm_forbid_dds(swarm_run_report ${CMAKE_CURRENT_SOURCE_DIR}/monitor/include)

add_library(swarm_monitor_core monitor/src/flight_recorder.cpp)
target_include_directories(swarm_monitor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/monitor/include)
target_link_libraries(swarm_monitor_core PUBLIC swarm_run_report swarm_vehicle nlohmann_json::nlohmann_json)
swarm_forbid_dds(swarm_monitor_core ${CMAKE_CURRENT_SOURCE_DIR}/monitor/include)

add_executable(swarm_monitor monitor/src/main.cpp)
target_link_libraries(swarm_monitor PRIVATE swarm_monitor_core swarm_runtime)

# Child processes by PID (exit status 128 + signal when killed); shared by the launcher, the
# benches and the multi-process tests.
add_library(swarm_process process/src/child_process.cpp)
target_include_directories(swarm_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/process/include)

add_executable(swarm_launch launch/main.cpp launch/progress_view.cpp)
target_link_libraries(swarm_launch PRIVATE swarm_process swarm_cli swarm_run_report swarm_common nlohmann_json::nlohmann_json)

add_subdirectory(report)
add_dependencies(swarm_launch swarm_report)

# Replays a scenario's scripted obstacles on the domain (started by swarm_launch).
add_executable(swarm_obstacles obstacles/main.cpp)
target_link_libraries(swarm_obstacles PRIVATE swarm_runtime)
add_dependencies(swarm_launch swarm_obstacles)
