# The attitude reflex network (no DDS): the library the body_reflex process runs.
add_library(neuroloco_reflex src/attitude_reflex.cpp)
target_include_directories(neuroloco_reflex PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_reflex PUBLIC neuroloco_scenario PRIVATE neuroloco_warnings)

find_package(CLI11 REQUIRED)
add_executable(body_reflex main.cpp)
target_link_libraries(body_reflex PRIVATE neuroloco_reflex neuroloco_dds CLI11::CLI11 neuroloco_warnings)
