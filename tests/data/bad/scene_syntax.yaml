map: {resolution_m: 0.5
floor: [true
