map: {resolution_m: 0.5, size_cells: [20, 20, 10]}
floor: true
start_m: [1, 1, 0]
goal_m: [8, 8, 0]
primitives:
  - stairs: {origin_m: [2, 2, 0], steps: 1000000000, step_height_m: 0.1, step_depth_m: 0.3, width_m: 1}
