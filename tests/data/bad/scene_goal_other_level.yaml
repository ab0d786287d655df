map: {resolution_m: 0.5, size_cells: [20, 20, 10]}
floor: true
primitives:
  - box: {min_m: [6, 6, 0], max_m: [10, 10, 3]}
start_m: [1, 1, 0]
goal_m: [8, 8, 3]
vehicle: ugv-small
