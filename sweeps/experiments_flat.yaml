# Experiment 1 of docs/experiments.md (research/experiments.py, which tabulates its results.csv): the flat
# experiment's arms, one run per case and seed, in-process lockstep (value for value the DDS lockstep run).
# The case names are the labels of the tables.
base: scenarios/flat.yaml
mode: inprocess
cases:
  substeps=12: {plant.substeps: 12}                # the defaults from the in-phase start, the physics step as given
  substeps=24: {plant.substeps: 24}                #   and halved
  random: {cpg_start: random, duration: 24}        # random CPG phases, 20 s after the drop
  fixed: {controller.learning: 0, controller.fixed_gamma: 0.15}      # the learner against a fixed gain
  fixed_random: {controller.learning: 0, controller.fixed_gamma: 0.15, cpg_start: random, duration: 24}
  MI=0.04: {controller.MI: 0.04}                   # MI from 0.04 to 0.12
  MI=0.06: {controller.MI: 0.06}
  MI=0.08: {controller.MI: 0.08}
  MI=0.10: {controller.MI: 0.10}
  MI=0.12: {controller.MI: 0.12}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
