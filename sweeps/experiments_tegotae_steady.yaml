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
  MI=0.04: {controller.MI: 0.04}                   # MI from the issue's 0.04-0.12 up to MI's upper limit 0.2
  MI=0.08: {controller.MI: 0.08}
  MI=0.12: {controller.MI: 0.12}
  MI=0.14: {controller.MI: 0.14}
  MI=0.16: {controller.MI: 0.16}
  MI=0.18: {controller.MI: 0.18}
  MI=0.20: {controller.MI: 0.20}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
