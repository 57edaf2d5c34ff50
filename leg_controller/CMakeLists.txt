# One leg's neural circuit and its learner (no DDS): the library the leg_controller process runs.
add_library(neuroloco_leg
  src/cpg.cpp
  src/pcpg.cpp
  src/psn.cpp
  src/motor_neurons.cpp
  src/forward_model.cpp
  src/dual_rate_learner.cpp
  src/leg_circuit.cpp
  src/leg_config.cpp
)
target_include_directories(neuroloco_leg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_leg PUBLIC neuroloco_scenario PRIVATE neuroloco_warnings)

find_package(CLI11 REQUIRED)
add_executable(leg_open_loop open_loop_main.cpp)
target_link_libraries(leg_open_loop PRIVATE neuroloco_leg CLI11::CLI11 neuroloco_warnings)

# The DDS process: a thin shell over the library.
add_executable(leg_controller main.cpp)
target_link_libraries(leg_controller PRIVATE neuroloco_leg neuroloco_dds CLI11::CLI11 neuroloco_warnings)
