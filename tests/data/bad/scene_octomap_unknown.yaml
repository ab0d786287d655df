map: {resolution_m: 0.1}
meshes:
  - {file: octomap_good.bt, unknown: maybe}
