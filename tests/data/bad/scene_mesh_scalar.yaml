map: {resolution_m: 0.25}
floor: true
meshes: [3]
