add_subdirectory(analysis)
add_subdirectory(run)

# The orchestrator: the user's entry point (runs, recording, later reports and benchmarks).
find_package(CLI11 REQUIRED)
add_executable(orchestrator main.cpp src/run_dir.cpp src/dds_run.cpp src/children.cpp src/bench.cpp)
target_include_directories(orchestrator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(orchestrator PRIVATE NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(orchestrator PRIVATE neuroloco_run neuroloco_scenario_dds neuroloco_analysis neuroloco_dds CLI11::CLI11
                      neuroloco_warnings)
