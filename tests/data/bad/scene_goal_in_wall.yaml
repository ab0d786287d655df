map: {resolution_m: 0.5, size_cells: [20, 20, 10]}
floor: true
primitives:
  - box: {min_m: [5, 5, 0], max_m: [10, 10, 4]}
start_m: [1, 1, 0]
goal_m: [8, 8, 2]
