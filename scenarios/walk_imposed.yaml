# The imposed-rhythm baseline, diagonal-sequence walk (each leg a quarter cycle after the one before: RF, RH, LF,
# LH, so each hind leg a quarter cycle after its fore leg). As trot_imposed.yaml otherwise.
base: flat.yaml
name: walk_imposed
duration: 44.0          # 40 s after the drop
cpg_start: ds_walk
controller:
  mode: imposed
