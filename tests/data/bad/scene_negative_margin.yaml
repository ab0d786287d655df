map: {resolution_m: 0.5, margin_m: -1}
floor: true
start_m: [1, 1, 0]
goal_m: [8, 8, 0]
primitives:
  - box: {center_m: [5, 5, 0.5], size_m: [1, 1, 1]}
