# Parameters of robots/laikago_like.urdf that the controllers and the plant need (read under every scenario).
# Values and their reasons: docs/tuning.md (each one measured with tools/tune/).
#
# The motor neuron -> joint map. The neurons' outputs swing in about [-0.46, 0.07] (centre -0.2).
joint_map:
  # Abduction 0.155 rad: each foot about 60 mm further out than straight down, against roll-overs when both
  # legs of one side swing together. 0.25 rad removed every fall but no gait ever became regular (0/60 runs);
  # at 0.155 rad a regular gait emerges (11/20 runs) at the price of 1-2 falls in 20.
  hip1_offset: 0.155
  hip1_gain: 1.0
  # hip2 = -0.709 + 0.227 mn: stroke centred at -0.754 rad (feet about 70 mm further back than the URDF's
  # standing pose -0.6), amplitude +-0.06 rad. Feet back = the robot's COM ahead of its feet: every run with
  # the stroke centred at -0.6 reared up nose-first (pitch < -0.5) within 1 s of the drop, even with the
  # trunk COM moved 130 mm forward in the URDF; a small stroke limits the fore-aft surge that unloads the
  # front legs (random searches: survivors had hip2_gain 0.2-0.45).
  hip2_offset: -0.709
  hip2_gain: 0.227
  # knee = 1.338 + 2.32 max(mn, -0.0525): a flat stance at 1.22 rad and a short, high swing (lifted while
  # mn > -0.0525, about a third of the cycle, up to 1.49 rad; 46-117 mm median clearance). Without the floor
  # the knee extended through stance and the in-phase legs vaulted the body off the ground; a low floor (long
  # swing) let two legs of a side swing together and fell more.
  knee_offset: 1.338
  knee_gain: 2.32
  knee_floor: -0.0525
plant:
  hold:
    # Trunk 0.43 m while held: the standing feet hang about 6 mm above the ground. From 0.5 m (68 mm) the
    # landing on flexed, extending knees bounced the whole robot off the ground (all four GRF 0 for 0.15 s).
    height: 0.43
