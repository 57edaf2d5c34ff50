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
  SOURCES common/test_params.cpp common/test_vrn.cpp
  LIBS neuroloco_common)
