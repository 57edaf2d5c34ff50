# The obstacle (the paper's second experiment) under the imposed walk: the box of scenarios/obstacle.yaml, a
# third of the calf high (92 mm), 1.5 m ahead, crossed by the imposed diagonal-sequence walk with the attitude
# reflexes (--set reflex.enabled=false to compare). docs/locomotion.md measures it at 50, 92 and 120 mm.
base: walk_imposed.yaml
name: obstacle_imposed
duration: 44.0          # 40 s after the drop: the time limit for the crossing
terrain:
  obstacle:
    enabled: true
    height: 0.092
    distance: 1.5
    depth: 0.6
    width: 6.0
