# The flat experiment over the CPG's frequency (MI) and two seeds, 8 s each: `orchestrator sweep sweeps/flat_mi.yaml`
# (docs/sweeps.md). The table goes to runs/sweep-flat_mi/results.csv, the figure to runs/sweep-flat_mi/sweep.png.
base: scenarios/flat.yaml     # the scenario every run starts from (relative to this file, else to the repository)
mode: inprocess               # or dds
vary:                         # a grid over these keys
  controller.MI: [0.08, 0.10]
seeds: [1, 2]                 # each run sets seed and plant.noise.seed
set:                          # fixed overrides of every run
  duration: 8
