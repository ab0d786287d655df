# 65536 x 4096 columns at 0.1 m: 2^28, the most columns a map may have; its surface index
# needs 3 GiB, so under --memory-limit 1G it is refused before any allocation.
map: {resolution_m: 0.1, size_cells: [65536, 4096, 100]}
floor: true
start_m: [1, 1, 0.1]
goal_m: [5, 5, 0.1]
