# Parameters of robots/laikago_like.urdf that the controllers and the plant need (read under every scenario).
# The plant's own defaults (servos, contact, integration) are the body's: docs/plant.md. Why each value here:
# docs/locomotion.md (measured with research/locomotion.py and plant_bench --mode gait).
#
# The motor neuron -> joint map, shared by every leg (the hind legs with their own knee gain and hip2 centre).
# Chosen with the imposed trot (scenarios/trot_imposed.yaml) over 10 landing phases: a search of the map and the
# CPG settings for speed, swing clearance, one stance piece per step, a straight path and no fall.
joint_map:
  # Abduction 0.113 rad: each foot about 45 mm outward of straight down under its hip.
  hip1_offset: 0.1132
  hip1_gain: 1.0
  # hip2 = -0.483 + 0.474 mn: the motor neuron swings in about [-0.52, 0.14], so the stroke is about 0.31 rad
  # (120 mm of foot travel) centred near -0.57 rad; the hind legs' centre 0.113 rad further back.
  hip2_offset: -0.4832
  hip2_gain: 0.4739
  hind_hip2_shift: -0.1128
  # knee = 1.251 + 3.50 max(mn, -0.0317): a flat stance at 1.14 rad and a swing that lifts the foot 110-140 mm
  # (about 0.6 rad of knee flexion while mn > -0.03); the hind legs' gain 0.39 lower (they carried the body's
  # pitch in swing and lifted higher than the fore legs with one gain).
  knee_offset: 1.2511
  knee_gain: 3.5021
  knee_floor: -0.0317
  hind_knee_gain_delta: -0.3891
  # The floor flattens the knee's CPG part only, so that the attitude reflex can extend a stance leg below it (a
  # downhill leg extends: with the floor on the whole neuron, the reflex could only flex).
  reflex_below_floor: 1
plant:
  hold:
    # Trunk 0.43 m while held: the standing feet hang a few millimetres above the ground.
    height: 0.43
