# Paper Section 2.3 (after Chisci et al. 2001): the restricted-constraint MPC example.
# The paper gives no x0: x0 = [1.0, -0.5] is ours. From it the nominal MPC (no restriction)
# drives y below its lower bound 0.05 under the disturbance (Figure 1), while the restricted
# MPC keeps y in [0.05, 2] (Figure 2). Y excludes the origin, so the terminal tail is off,
# as in the paper (constraints over the horizon only).
name: paper-section-2.3
system:
  A: [[1.1, 1], [0, 1.3]]
  B: [[1], [1]]
  C: [[1, 0]]
  D: [[1, 0], [0, 1]]
  time: discrete
constraints:
  output: {lower: [0.05], upper: [2]}
  input: {lower: [-1], upper: [1]}
disturbance: {lower: [-0.2, -0.2], upper: [0.2, 0.2]}
lqr: {Q: [[1, 0], [0, 1]], R: [[0.01]]}
mpc: {horizon: 20, restriction: true, terminal: false, rinf_epsilon: 1.0e-6}
simulation: {x0: [1.0, -0.5], steps: 100, disturbance: random, seed: 1}
