# 65536 x 65536 columns: the surface index alone would need 48 GiB. Refused before any
# allocation, within a second.
map: {resolution_m: 0.1, size_cells: [65536, 65536, 100]}
floor: true
start_m: [1, 1, 0.1]
goal_m: [5, 5, 0.1]
