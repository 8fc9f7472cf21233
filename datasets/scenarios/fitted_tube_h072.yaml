# From a log to a checked tube (issue 11): the model and the tube's bounds come from
# `tubempc fit datasets/logs/h072_noise1mm_no_velocity.csv -o datasets/logs/bounds_h072_no_velocity.yaml`
# (included below: the fitted h_CoM, the omega interval as tube.omega_error, the equivalent push
# per axis); the plant is the true one of the log (h* = 0.72 m). `tubempc run` checks the true
# ZMP against the true support polygon.
name: fitted-tube-h0.72
kind: gait
include: ../logs/bounds_h072_no_velocity.yaml
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
plant: {com_height: 0.72}
