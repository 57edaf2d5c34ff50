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
    grf: 0.72       # N, seeded (plant.noise.seed): a real load sensor's noise (from the random search)
terrain:
  obstacle:
    enabled: false
controller:
  MI: 0.107         # 1.0 s stride
  d: 0              # d = 1 moved the foot FORWARD while it was lowest (measured foot path): walks backwards
  grf_norm: 139     # N: F about 0.5 at a quarter of the weight; the learned gain then sits at 0.11-0.21
                    # (211 N: 0.04-0.11, below M = 0.08: the learner pulled the gain down)
reflex:
  enabled: true
  pitch_gain: 1.53      # /rad; 20 saturated N2 at 0.05 rad: a bang-bang loop that rang and tipped the robot
  roll_gain: 2.95       # /rad; it breaks the left-right lock (LF 0.5); without it LF stayed at 0.86-0.98
  pitch_rate_gain: 0    # the derivative term alone (0.5 s/rad) made a standing, motionless robot fall
  roll_rate_gain: 0
  hip2_weight: 0
  knee_weight: 0.6
