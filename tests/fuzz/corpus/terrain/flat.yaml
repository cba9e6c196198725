# The ground both plants simulate (docs/terrain.md). The controller and the estimator never read
# it: the robot walks blind. Flat and uniform (plant.yaml's friction_coefficient) unless features
# say otherwise; deploy/config/terrain/ holds the test grounds (pivot sim --terrain FILE).
#
# features:                                  # summed heights; the last friction patch holding a point wins
#   - slope: {from_x: 2, angle_deg: 10}      #   rises at 10 deg from x = 2 m (optional to_x: level again after it)
#   - step: {x: 3, height: 0.05}             #   +5 cm for x >= 3 m
#   - rough: {from_x: 2, to_x: 40, amplitude: 0.02, wavelength: 0.3, seed: 1}   # seeded relief within +-2 cm
#   - friction: {from_x: 2, to_x: 40, y: [-1, 1], mu: 0.3}                     # mu instead of plant.yaml's
# extent: {x: [-2, 60], y: [-3, 3]}          # the height field's region (height features only): beyond it, no ground
# resolution: 0.02                           # the height field's sample spacing [m]
features: []
