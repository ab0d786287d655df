map: {resolution_m: 0.01, size_cells: [100000, 100000, 10000]}
floor: true
start_m: [1, 1, 0]
goal_m: [8, 8, 0]
