map: {resolution_m: 0.25, margin_m: 1}
floor: true
primitives:
  - box: {center_m: [1, 1, 0.5], size_m: [1, 2, 1]}
start_m: [0, 0, 0]
goal_m: [3, 3, 0]
