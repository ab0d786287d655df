# An L-shaped passage 1.4 m wide: ugv-large's disc (0.65 m) fits it, its 1.5 x 1.2 m outline
# drives each leg but cannot turn in place at the corner (a 0.96 m circle), and there is no
# other way. The plan is refused with where.
name: too-narrow-slot
map: {resolution_m: 0.05, size_cells: [160, 160, 30], origin_m: [0, 0, 0]}
floor: true
primitives:
  - box: {min_m: [0, 0, 0], max_m: [8, 1.0, 1]}
  - box: {min_m: [0, 2.4, 0], max_m: [4.2, 8, 1]}
  - box: {min_m: [5.6, 1.0, 0], max_m: [8, 8, 1]}
start_m: [0.8, 1.7, 0]
goal_m: [4.9, 6.3, 0]
vehicle: ugv-large
