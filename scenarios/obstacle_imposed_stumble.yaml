# The box of obstacle_imposed.yaml under the same imposed walk and attitude reflexes, with a stumble reflex added
# (not in the paper: docs/neural-control.md, "The stumble reflex"). A swinging foot that meets the box's face is
# lifted over it: its knee flexes by stumble_knee at once, and the flexion decays with a 0.1 s time constant. On
# flat ground it never fires (the walk's runs are the same, value for value), so only the climb differs.
# docs/locomotion.md measures it at 50, 92 and 120 mm.
base: obstacle_imposed.yaml
name: obstacle_imposed_stumble
controller:
  stumble_knee: 0.6       # rad of knee flexion when it fires (0.8 or 1.0 crossed no more often: 3 of 30)
  stumble_hip2: 0         # a hip2 swing on top of it did not cross more often (3 of 30 with 0.2, against 4)
  stumble_force: 20       # N of 3-D foot force, about a sixth of a leg's share of the weight
  stumble_swing_margin: 0.1   # the knee neuron's CPG part 0.1 above its floor: a planned touchdown never fires it
  stumble_retention: 0.85
