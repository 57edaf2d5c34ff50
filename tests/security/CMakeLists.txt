# DDS Security against a running system (docs/security.md): the built executables, the certificate script, and
# participants of the test's own (without a certificate, with a leg's identity, with permissions of another CA).
neuroloco_test(test_security SOURCES test_security.cpp LIBS neuroloco_dds)
target_compile_definitions(test_security PRIVATE NEUROLOCO_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                           NEUROLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_security orchestrator simulator leg_controller body_reflex)
