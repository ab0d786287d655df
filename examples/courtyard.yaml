# A small courtyard for ugv-small: a curb it can climb, a ramp, stairs too tall for it, and
# crates (a mesh file) it must drive around.
#   groundstar plan examples/courtyard.yaml --json out/courtyard.json
name: courtyard
map:
  resolution_m: 0.05
  size_cells: [200, 160, 40]   # 10 m x 8 m x 2 m
floor: true
meshes:
  - file: meshes/crate.obj      # a unit cube, scaled into a 0.8 m crate
    scale: 0.8
    translation_m: [4.0, 2.5, 0]
  - file: meshes/crate.obj
    scale: [0.6, 2.0, 0.9]
    translation_m: [6.5, 4.5, 0]
primitives:
  - box: {min_m: [2.0, 0.0, 0.0], max_m: [2.3, 8.0, 0.05]}        # a 5 cm curb across the yard
  - ramp: {origin_m: [7.6, 1.5, 0], length_m: 1.5, width_m: 1.0, height_m: 0.3}
  - box: {min_m: [9.1, 1.0, 0], max_m: [10.0, 2.0, 0.3]}         # the ramp's landing
  - stairs: {origin_m: [5.0, 7.0, 0], steps: 3, step_height_m: 0.2, step_depth_m: 0.3, width_m: 1.0}
start_m: [0.5, 4.0, 0]
goal_m: [9.5, 1.5, 0.3]         # on the landing: up the ramp, not the stairs
vehicle: ugv-small
planner: {alpha: 1.0, heuristic: euclidean}
