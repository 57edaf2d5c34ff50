# Experiment 1 with Owaki's rule at the steadier settings (scenarios/flat_tegotae_steady.yaml; research/experiments.py
# --only tegotae tabulates it beside flat_tegotae.yaml's arms): one run per case and seed, in-process lockstep.
base: scenarios/flat_tegotae_steady.yaml
mode: inprocess
cases:
  substeps=12: {plant.substeps: 12}
  substeps=24: {plant.substeps: 24}
  random: {cpg_start: random}
  fixed: {controller.learning: 0, controller.tegotae_sigma: 3.0}
  long: {duration: 44}
  long_substeps=24: {duration: 44, plant.substeps: 24}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
