# The paper's first experiment with Owaki's Tegotae rule in place of Eq. 1 (controller.feedback: tegotae,
# docs/neural-control.md, "Feedback variants"): the same decoupled circuits, the same learner (it scales sigma),
# the same in-phase start and drop, the same reflexes. Each leg's CPG is turned on its cycle by its own load only.
# On this body it organises the legs into the paper's walk: left and right in anti-phase, each hind leg about 0.43
# cycle after its fore leg, so the diagonal legs almost in phase (docs/experiments.md measures it against the
# paper's requirements). The settings come from research/tune/es_search.py --objective selforg (docs/experiments.md,
# "Owaki's rule organises the paper's walk"); the search's values are kept as found.
base: flat.yaml
name: flat_tegotae
duration: 24.0             # 20 s after the drop
controller:
  feedback: tegotae
  tegotae_sigma: 3.6125    # rad/s per unit of F at gamma1 = fixed_gamma; with the learner gamma1 starts at 0.08
  tegotae_offset: 0.030489 # rad: phi = 0 at the lift-off, as measured for this map
  MI: 0.18052              # a 0.5 s stride
  beta: 0.55943
  v: 0.06742               # a small VRN amplitude; the stride comes from the joint map's gains
joint_map:
  hip2_offset: -0.44955
  hip2_gain: 0.28992
  knee_offset: 1.0938
  knee_gain: 4.8511
  knee_floor: -0.050548
  hip1_offset: 0.098145    # the feet about 330 mm apart, within the robot's 350 mm
  hind_knee_gain_delta: 0.44757
reflex:
  roll_gain: 0.16793       # /rad
  pitch_gain: 0.36459      # /rad
