# The speed-up measurement of docs/sweeps.md: 8 in-process runs of the flat experiment, 120 s each (about 3 s of
# wall time each here), over four MIs and two seeds. `orchestrator sweep sweeps/speedup.yaml --workers 1 --out A`,
# then `--workers 2 --out B`.
base: scenarios/flat.yaml
mode: inprocess
vary:
  controller.MI: [0.08, 0.09, 0.10, 0.107]
seeds: [1, 2]
set:
  duration: 120
