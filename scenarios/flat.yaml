# The paper's first experiment (Fig. 5): self-organised locomotion on flat ground. The robot is held in the
# air with all four CPGs in phase until hold_until, then dropped; from the drop the ground-force feedback and
# its dual-rate adaptation are on. Every key not given here takes its declared default (see scenario.yaml in a
# run directory for the full resolved set, or `orchestrator run --help`).
# Tuned values: docs/tuning.md, "How the defaults were found and what they are".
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
  # Weights reasoned from the geometry (docs/locomotion.md, "The attitude reflex"): a stance leg's length changes
  # 0.13 m per rad of knee, and a knee gain of 3.5 makes d(knee)/d(reflex input) about 3.0 rad; the VRN gate's
  # small-signal gain is about 1.8. Levelling a roll theta takes +-0.15 theta of leg length (feet 0.3 m apart),
  # a pitch +-0.22 theta (hips 0.44 m apart); these gains correct half of it (loop gain 0.5).
  roll_gain: 0.17       # /rad
  pitch_gain: 0.25      # /rad
  pitch_rate_gain: 0    # a derivative term rang with the gait's own rocking
  roll_rate_gain: 0
  hip2_weight: 0
  knee_weight: 0.6
  # N4/N5 leaky integration, 0.33 s: the reflex answers a sustained inclination (a box, a slope), not the trot's
  # 3 Hz rocking, which the delayed proportional reflex amplified (docs/locomotion.md).
  output_retention: 0.95
