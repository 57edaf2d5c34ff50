add_subdirectory(analysis)
add_subdirectory(run)

# The orchestrator: the user's entry point (runs, recording, reports and benchmarks). Its parts are a library, so
# that tests can drive them; main.cpp is the command line.
add_library(neuroloco_orchestrator src/run_dir.cpp src/dds_run.cpp src/children.cpp src/bench.cpp)
target_include_directories(neuroloco_orchestrator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(neuroloco_orchestrator PUBLIC NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(neuroloco_orchestrator PUBLIC neuroloco_run neuroloco_scenario_dds neuroloco_analysis neuroloco_dds
                      PRIVATE neuroloco_warnings)

find_package(CLI11 REQUIRED)
add_executable(orchestrator main.cpp)
target_link_libraries(orchestrator PRIVATE neuroloco_orchestrator CLI11::CLI11 neuroloco_warnings)
