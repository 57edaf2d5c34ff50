# The paper's second experiment (Fig. 6): obstacle negotiation. A box a third of the calf high (92 mm) lies
# across the path, far enough ahead that the gait is established before the robot reaches it. Run it with
# and without the reflexes (--set reflex.enabled=false) to compare.
name: obstacle
duration: 44.0          # 40 s after the drop: the issue's time limit for the crossing
control_rate: 60.0
hold_until: 4.0
robot: robots/laikago_like.urdf
seed: 1
timing: lockstep
lost_leg_policy: hold
terrain:
  obstacle:
    enabled: true
    height: 0.092
    distance: 1.5
    depth: 0.6
    width: 6.0          # across the path: the robot turns by up to 1-2 rad at the face, and walked round a 2 m box
plant:
  noise:
    grf: 0.72       # as scenarios/flat.yaml (docs/tuning.md)
controller:
  MI: 0.107
  d: 0
  grf_norm: 139
reflex:
  enabled: true
  pitch_gain: 1.53
  roll_gain: 2.95
  pitch_rate_gain: 0
  roll_rate_gain: 0
  hip2_weight: 0
  knee_weight: 0.6
