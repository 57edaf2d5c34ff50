# Parameters of robots/laikago_like.urdf that the controllers and the plant need (read under every scenario).
# The motor neuron -> joint map: the neurons' outputs swing in about [-0.46, 0.07]; these offsets centre the
# stride on the standing pose of the URDF (hip2 -0.6 rad, knee 1.1 rad).
joint_map:
  hip1_offset: 0.0
  hip1_gain: 1.0
  hip2_offset: -0.4
  hip2_gain: 1.0
  knee_offset: 1.3
  knee_gain: 1.0
  knee_floor: -1.0
