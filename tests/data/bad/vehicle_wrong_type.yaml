name: v
wheels: {radius_m: big}
