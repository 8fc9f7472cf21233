# The default robot loop (tubempc run, robot-report, bench_robot; reports/robot): JVRC-1 in MuJoCo
# with the whole-body controller's stabiliser and the MPC on the measured robot (docs/ROBOT.md
# "The stabiliser", "The defaults"), walking the standard straight_10 under the Section 3 LQR tube.
# It is jvrc1_open_loop.yaml, the loop before issue 32, with the plant line changed:
#  - plant.command_correction: 0.3, the MPCs' CoM position and velocity an estimate corrected
#    towards the raw measurement by 0.3 per 10 ms sample (a time constant of 0.028 s; their ZMP
#    the commanded one). 0.1 (0.095 s) loses the tracking IS-MPCs' curved_15/20cm_steps, 0.02
#    diverges in the start stand; the raw measurement (1) also walks, but its first sample moves
#    the CoM target by the settled robot's 3.8 mm lateral offset from the reference's start at once
#    and the feet leave the floor for 30 ms (docs/ROBOT.md "The kappa sweep on the committed loop",
#    "A hop at the start");
#  - plant.stabiliser: the ZMP admittance of the CoM target, K = 50 1/s^2, bandwidth 2 rad/s;
#  - plant.start_stand: 2.5, the plan's initial double support lengthened to 2.5 s, so that the
#    walk starts from rest (with straight_10's 0.6 s the measured-state loop falls near 1.4 s) and
#    the first weight shift is slow enough for the CoM to follow it on every HRP-4 plan (at 1.5 s
#    curved_15cm_steps diverges at 1.68 s: the double support's ZMP box moves from the right
#    sole to the left one faster than the CoM, leaves it behind and the CoM falls outward);
#  - plant.landing_from_stance: each swing's goal corrected by the stance foot's measured position
#    error, so that a stance foot's creep does not carry into the next landing (without it the
#    feet of turning_12 drift to 1.15 cm off by its last steps; docs/ROBOT.md "Where the feet land").
name: jvrc1-stabilised
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
formulation: lqr-tube
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
# The tube of the restricted formulations: the paper's Section 3 bound (eq. 19). The robot does
# not draw it (its disturbance is its own: tubempc run writes the LIP's residuals).
disturbance:
  D: [0, 0.01, 0]
  time: discrete
  x: {lower: -0.12, upper: 0.12}
  y: {lower: -0.12, upper: 0.12}
plant: {kind: mujoco, robot: ../robots/jvrc1/robot.yaml, com_height: 0.8, command_correction: 0.3, stabiliser: {zmp_gain: 50, bandwidth: 2}, start_stand: 2.5, landing_from_stance: true}
# The compensated formulations (DESIGN §9): the default observer on the measured state, a
# tube W~ that assumes the disturbance changes by at most 0.001 per sample, as in the paper
# scenarios (the robot's own W~, identified from its log, is in reports/robot/fit.md), and a
# disturbance model that decays with a time constant of 0.5 s (docs/ROBOT.md "A disturbance model
# that decays"): held over the horizon instead, the estimate of the whole-body controller's
# tracking lag and the compensation form a loop that oscillates in the stand after the last step,
# and forward_25/35/40cm_steps and koopa_50cm_steps fall. With the 0.028 s estimate a decay of 1 s
# (about one step) loses 8 or 9 of the 25 HRP-4 plans: the faster the estimate, the more of the servo's
# and the stabiliser's motion the observer reads as disturbance; 0.15 s loses forward_40cm_steps.
observer: {rate_bound: 0.001, decay_time: 0.5}
