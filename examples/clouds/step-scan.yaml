# The 5 cm step (the built-in step:0.05) as a scan: step-0.05.pcd was written by
#   groundstar export step:0.05 -o step-0.05.pcd --points-per-m2 2000 --noise-m 0.002 --scan-seed 7
# (5 points per 5 cm cell, 2 mm of noise). Plan and drive it:
#   groundstar sim examples/clouds/step-scan.yaml
name: step-scan
map:
  resolution_m: 0.05
meshes:
  - file: step-0.05.pcd
    fill: below              # a scan is a shell: the ground under each surface is solid
    height_tolerance_m: 0.005  # 2.5 sigma of the noise: a surface on a cell face stays one level
    min_points: 1            # a cell needs this many points (raise it for stray returns)
start_m: [0.775, 1.025, 0.0]
goal_m: [4.525, 1.025, 0.05]
vehicle: ugv-small
