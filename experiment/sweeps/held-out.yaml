# The built-in sweep `groundstar sweep held-out -o DIR`: the penalty study's paper layouts on
# seeds it was never tuned on (3-18), both UGVs, alpha 1, each vehicle's calibrated step limit
# and 130 % of it. It checks that what the study found (every planned mission reaches the
# goal, no planned climb fails) carries over to other worlds. 2 x 16 x 2 x 2 = 128 cases.
sweep: held-out
scenes: ["paper-s1:small", "paper-s2:small"]
seeds: [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18]
vehicles: [ugv-small, ugv-large]
planner:
  alpha: [1]
  max_step_scale: [1, 1.3]
sim: true
