# One good scene and one scene file (relative to this file) that fails to load at run time.
sweep: with-errors
scenes: [step:0.05, broken-scene.yaml]
vehicles: [ugv-small]
sim: false
