# The plant: the quadruped of robots/*.urdf in Simbody. A library with a plain API (no DDS); the
# tick loop and the simulator process are built on it. Benchmarks land in build/bin/.
find_package(Simbody REQUIRED)
find_package(urdfdom REQUIRED PATHS /usr/lib/x86_64-linux-gnu/urdfdom/cmake)

add_library(neuroloco_plant
  src/robot_model.cpp
  src/simbody_builder.cpp
  src/contact.cpp
  src/plant.cpp
)
target_include_directories(neuroloco_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Simbody's and urdfdom's headers come in through imported targets, hence as SYSTEM includes (no warnings).
target_link_libraries(neuroloco_plant
  PUBLIC neuroloco_scenario SimTKsimbody SimTKmath SimTKcommon Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model neuroloco_warnings)

# Real-time factor (standing, scripted trot), step-halving accuracy, and a fixed run for callgrind.
add_executable(plant_bench bench/plant_bench.cpp)
target_link_libraries(plant_bench PRIVATE neuroloco_plant neuroloco_warnings)

# One control tick of a run (sensors out, commands in, faults and liveliness, the plant's step), driven by the
# simulator process over DDS and by the in-process run through direct calls.
add_library(neuroloco_tick src/tick_loop.cpp)
target_link_libraries(neuroloco_tick PUBLIC neuroloco_plant PRIVATE neuroloco_warnings)

# The DDS process: a thin shell over the tick loop.
find_package(CLI11 REQUIRED)
add_executable(simulator main.cpp)
target_link_libraries(simulator PRIVATE neuroloco_tick neuroloco_scenario_dds neuroloco_dds CLI11::CLI11 neuroloco_warnings)
