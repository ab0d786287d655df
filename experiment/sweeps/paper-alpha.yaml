# The built-in sweep `groundstar sweep paper-alpha -o DIR`: which alpha Table 1's paper
# settings use (`groundstar bench paper`). The paper's two scenarios on seeds 1-12, both
# planners with the paper's settings (soft constraints, Manhattan heuristic, 26-probe
# neighbours, priority penalty), alpha over a wide range, planned only: an alpha qualifies
# when no route of either planner climbs a box above the paper robot's 3-cell step (S1's
# boxes are all tall, S2's barrier has low plugs). 2 x 12 x 2 x 10 = 480 cases.
sweep: paper-alpha
scenes: [paper-s1, paper-s2]
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]
planner:
  planner: [grid, octree]
  constraints: [soft]
  heuristic: [manhattan]
  neighbors: [paper]
  alpha: [0, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50]
sim: false
