# Six plan-only cases on the small calibration scenes (the tests' sweep: fast).
sweep: tiny
scenes: [step:0.05, step:0.1]
vehicles: [ugv-small]
planner:
  alpha: [0, 1, 5]
sim: false
