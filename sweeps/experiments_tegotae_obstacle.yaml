# Experiment 2 with Owaki's rule (scenarios/obstacle_tegotae.yaml; research/experiments.py --only tegotae): the
# 92 mm box with and without the reflexes.
base: scenarios/obstacle_tegotae.yaml
mode: inprocess
cases:
  reflexes: {reflex.enabled: true}
  no_reflexes: {reflex.enabled: false}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
