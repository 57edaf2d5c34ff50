# The imposed-rhythm baseline, diagonal-sequence walk (each leg a quarter cycle after the one before: RF, RH, LF,
# LH, so each hind leg a quarter cycle after its fore leg). As trot_imposed.yaml otherwise; the CPG settings are
# the best found for the walk with the robot's joint map (docs/locomotion.md: it is slower than its target).
base: flat.yaml
name: walk_imposed
duration: 44.0          # 40 s after the drop
cpg_start: ds_walk
controller:
  mode: imposed
  MI: 0.13              # 0.64 s stride
  beta: 0.75
  v: 0.09
