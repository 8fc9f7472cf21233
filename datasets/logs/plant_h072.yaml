# The plant of the identification logs: the LQR tube walking straight_10 (no disturbance) on a
# plant whose CoM is at h* = 0.72 m (the model's 0.8 m; omega_scale = sqrt(0.8 / 0.72)).
name: log-plant-h0.72
kind: gait
model: {com_height: 0.8}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
plant: {com_height: 0.72}
