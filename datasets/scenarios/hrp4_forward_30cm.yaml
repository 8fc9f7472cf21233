# A real plan: HRP-4's forward_30cm_steps of the LIPM walking controller (its own sole, CoM
# height and timing), the paper's eq. 19 disturbance, random on both axes.
name: hrp4-forward-30cm
kind: gait
sampling: {delta: 0.01, horizon: 100}
plan: {file: ../plans/lwc-hrp4/forward_30cm_steps.yaml}
disturbance:
  D: [0, 0.01, 0]
  time: discrete
  x: {lower: -0.12, upper: 0.12, generator: random, seed: 1}
  y: {lower: -0.12, upper: 0.12, generator: random, seed: 2}
