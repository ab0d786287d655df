# The built-in sweep `groundstar sweep penalty-soft -o DIR`: does the paper's height penalty,
# alone (soft constraints), keep routes physically traversable, and which alpha does it take
# for each vehicle? The paper's layouts scaled to each UGV (seeds 1-5: low boxes under and
# over each one's step), the yard, and a set of steps and stairs across both vehicles' limits,
# both UGVs, alpha over a wide log range, soft constraints against soft+hard (the same penalty
# over ground that keeps every limit). Each vehicle's physical step comes from calibrate.
# (2 x 5 x 2 + 2 + 5 x 2) x 11 x 2 = 704 cases.
sweep: penalty-soft
scenes:
  - {scene: "paper-s1:small", vehicles: [ugv-small]}
  - {scene: "paper-s2:small", vehicles: [ugv-small]}
  - {scene: "paper-s1:large", vehicles: [ugv-large]}
  - {scene: "paper-s2:large", vehicles: [ugv-large]}
  - yard
  - "step:0.05"
  - "step:0.12"
  - "step:0.2"
  - "stairs:0.08"
  - "stairs:0.15"
seeds: [1, 2, 3, 4, 5]
vehicles: [ugv-small, ugv-large]
planner:
  constraints: [soft, soft+hard]
  alpha: [0, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50]
calibrate: true
sim: true
