# The 3-D replay page (tools/replay.py, docs/replay.md) in Debian's headless Chromium: the README's flat, obstacle
# and fault scenarios and a 3 s flat run (for the video) run in-process (the orchestrator writes each run's
# replay.html with the figures), then each test case of test_replay.py on them. Skipped (77) where chromium or
# python3-websocket is missing.
set(_runs ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(_test ${CMAKE_CURRENT_SOURCE_DIR}/test_replay.py)
add_test(NAME replay_make_runs
         COMMAND /usr/bin/python3 ${_test} --make-runs ${_runs} --orchestrator $<TARGET_FILE:orchestrator>)
set_tests_properties(replay_make_runs PROPERTIES FIXTURES_SETUP replay_runs TIMEOUT 600 LABELS replay)
foreach(_case Loads Feet Screenshots Events Compare Video WithoutData Size)
  add_test(NAME replay_${_case} COMMAND /usr/bin/python3 ${_test} --runs ${_runs} ${_case})
  set_tests_properties(replay_${_case} PROPERTIES FIXTURES_REQUIRED replay_runs SKIP_RETURN_CODE 77 TIMEOUT 600
                       LABELS replay)
endforeach()
