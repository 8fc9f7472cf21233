# The plant of the identification logs: the LQR tube walking straight_10 with h* = h = 0.8 m.
name: log-plant-h0.80
kind: gait
model: {com_height: 0.8}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
