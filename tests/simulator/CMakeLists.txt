# The plant's tests: physics, not timing.
neuroloco_test(test_simulator
  SOURCES test_robot_model.cpp test_plant.cpp
  LIBS neuroloco_plant)
target_compile_definitions(test_simulator PRIVATE NEUROLOCO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
