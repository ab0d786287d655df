# 65536 x 65536 columns: one level's surface index alone would need 48 GiB. --planner octree
# is refused before any allocation, within a second; the default plans it coarse-to-fine.
map: {resolution_m: 0.1, size_cells: [65536, 65536, 100]}
floor: true
start_m: [1, 1, 0.1]
goal_m: [5, 5, 0.1]
