# Downhill at 10 deg from x = 1.5 m, for 100 steps (~40 m).
features:
  - slope: {from_x: 1.5, angle_deg: -10}
