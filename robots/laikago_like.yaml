# Parameters of robots/laikago_like.urdf that the controllers and the plant need (read under every scenario).
# Values and their reasons: docs/tuning.md (each one measured with tools/tune/).
#
# The motor neuron -> joint map. The neurons' outputs swing in about [-0.46, 0.07] (centre -0.2).
joint_map:
  # Abduction 0.25 rad: each foot about 0.1 m further out than straight down. With the feedback strong enough
  # for the learner's gain to sit in the paper's band (grf_norm 113 N), 4 of 6 seeds fell sideways at 0.12 rad
  # (two legs of one side in swing together); 0 of 6 at 0.25 rad.
  hip1_offset: 0.25
  hip1_gain: 1.0
  # hip2 = -0.667 + 0.20 mn: stroke centred at -0.71 rad (feet about 60 mm further back than the URDF's
  # standing pose -0.6), amplitude +-0.05 rad. Feet back = the robot's COM ahead of its feet: every run with
  # the stroke centred at -0.6 reared up nose-first (pitch < -0.5) within 1 s of the drop, even with the
  # trunk COM moved 130 mm forward in the URDF; a small stroke limits the fore-aft surge that unloads the
  # front legs (random search: survivors had hip2_gain 0.2-0.45).
  hip2_offset: -0.667
  hip2_gain: 0.20
  # knee = 1.257 + 1.83 max(mn, -0.066): a flat stance at 1.14 rad and a short swing (lifted while mn > -0.066,
  # about a third of the cycle, up to 1.38 rad). Without the floor the knee extended through stance and the
  # in-phase legs vaulted the body off the ground; a low floor (long swing) let two legs of a side swing
  # together and fell more (random search: falls 0.83 for floors below -0.055, 0.67 above).
  knee_offset: 1.257
  knee_gain: 1.83
  knee_floor: -0.066
plant:
  hold:
    # Trunk 0.43 m while held: the standing feet hang about 6 mm above the ground. From 0.5 m (68 mm) the
    # landing on flexed, extending knees bounced the whole robot off the ground (all four GRF 0 for 0.15 s).
    height: 0.43
