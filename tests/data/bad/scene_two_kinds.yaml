map: {resolution_m: 0.5, size_cells: [20, 20, 10]}
floor: true
start_m: [1, 1, 0]
goal_m: [8, 8, 0]
primitives:
  - box: {center_m: [5, 5, 0.5], size_m: [1, 1, 1]}
    ramp: {origin_m: [2, 2, 0], length_m: 3, width_m: 2, height_m: 0.5}
