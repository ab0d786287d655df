map: {resolution_m: 0.5, size_cells: [20, 20, 10]}
floor: true
primitives:
  - box: {min_m: [0, 0, 0], max_m: [6, 6, 4]}
start_m: [3, 3, 1]
goal_m: [8, 8, 0]
