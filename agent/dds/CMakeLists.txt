# Fast DDS adapter (issue 3): the only code that sees Fast DDS or the generated wire types.
# Public API: swarm/dds/fast_dds_transport.h (factory), options.h, wire_size.h; convert.h and
# qos.h are public for the adapter's tests and tools that must share the exact definitions.
# security.h: DDS Security properties for --security-dir (issue 6) and the per-vehicle
# partitions binding ids to identities (issue 15; reads the certificate's CN with OpenSSL).
# delay_transport.h: ChainingTransport that delays received messages, --inject-delay-ms (issue 6).
# ros2_mirror.h: optional mirror of the swarm's state on ROS 2-named topics (issue 7).
add_library(swarm_dds STATIC
  src/options.cpp
  src/convert.cpp
  src/qos.cpp
  src/security.cpp
  src/delay_transport.cpp
  src/wire_size.cpp
  src/fast_dds_transport.cpp
  src/ros2_mirror.cpp
)
target_include_directories(swarm_dds PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/agent/include)
find_package(OpenSSL REQUIRED)
target_link_libraries(swarm_dds PUBLIC swarm_common swarm_idl fastrtps fastcdr
                      PRIVATE swarm_ros2_idl Threads::Threads OpenSSL::Crypto)
set_target_properties(swarm_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)
