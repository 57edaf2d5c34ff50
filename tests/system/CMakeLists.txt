# End-to-end tests of the distributed system: they run the built executables.
neuroloco_test(test_distributed
  SOURCES test_distributed.cpp
  LIBS fastrtps fastcdr)
target_compile_definitions(test_distributed PRIVATE NEUROLOCO_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_distributed orchestrator simulator leg_controller body_reflex)

# Fault injection: kills and restarts by the orchestrator, checked against the in-process model of the fault.
neuroloco_test(test_faults SOURCES test_faults.cpp)
target_compile_definitions(test_faults PRIVATE NEUROLOCO_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_faults orchestrator simulator leg_controller body_reflex analyze_run)

# Self-organisation: the flat experiment over DDS reaches a regular, left-right alternating gait.
neuroloco_test(test_self_organisation SOURCES test_self_organisation.cpp LIBS neuroloco_analysis)
target_compile_definitions(test_self_organisation PRIVATE NEUROLOCO_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_self_organisation orchestrator simulator leg_controller body_reflex analyze_run)

# The body under an imposed rhythm (docs/locomotion.md): the imposed trot, shortened, over three seeds.
neuroloco_test(test_locomotion SOURCES test_locomotion.cpp LIBS neuroloco_analysis)
target_compile_definitions(test_locomotion PRIVATE NEUROLOCO_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_locomotion orchestrator analyze_run)

# Bad inputs (docs/bad_inputs.md): bad command lines of every executable, and samples crafted on a run's topics.
neuroloco_test(test_bad_inputs SOURCES test_bad_inputs.cpp LIBS neuroloco_dds)
target_compile_definitions(test_bad_inputs PRIVATE NEUROLOCO_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_bad_inputs orchestrator simulator leg_controller body_reflex)

# `orchestrator bench all --smoke` (docs/performance.md): every goal's row is measured and printed, from the
# shortest runs. Its figures are recorded, never asserted; it fails only if a row could not be measured.
add_test(NAME bench_all_smoke COMMAND $<TARGET_FILE:orchestrator> bench all --smoke)
set_tests_properties(bench_all_smoke PROPERTIES LABELS bench TIMEOUT 600)
