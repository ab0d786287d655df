# The robot of the paper's scenarios (0.5 m cells): a legged-robot-sized body.
name: paper-robot
description: "Legged robot of the paper's 0.5 m-cell scenes: climbs up to 3 cells, needs 2 cells of headroom"
drive: legged
body: {length_m: 1.0, width_m: 0.8, height_m: 0.9, mass_kg: 60, ground_clearance_m: 0.3}
# No wheels/motors sections: it walks; the planner only uses body and limits.
limits:
  max_step_m: 1.5      # 3 cells of 0.5 m
  max_slope_deg: 35
  clearance_m: 1.0     # body height plus a little, 2 cells of 0.5 m
  footprint_radius_m: 0  # a point, as the paper plans
