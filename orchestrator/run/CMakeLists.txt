# What a run is, without DDS: the scenario, the telemetry records and files, and the in-process run.
add_library(neuroloco_run src/scenario.cpp src/telemetry.cpp src/inprocess.cpp)
target_include_directories(neuroloco_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(neuroloco_run PUBLIC neuroloco_plant neuroloco_leg neuroloco_reflex yaml-cpp
                      PRIVATE neuroloco_warnings)

# The telemetry record on the wire: for the DDS simulator and the recorder.
add_library(neuroloco_run_dds src/telemetry_msg.cpp)
target_link_libraries(neuroloco_run_dds PUBLIC neuroloco_run neuroloco_idl PRIVATE neuroloco_warnings)
