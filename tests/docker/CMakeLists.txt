# The compose deployment end to end (docker/, docker/README.md): makes the base image and the image, runs a short
# flat experiment and a short fault experiment in containers and checks their run directories. It needs a
# Docker engine; without one it exits 77, which CTest reports as skipped. Run alone (RUN_SERIAL): the image's
# build takes both cores for minutes, which would disturb the timing of the tests beside it.
add_test(NAME compose_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_compose.sh ${CMAKE_CURRENT_BINARY_DIR}/compose_e2e)
set_tests_properties(compose_e2e PROPERTIES LABELS docker TIMEOUT 1800 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The Docker Swarm deployment end to end (docker/stack.yaml, docker/README.md): a flat run whose telemetry must be
# the in-process run's, and a fault run whose killed leg's task Swarm starts again. Skipped (77) without an engine;
# run alone for the same reason as compose_e2e.
add_test(NAME swarm_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_swarm.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/swarm_e2e)
set_tests_properties(swarm_e2e PROPERTIES LABELS docker TIMEOUT 1800 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
