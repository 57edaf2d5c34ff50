# What a run is, below every process: the scenario's schema (every parameter section, declared once), the
# scenario file's loading and validation, and the telemetry's schema and files. No DDS, no plant, no circuit.
add_library(neuroloco_scenario
  src/plant_params.cpp
  src/controller_params.cpp
  src/reflex_params.cpp
  src/security_params.cpp
  src/scenario.cpp
  src/telemetry.cpp
)
target_include_directories(neuroloco_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_scenario PUBLIC neuroloco_common yaml-cpp PRIVATE neuroloco_warnings)
# Where a scenario's `robot: robots/...` is found when it is not beside the scenario.
target_compile_definitions(neuroloco_scenario PUBLIC NEUROLOCO_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")

# The telemetry record on the wire (run/telemetry): for the DDS simulator and the recorder.
add_library(neuroloco_scenario_dds src/telemetry_msg.cpp)
target_link_libraries(neuroloco_scenario_dds PUBLIC neuroloco_scenario neuroloco_idl PRIVATE neuroloco_warnings)
