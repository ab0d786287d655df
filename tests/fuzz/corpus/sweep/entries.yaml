sweep: entries
scenes:
  - {scene: "step:0.05", start_m: [0.75, 1, 0], goal_m: [4.5, 1, 0.05]}
  - "paper-s2:small"
  - yard
seeds: [1, 2]
vehicles: [ugv-small, ugv-large]
planner:
  planner: [grid, octree]
  alpha: [0, 0.5]
  max_step_scale: [0.7, 1.3]
  heuristic: [euclidean, manhattan]
  neighbors: [complete]
sim: false
