scenes: [yard]
planner: {alpha: [0, -1]}
