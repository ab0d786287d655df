map: {resolution_m: 0.25, margin_m: 1}
floor: true
primitives:
  - bo, 0, 0]
meshes: [3,, 0]
