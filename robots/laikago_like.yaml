# Parameters of robots/laikago_like.urdf that the controllers and the plant need (read under every scenario).
# Values and their reasons: docs/tuning.md (each one measured with tools/tune/; "probe" = that document's runs).
#
# The motor neuron -> joint map. The neurons' outputs swing in about [-0.46, 0.07] (centre -0.2).
joint_map:
  # Abduction 0.10 rad: feet about 40 mm wider apart than straight down. Widens the support against the
  # roll-overs seen when both legs of one side were in swing (random search: survivors 0.06-0.10).
  hip1_offset: 0.10
  hip1_gain: 1.0
  # hip2 = -0.67 + 0.27 mn: stroke centred at -0.72 rad (feet 60-80 mm further back than the URDF's standing
  # pose -0.6), amplitude +-0.07 rad. Feet back = the robot's COM ahead of its feet: every run with the stroke
  # centred at -0.6 reared up nose-first (pitch < -0.5) within 1 s of the drop, even with the trunk COM moved
  # 130 mm forward in the URDF; a small amplitude limits the fore-aft surge that unloads the front.
  hip2_offset: -0.67
  hip2_gain: 0.27
  # knee = 1.30 + 1.79 max(mn, -0.06): a flat stance at 1.19 rad and a short, high swing (lift while mn > -0.06,
  # about a quarter of the cycle, up to 1.42 rad). Without the floor the knee extended through stance and the
  # in-phase legs vaulted the body off the ground; a low floor (long swing) let two legs of a side swing together.
  knee_offset: 1.30
  knee_gain: 1.79
  knee_floor: -0.06
plant:
  hold:
    # Trunk 0.43 m while held: the standing feet hang about 6 mm above the ground. From 0.5 m (68 mm) the
    # landing on flexed, extending knees bounced the whole robot off the ground (all four GRF 0 for 0.15 s).
    height: 0.43
