# The imposed-rhythm baseline, trot: what a fixed-phase controller does with the same body and the same neural
# circuits. Every leg's circuit runs open loop (controller.mode: imposed: no ground-force feedback, no learning)
# from the start of the trot (the diagonal pairs half a cycle apart); each leg is given only its own lag, and the
# seed draws the phase of the cycle at which the robot lands. The attitude reflexes act as in flat.yaml.
# docs/locomotion.md measures it (research/locomotion.py).
base: flat.yaml
name: trot_imposed
duration: 44.0          # 40 s after the drop
cpg_start: trot
controller:
  mode: imposed
  MI: 0.1461            # 0.60 s stride (1.7 Hz)
  beta: 0.747           # the hip2 ramp rises (forward swing) over a quarter of the cycle
  v: 0.1156             # VRN input: the hip2 and knee amplitude
  # Stand while held, then from standing to the full stride over 1 s after the drop: started at full stride,
  # one landing phase in ten lurched to 1.2 m/s in its first strides and rolled over (docs/locomotion.md).
  start_ramp_steps: 60
