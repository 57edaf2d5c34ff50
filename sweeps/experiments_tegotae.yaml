# Experiment 1 with Owaki's rule (scenarios/flat_tegotae.yaml; research/experiments.py --only tegotae, which
# tabulates its results.csv beside the paper's arms): one run per case and seed, in-process lockstep (value for
# value the DDS lockstep run). The case names are the labels of the tables.
base: scenarios/flat_tegotae.yaml
mode: inprocess
cases:
  substeps=12: {plant.substeps: 12}                # from the in-phase start, the physics step as given
  substeps=24: {plant.substeps: 24}                #   and halved
  random: {cpg_start: random}                      # random CPG phases, 20 s after the drop
  # The learner against a fixed sigma: with the learner sigma is tegotae_sigma gamma1 / fixed_gamma (0.15), gamma1
  # 0.08 at the drop and about 0.12-0.15 later, so 1.9 rising to 2.9-3.6; a fixed 3.0 is within that band.
  fixed: {controller.learning: 0, controller.tegotae_sigma: 3.0}
  fixed_random: {controller.learning: 0, controller.tegotae_sigma: 3.0, cpg_start: random}
  # 40 s after the drop instead of 20: the final window and the convergence time over a run twice as long.
  long: {duration: 44}
  long_substeps=24: {duration: 44, plant.substeps: 24}
  # MI from the issue's 0.04-0.12 up to MI's upper limit 0.2, about the scenario's 0.18.
  MI=0.04: {controller.MI: 0.04}
  MI=0.06: {controller.MI: 0.06}
  MI=0.08: {controller.MI: 0.08}
  MI=0.10: {controller.MI: 0.10}
  MI=0.12: {controller.MI: 0.12}
  MI=0.14: {controller.MI: 0.14}
  MI=0.16: {controller.MI: 0.16}
  MI=0.18: {controller.MI: 0.18}
  MI=0.20: {controller.MI: 0.20}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
