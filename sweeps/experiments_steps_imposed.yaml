# The physics step's part in the imposed walk (research/experiments.py --only steps): the open-loop walk of
# scenarios/walk_imposed.yaml at 12, 24, 48 and 96 physics steps per control period, no feedback at all.
base: scenarios/walk_imposed.yaml
mode: inprocess
cases:
  substeps=12: {plant.substeps: 12}
  substeps=24: {plant.substeps: 24}
  substeps=48: {plant.substeps: 48}
  substeps=96: {plant.substeps: 96}
seeds: [1, 2, 3]
