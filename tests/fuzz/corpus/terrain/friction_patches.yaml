# Friction patches across the path, mu from 0.3 to 1.0: 4 m of each, from x = 1.5 m, repeated.
features:
  - friction: {from_x: 1.5, to_x: 5.5, mu: 0.3}
  - friction: {from_x: 5.5, to_x: 9.5, mu: 1.0}
  - friction: {from_x: 9.5, to_x: 13.5, mu: 0.4}
  - friction: {from_x: 13.5, to_x: 17.5, mu: 0.8}
  - friction: {from_x: 17.5, to_x: 21.5, mu: 0.3}
  - friction: {from_x: 21.5, to_x: 25.5, mu: 0.5}
  - friction: {from_x: 25.5, to_x: 29.5, mu: 0.3}
  - friction: {from_x: 29.5, to_x: 33.5, mu: 1.0}
  - friction: {from_x: 33.5, to_x: 60.0, mu: 0.3}
