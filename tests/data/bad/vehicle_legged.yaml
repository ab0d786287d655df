name: walker
drive: legged
limits: {max_step_m: 0.2, max_slope_deg: 30, clearance_m: 0.4}
