# The demo sweep of the README: the yard and the 5 cm step for ugv-small at three alphas,
# planned and driven (6 cases, about a second on two cores).
sweep: yard-alpha
scenes: [yard, "step:0.05"]
vehicles: [ugv-small]
planner:
  alpha: [0, 1, 5]
sim: true
