# The imposed-rhythm baseline, diagonal-sequence walk: the footfalls RF, RH, LF, LH a quarter cycle apart (each
# hind foot lands a quarter cycle after its fore foot). As trot_imposed.yaml otherwise. The CPG settings and the
# joint map below are the walk's own, from a search scored on the walk's targets and its footfall pattern
# (research/tune/es_search.py --gait diagonal_sequence_walk; docs/locomotion.md, "The walk").
base: flat.yaml
name: walk_imposed
duration: 44.0          # 40 s after the drop
cpg_start: ds_walk
# A hind leg's foot path is not its fore leg's (joint_map.hind_hip2_shift, its own knee gain): started a quarter
# cycle behind its fore leg's CPG, its foot landed 0.1 cycle early (footfalls 0.15-0.26 cycle after the fore
# foot's), and the walk stood on a lateral pair of legs 40 % of the time. Started 0.13 cycle later, the footfalls
# are the walk's (0.26-0.29 after the fore foot's).
cpg_start_hind_shift: 0.13
controller:
  mode: imposed
  MI: 0.168             # 0.56 s stride
  beta: 0.475
  v: 0.0938
joint_map:
  knee_gain: 3.89       # fore legs lift their feet about 110 mm
  knee_floor: -0.0288
  hind_knee_gain_delta: -0.4   # the hind legs' 3.49: about 65 mm (-0.84, the search's, left 55 mm)
  hip1_offset: 0.0792   # each foot about 32 mm outward of straight down under its hip
