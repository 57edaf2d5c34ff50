# The paper's second experiment (Fig. 6): obstacle negotiation. A box a third of the calf high (92 mm) lies
# across the path, far enough ahead that the gait is established before the robot reaches it. Run it with
# and without the reflexes (--set reflex.enabled=false) to compare. The controller and the reflexes are
# flat.yaml's (the paper's mode); scenarios/obstacle_imposed.yaml is the same box under the imposed walk.
base: flat.yaml
name: obstacle
duration: 44.0          # 40 s after the drop: the issue's time limit for the crossing
terrain:
  obstacle:
    enabled: true
    height: 0.092
    distance: 1.5
    depth: 0.6
    width: 6.0          # across the path: a robot that turns at the face must still cross it
