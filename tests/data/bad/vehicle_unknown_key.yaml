name: v
turbo: true
