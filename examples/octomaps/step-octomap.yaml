# The 5 cm step (the built-in step:0.05) as an OctoMap: step-0.05.bt was written by
#   groundstar export step:0.05 --resolution 0.05 -o step-0.05.bt
# (its voxelisation at 5 cm, the floor a layer of occupied cells under the map; octovis,
# MoveIt and octomap_server read it). Plan and drive it:
#   groundstar sim examples/octomaps/step-octomap.yaml
name: step-octomap
map:
  resolution_m: 0.05         # the tree's: each cell one of its leaves
meshes:
  - file: step-0.05.bt
    unknown: occupied        # what no sensor saw is solid (the default, for a ground robot)
start_m: [0.775, 1.025, 0.0]
goal_m: [4.525, 1.025, 0.05]
vehicle: ugv-small
