# `orchestrator sweep` on Dask distributed (docs/sweeps.md): test_sweep.py's cases, on short in-process runs.
# Skipped (77) without python3-distributed. Resume reuses Table's sweep.
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_test ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py)
foreach(_case Table Resume WorkerKilled FailedRun Sample BadSweepFile)
  add_test(NAME sweep_${_case}
           COMMAND /usr/bin/python3 ${_test} --orchestrator $<TARGET_FILE:orchestrator> --work ${_work} ${_case})
  set_tests_properties(sweep_${_case} PROPERTIES LABELS sweep SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
set_tests_properties(sweep_Table PROPERTIES FIXTURES_SETUP sweep_table)
set_tests_properties(sweep_Resume PROPERTIES FIXTURES_REQUIRED sweep_table)
