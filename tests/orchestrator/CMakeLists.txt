# The run analysis on synthetic telemetry (no simulator, no DDS).
neuroloco_test(test_analysis
  SOURCES test_telemetry.cpp test_gait_analysis.cpp test_summary_json.cpp test_obstacle_analysis.cpp
          test_locomotion_analysis.cpp
  LIBS neuroloco_analysis)

# A synthetic run directory for trying analyze_run and tools/report.py by hand, and an end-to-end check of both.
find_package(CLI11 REQUIRED)
add_executable(make_synthetic_run make_synthetic_run.cpp)
target_link_libraries(make_synthetic_run PRIVATE neuroloco_analysis CLI11::CLI11 neuroloco_warnings)
set_target_properties(make_synthetic_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

set(_run ${CMAKE_CURRENT_BINARY_DIR}/synthetic_run)
add_test(NAME analysis_make_synthetic_run COMMAND make_synthetic_run ${_run} --gait ds_walk --flicker --timing)
set_tests_properties(analysis_make_synthetic_run PROPERTIES FIXTURES_SETUP analysis_run)
# --check: the synthetic walk meets every issue-5 requirement, so analyze_run must exit 0.
add_test(NAME analysis_analyze_run COMMAND analyze_run ${_run} --check)
set_tests_properties(analysis_analyze_run PROPERTIES FIXTURES_REQUIRED analysis_run FIXTURES_SETUP analysis_summary)
# The figures, when Debian's Python with matplotlib is there (scripts/setup.sh installs it).
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib, numpy" RESULT_VARIABLE _no_mpl OUTPUT_QUIET ERROR_QUIET)
if(_no_mpl EQUAL 0)
  add_test(NAME analysis_report_py
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/report.py ${_run} --check)
  set_tests_properties(analysis_report_py PROPERTIES FIXTURES_REQUIRED analysis_summary)
endif()

# The scenario's faults list and base key.
neuroloco_test(test_scenario SOURCES test_scenario_faults.cpp test_scenario_inputs.cpp LIBS neuroloco_scenario)
target_compile_definitions(test_scenario PRIVATE NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The orchestrator's run directory, written from a short in-process run.
neuroloco_test(test_orchestrator SOURCES test_run_dir.cpp test_children.cpp LIBS neuroloco_orchestrator)
