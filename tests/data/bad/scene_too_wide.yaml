map: {resolution_m: 0.1, size_cells: [200000, 10, 10]}
floor: true
start_m: [1, 0.5, 0]
goal_m: [8, 0.5, 0]
