body: {length_m: 0.6}
