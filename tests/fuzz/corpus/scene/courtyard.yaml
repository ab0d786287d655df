name: c
map: {resolution_m: 0.5, size_cells: [20, 20, 10]}
floor: true
primitives:
  - box: {min_m: [2, 0, 0], max_m: [2.3, 8, 0.05]}
  - box: {center_m: [5, 5, 0.5], size_m: [1, 1, 1], yaw_deg: 30}
  - ramp: {origin_m: [7, 1, 0], length_m: 1.5, width_m: 1, height_m: 0.3}
  - stairs: {origin_m: [5, 7, 0], steps: 3, step_height_m: 0.2, step_depth_m: 0.3, width_m: 1}
start_m: [0.5, 4, 0]
goal_m: [9.5, 1.5, 0]
vehicle: ugv-small
planner: {alpha: 1.0, heuristic: euclidean}
sim: {cruise_speed_m_s: 1.0}
