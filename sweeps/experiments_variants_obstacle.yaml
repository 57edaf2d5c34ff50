# Experiment 2 for each feedback variant (research/experiments.py --only variants): scenarios/obstacle.yaml, the
# 92 mm box, with the reflexes, from the in-phase start.
base: scenarios/obstacle.yaml
mode: inprocess
cases:
  paper: {controller.feedback: paper}
  lab_code: {controller.feedback: lab_code}
  phase_reset: {controller.feedback: phase_reset}
  tegotae: {controller.feedback: tegotae}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
