name: v
body: {mass_kg: -30}
