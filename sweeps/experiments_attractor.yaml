# Is the walk an attractor at all? (docs/experiments.md; research/experiments.py --only attractor): open loop (fixed
# gain 0) from patterned CPG starts, and the robot walked in the paper's walk (cpg_start=ds_walk, 4 s open loop
# after the drop, 26 s runs) before a fixed gain from 0 to 0.2, or the learner, comes on.
base: scenarios/flat.yaml
mode: inprocess
cases:
  cpg_start=in_phase: {controller.learning: 0, controller.fixed_gamma: 0, cpg_start: in_phase}
  cpg_start=trot: {controller.learning: 0, controller.fixed_gamma: 0, cpg_start: trot}
  cpg_start=pace: {controller.learning: 0, controller.fixed_gamma: 0, cpg_start: pace}
  cpg_start=ds_walk: {controller.learning: 0, controller.fixed_gamma: 0, cpg_start: ds_walk}
  fixed_gamma=0: &walked {cpg_start: ds_walk, controller.walk_in_steps: 240, duration: 26, controller.learning: 0,
                          controller.fixed_gamma: 0}
  fixed_gamma=0.02: {<<: *walked, controller.fixed_gamma: 0.02}
  fixed_gamma=0.05: {<<: *walked, controller.fixed_gamma: 0.05}
  fixed_gamma=0.08: {<<: *walked, controller.fixed_gamma: 0.08}
  fixed_gamma=0.12: {<<: *walked, controller.fixed_gamma: 0.12}
  fixed_gamma=0.15: {<<: *walked, controller.fixed_gamma: 0.15}
  fixed_gamma=0.2: {<<: *walked, controller.fixed_gamma: 0.2}
  learner: {cpg_start: ds_walk, controller.walk_in_steps: 240, duration: 26}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
