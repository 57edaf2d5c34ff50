# Fault injection: the flat experiment, with the right fore leg's controller killed (SIGKILL) at
# 12 s and a fresh process started 2 s later; 30 s in all. The other legs go on with no news of it: the
# simulator sees the leg lost within the liveliness lease, applies lost_leg_policy (hold: its servos keep the
# last set points; limp: no torque), and the restarted controller rejoins from its initial CPG and learner
# state. Variants: --set lost_leg_policy=limp, and --set 'faults=[{at: 12, kill: body_reflex, restart_after: 2}]'.
base: flat.yaml
name: fault_leg
duration: 30.0
faults:
  - {at: 12.0, kill: RF, restart_after: 2.0}
