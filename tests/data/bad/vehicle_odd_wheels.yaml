name: v
wheels: {count: 3}
