# The paper's first experiment (Fig. 5): self-organised locomotion on flat ground. The robot is held in the
# air with all four CPGs in phase until hold_until, then dropped; from the drop the ground-force feedback and
# its dual-rate adaptation are on. Every key not given here takes its declared default (see scenario.yaml in a
# run directory for the full resolved set, or `orchestrator run --help`).
name: flat
duration: 20.0
control_rate: 60.0
hold_until: 4.0
robot: robots/laikago_like.urdf
seed: 1
timing: lockstep
lost_leg_policy: hold
terrain:
  obstacle:
    enabled: false
controller:
  MI: 0.075
reflex:
  enabled: true
