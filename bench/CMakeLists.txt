add_subdirectory(gridbench)
add_subdirectory(core)
add_subdirectory(scale)
add_subdirectory(obstacles)
