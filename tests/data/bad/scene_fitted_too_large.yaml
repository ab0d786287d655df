map: {resolution_m: 0.000001}
floor: true
primitives:
  - box: {center_m: [5, 5, 0.5], size_m: [1, 1, 1]}
start_m: [1, 1, 0]
goal_m: [8, 8, 0]
