# Run analysis (no DDS, no simulator): telemetry.csv -> gait figures -> summary.json. See docs/analysis.md.
add_library(neuroloco_analysis
  src/telemetry.cpp
  src/gait_analysis.cpp
  src/json.cpp
  src/summary_json.cpp
  src/fault_analysis.cpp
  src/obstacle_analysis.cpp
  src/locomotion_analysis.cpp
)
target_include_directories(neuroloco_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# neuroloco_common for the declared-once parameter table of the analysis options.
# urdfdom for the robot's mass (the cost of transport), yaml-cpp for the run's scenario.yaml.
find_package(urdfdom REQUIRED PATHS /usr/lib/x86_64-linux-gnu/urdfdom/cmake)
target_link_libraries(neuroloco_analysis PUBLIC neuroloco_scenario PRIVATE urdfdom::urdfdom_model neuroloco_warnings)

find_package(CLI11 REQUIRED)
add_executable(analyze_run src/analyze_run_main.cpp)
target_link_libraries(analyze_run PRIVATE neuroloco_analysis CLI11::CLI11 neuroloco_warnings)
