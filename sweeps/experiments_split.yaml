# What sets the time Owaki's walk takes to settle from the in-phase start (research/experiments.py --only split):
# scenarios/flat_tegotae_steady.yaml with one change per case, one run per case and seed, in-process lockstep.
base: scenarios/flat_tegotae_steady.yaml
mode: inprocess
cases:
  as is: {}
  roll reflex 0: {reflex.roll_gain: 0}
  roll reflex 0.6: {reflex.roll_gain: 0.6}
  pitch reflex 0: {reflex.pitch_gain: 0}
  pitch reflex 0.5: {reflex.pitch_gain: 0.5}
  reflexes off: {reflex.enabled: false}
  reflex GRF gain 1: {reflex.grf_gain: 1}
  reflex GRF gain 4: {reflex.grf_gain: 4}
  reflex GRF gain 8: {reflex.grf_gain: 8}
  pitch rate gain 0.1: {reflex.pitch_rate_gain: 0.1}
  pitch rate gain 0.3: {reflex.pitch_rate_gain: 0.3}
  roll rate gain 0.1: {reflex.roll_rate_gain: 0.1}
  roll rate gain 0.3: {reflex.roll_rate_gain: 0.3}
  reflex retention 0.8: {reflex.output_retention: 0.8}
  reflex retention 0.98: {reflex.output_retention: 0.98}
  reflex hip2 weight 0.3: {reflex.hip2_weight: 0.3}
  reflex hip2 weight -0.3: {reflex.hip2_weight: -0.3}
  learner off, sigma 3.5: {controller.learning: false, controller.tegotae_sigma: 3.5}
  slow learner 3x quicker: {controller.A_s: 0.98, controller.B_s: 5.7e-4}     # the same gain per unit error
  slow learner 2x quicker: {controller.A_s: 0.985, controller.B_s: 4.3e-4}
  force noise 3 N: {plant.noise.grf: 3}
  attitude noise 0.005 rad: {plant.noise.attitude: 0.005}
  attitude noise 0.01 rad: {plant.noise.attitude: 0.01}
  dropped 0.2 s later: {hold_until: 4.2}
  dropped 0.4 s later: {hold_until: 4.4}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
