# The paper's first experiment (Fig. 5): self-organised locomotion on flat ground. The robot is held in the
# air with all four CPGs in phase until hold_until, then dropped; from the drop the ground-force feedback and
# its dual-rate adaptation are on. Every key not given here takes its declared default (see scenario.yaml in a
# run directory for the full resolved set, or `orchestrator run --help`). Tuned values: docs/tuning.md.
name: flat
duration: 20.0
control_rate: 60.0
hold_until: 4.0
robot: robots/laikago_like.urdf
seed: 1
timing: lockstep
lost_leg_policy: hold
plant:
  noise:
    grf: 2.0        # N, seeded (plant.noise.seed): a real load sensor's noise; breaks the mirror symmetry
terrain:
  obstacle:
    enabled: false
controller:
  MI: 0.08
  d: 0              # d = 1 moved the foot FORWARD while it was lowest (measured foot path): walks backwards
  grf_norm: 211.6   # F = 1 at 3/4 of the weight: lower values (stronger feedback) fell more (2-6/6 vs 0/6)
reflex:
  enabled: true
  pitch_gain: 1.6       # /rad; 20 saturated N2 at 0.05 rad: a bang-bang loop that rang and tipped the robot
  roll_gain: 0.33       # /rad
  pitch_rate_gain: 0    # the derivative term alone (0.5 s/rad) made a standing, motionless robot fall
  roll_rate_gain: 0
  hip2_weight: 0
  knee_weight: 0.57
