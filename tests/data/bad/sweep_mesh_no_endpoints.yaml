scenes: [empty.obj]
sim: false
