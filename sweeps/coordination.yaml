# The coordination grid of docs/coordination.md, as research/coordination.py writes it (its default grid:
# sweeps/coordination.yaml). One case per cell of delay (ms) x loss (%).
base: scenarios/flat.yaml
mode: dds
set:
  timing: realtime
cases:
  d0_l0:
    impair: ''
  d2_l0:
    impair: delay_ms=2,loss=0,seed=1
  d5_l0:
    impair: delay_ms=5,loss=0,seed=1
  d10_l0:
    impair: delay_ms=10,loss=0,seed=1
  d20_l0:
    impair: delay_ms=20,loss=0,seed=1
  d50_l0:
    impair: delay_ms=50,loss=0,seed=1
  d0_l1:
    impair: delay_ms=0,loss=0.01,seed=1
  d2_l1:
    impair: delay_ms=2,loss=0.01,seed=1
  d5_l1:
    impair: delay_ms=5,loss=0.01,seed=1
  d10_l1:
    impair: delay_ms=10,loss=0.01,seed=1
  d20_l1:
    impair: delay_ms=20,loss=0.01,seed=1
  d50_l1:
    impair: delay_ms=50,loss=0.01,seed=1
  d0_l5:
    impair: delay_ms=0,loss=0.05,seed=1
  d2_l5:
    impair: delay_ms=2,loss=0.05,seed=1
  d5_l5:
    impair: delay_ms=5,loss=0.05,seed=1
  d10_l5:
    impair: delay_ms=10,loss=0.05,seed=1
  d20_l5:
    impair: delay_ms=20,loss=0.05,seed=1
  d50_l5:
    impair: delay_ms=50,loss=0.05,seed=1
  d0_l10:
    impair: delay_ms=0,loss=0.1,seed=1
  d2_l10:
    impair: delay_ms=2,loss=0.1,seed=1
  d5_l10:
    impair: delay_ms=5,loss=0.1,seed=1
  d10_l10:
    impair: delay_ms=10,loss=0.1,seed=1
  d20_l10:
    impair: delay_ms=20,loss=0.1,seed=1
  d50_l10:
    impair: delay_ms=50,loss=0.1,seed=1
