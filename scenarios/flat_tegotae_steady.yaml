# Owaki's rule as in flat_tegotae.yaml, at settings searched to hold at both physics steps and from random CPG phases
# (research/tune/es_search.py --objective selforg with --arm plant.substeps=24 --arm cpg_start=random, 30 s after
# the drop; docs/experiments.md, "How firm the walk is"). The same circuits, learner, in-phase start, drop and
# reflexes. Its walk settles more surely than flat_tegotae.yaml's (at both steps, from random phases, and stays
# settled over 40 s), each hind leg about 0.37 cycle after its fore leg, with 33-46 mm of clearance, but at about
# 0.1 m/s instead of 0.18. The search's values are kept as found.
base: flat_tegotae.yaml
name: flat_tegotae_steady
controller:
  tegotae_sigma: 3.1706
  tegotae_offset: -0.2435
  MI: 0.17899
  beta: 0.53627
  v: 0.067802
joint_map:
  hip2_offset: -0.41272
  hip2_gain: 0.43976
  knee_offset: 1.147
  knee_gain: 4.7128
  knee_floor: -0.043507
  hip1_offset: 0.11322
  hind_knee_gain_delta: 0.62746
reflex:
  roll_gain: 0.27879
  pitch_gain: 0.25426
