# The fault experiment (scenarios/fault_leg.yaml) shortened for the compose test (tests/docker/test_compose.sh):
# the right fore leg's controller killed 2 s after the drop (hold_until is 4 s) and started again 2 s later,
# 12 s in all, so that the leg has 4 s to rejoin and the run goes on after it.
base: ../../scenarios/fault_leg.yaml
name: compose_fault
duration: 12.0
faults:
  - {at: 6.0, kill: RF, restart_after: 2.0}
