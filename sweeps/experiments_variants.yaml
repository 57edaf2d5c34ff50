# The feedback variants side by side (controller.feedback; docs/experiments.md, "Feedback variants";
# research/experiments.py --only variants): each from the paper's in-phase start and from random CPG phases, 20 s
# after the drop, in-process lockstep (value for value the DDS lockstep run). The learner stays on in every variant.
base: scenarios/flat.yaml
mode: inprocess
cases:
  paper/in_phase: {controller.feedback: paper, duration: 24}
  paper/random: {controller.feedback: paper, cpg_start: random, duration: 24}
  lab_code/in_phase: {controller.feedback: lab_code, duration: 24}
  lab_code/random: {controller.feedback: lab_code, cpg_start: random, duration: 24}
  phase_reset/in_phase: {controller.feedback: phase_reset, duration: 24}
  phase_reset/random: {controller.feedback: phase_reset, cpg_start: random, duration: 24}
  tegotae/in_phase: {controller.feedback: tegotae, duration: 24}
  tegotae/random: {controller.feedback: tegotae, cpg_start: random, duration: 24}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
