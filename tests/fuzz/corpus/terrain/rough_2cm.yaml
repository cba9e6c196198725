# Seeded rough ground within +-2 cm (wavelength 0.4 m) from x = 1.5 m to 60 m.
features:
  - rough: {from_x: 1.5, to_x: 60, amplitude: 0.02, wavelength: 0.4, seed: 1}
