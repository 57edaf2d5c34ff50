# The paper's second experiment (Fig. 6) with the walk that Owaki's rule organises (flat_tegotae.yaml): the same
# box as obstacle.yaml, the reflexes on.
base: flat_tegotae.yaml
name: obstacle_tegotae
duration: 44.0          # 40 s after the drop: the time limit for the crossing
terrain:
  obstacle:
    enabled: true
    height: 0.092
    distance: 1.5
    depth: 0.6
    width: 6.0
