extent: {x: [-1, 3], y: [-1, 1]}
resolution: 0.05
features:
  - slope: {from_x: 0.5, to_x: 2, angle_deg: 8}
  - step: {x: 1, height: 0.05}
  - rough: {from_x: 1, to_x: 3, amplitude: 0.02, wavelength: 0.3, seed: 4}
  - friction: {from_x: 0, to_x: 1, y: [-0.5, 0.5], mu: 0.3}
