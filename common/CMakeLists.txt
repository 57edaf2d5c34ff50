# Pieces every process shares: the declared-once parameter tables and small neural primitives.
add_library(neuroloco_common
  src/params.cpp
  src/vrn.cpp
  src/process.cpp
  src/run_params.cpp
  src/stats.cpp
  src/gait_patterns.cpp
)
target_include_directories(neuroloco_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_common PUBLIC yaml-cpp PRIVATE neuroloco_warnings)

# The DDS plumbing every process shares: participant, topics, QoS by role, taking samples.
# DDS Security from a certificate folder (security.cpp). Also the impaired transport (seeded delay and loss of outgoing UDPv4 datagrams, NEUROLOCO_TRANSPORT=impaired).
find_package(Threads REQUIRED)
add_library(neuroloco_dds src/dds.cpp src/impaired_transport.cpp src/security.cpp)
target_include_directories(neuroloco_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_dds PUBLIC neuroloco_common neuroloco_idl fastrtps Threads::Threads PRIVATE neuroloco_warnings)
