# Paper Section 4.2: IS-MPC (no pre-stabiliser, the stability equality) restricted by the
# reachable sets of the open-loop LIP, with the paper's hold rule. D = [0; 1; 1] in continuous
# time (eq. 18), |w| <= 0.133 (the paper's). The ZMP row of the open-loop A is [0 0 1], so
# h_{R_n}(C') = n delta wbar and the restricted box of width 2 a is non-empty exactly for
# n <= h = floor(a / (delta wbar)): the paper's "sets exist for the first 30 predictions"
# holds for a = 0.04 m at delta = 0.01 (h_CoM plays no part). Hence the sole here: 0.224 x 0.08 m
# (lateral half-width 0.04). Psi = 10, beta = 0 (the paper's cost), anticipative tail.
name: paper-section-4.2
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10, sole: {half_length: 0.112, half_width: 0.04}}
formulation: restricted-is-mpc   # a key of `tubempc --help`
is_mpc: {input_weight: 10, zmp_tracking_weight: 0, tail: anticipative}
disturbance:
  D: [0, 1, 1]
  time: continuous
  x: {lower: -0.133, upper: 0.133, generator: constant, vertex: 1}
  y: {lower: -0.133, upper: 0.133, generator: constant, vertex: 1}
# The compensated formulations (DESIGN §9): the default observer, and a tube W~ that assumes the
# disturbance changes by at most 0.001 per sample (0.1 per second, in the units of w); the
# generators that break the assumption (flip, random, adversarial) show what it costs.
observer: {rate_bound: 0.001}
