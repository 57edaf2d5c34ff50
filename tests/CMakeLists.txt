# One GoogleTest executable per source folder, mirroring the tree; CTest runs each test case on its own.
include(GoogleTest)

function(neuroloco_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main neuroloco_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
endfunction()

neuroloco_test(test_common
  SOURCES common/test_params.cpp common/test_vrn.cpp common/test_stats.cpp common/test_process.cpp
  LIBS neuroloco_common)

# The impaired transport: its parser and schedule, and two DDS participants of one process (domain 187).
neuroloco_test(test_impaired_transport
  SOURCES common/test_impaired_transport.cpp
  LIBS neuroloco_dds)

add_subdirectory(simulator)

neuroloco_test(test_leg_controller
  SOURCES leg_controller/test_cpg.cpp leg_controller/test_pcpg.cpp leg_controller/test_psn.cpp
          leg_controller/test_learning.cpp leg_controller/test_leg_circuit.cpp leg_controller/test_controller_params.cpp
  LIBS neuroloco_leg)

neuroloco_test(test_body_reflex
  SOURCES body_reflex/test_attitude_reflex.cpp
  LIBS neuroloco_reflex)
add_subdirectory(orchestrator)
add_subdirectory(system)
add_subdirectory(security)
add_subdirectory(replay)
add_subdirectory(sweep)
add_subdirectory(docker)
