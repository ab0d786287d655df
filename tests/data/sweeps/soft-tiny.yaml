# The paper's soft constraint against soft+hard on a 0.15 m step across the whole map, which
# ugv-small (0.084 m limit, 0.089 m physical) cannot climb: soft plans climb it at any alpha
# and physics fails them; soft+hard finds no path. ugv-large is in the sweep, not on this
# scene. Each vehicle's physical step is measured once.
sweep: soft-tiny
scenes:
  - {scene: "step:0.15", vehicles: [ugv-small]}
vehicles: [ugv-small, ugv-large]
planner:
  constraints: [soft, soft+hard]
  alpha: [0, 50]
calibrate: true
sim: true
