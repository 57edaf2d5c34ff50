# Experiment 2 of docs/experiments.md (research/experiments.py --only obstacle): the obstacle scenario, each seed
# with and without the reflexes.
base: scenarios/obstacle.yaml
mode: inprocess
vary:
  reflex.enabled: [true, false]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
