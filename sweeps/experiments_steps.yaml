# The physics step's part in the self-organised walk (research/experiments.py --only steps): Owaki's rule
# (scenarios/flat_tegotae.yaml) at 12, 24, 48 and 96 physics steps per control period (1.39 ms down to 0.17 ms),
# 30 s after the drop. The start ramp (v raised over 2 s from the drop) keeps the landing from deciding the run:
# without it the drop rears the robot to the fall threshold and at 48 substeps most seeds fall there.
base: scenarios/flat_tegotae.yaml
mode: inprocess
cases:
  substeps=12: {plant.substeps: 12, controller.start_ramp_steps: 120, duration: 34}
  substeps=24: {plant.substeps: 24, controller.start_ramp_steps: 120, duration: 34}
  substeps=48: {plant.substeps: 48, controller.start_ramp_steps: 120, duration: 34}
  substeps=96: {plant.substeps: 96, controller.start_ramp_steps: 120, duration: 34}
seeds: [1, 2, 3, 4, 5, 6]
