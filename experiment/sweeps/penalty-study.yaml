# The built-in sweep `groundstar sweep penalty-study -o DIR`: does the height penalty alpha
# change what the vehicles physically manage, and where does the planned step limit stop
# matching what they can climb? Three scenes made for ugv-small (the yard, and the paper's two
# layouts scaled so its low boxes are 0.031, 0.0625 and 0.094 m: under, at and over its limit),
# both UGVs, six alphas, and the step limit of each vehicle file (from `groundstar calibrate`:
# 95 % of what it climbs) at 70 %, 100 % and 130 %. 2 x (1 + 2 + 2) x 3 x 6 = 180 cases.
sweep: penalty-study
scenes: [yard, "paper-s1:small", "paper-s2:small"]
seeds: [1, 2]
vehicles: [ugv-small, ugv-large]
planner:
  alpha: [0, 0.5, 1, 2, 5, 10]
  max_step_scale: [0.7, 1, 1.3]
sim: true
