scenes:
  - {scene: yard, start_m: [1, 1]}
