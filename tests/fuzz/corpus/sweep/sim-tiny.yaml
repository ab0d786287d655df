# Plan and simulate: the 5 cm step with ugv-small, planned with two step limits and two alphas.
sweep: sim-tiny
scenes: ["step:0.05"]
vehicles: [ugv-small]
planner:
  alpha: [0, 5]
  max_step_m: [0.06, 0.084]
sim: true
