# The box of scenarios/obstacle_imposed.yaml (92 mm, 1.5 m ahead) under the imposed trot of
# scenarios/trot_imposed.yaml, with the attitude reflexes: the comparison to the imposed walk's crossing
# (docs/locomotion.md, "The box").
base: trot_imposed.yaml
name: obstacle_trot_imposed
terrain:
  obstacle:
    enabled: true
    height: 0.092
    distance: 1.5
    depth: 0.6
    width: 6.0
