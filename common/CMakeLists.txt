# Pieces every process shares: the declared-once parameter tables and small neural primitives.
add_library(neuroloco_common
  src/params.cpp
  src/vrn.cpp
)
target_include_directories(neuroloco_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_common PUBLIC yaml-cpp PRIVATE neuroloco_warnings)
