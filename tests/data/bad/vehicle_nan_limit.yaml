name: v
limits: {max_step_m: .nan}
