map: {resolution_m: 0.5, size_cells: [20, 20, 10]}
floor: true
start_m: [1, 1, 0]
goal_m: [8, 8, 0]
planner:
  constraints: loose
