# A 5 cm step down every 2 m from x = 1.5 m (20 steps over the walk's 40 m), unknown to the controller.
extent: {x: [-2, 60], y: [-3, 3]}
features:
  - step: {x: 1.5, height: -0.05}
  - step: {x: 3.5, height: -0.05}
  - step: {x: 5.5, height: -0.05}
  - step: {x: 7.5, height: -0.05}
  - step: {x: 9.5, height: -0.05}
  - step: {x: 11.5, height: -0.05}
  - step: {x: 13.5, height: -0.05}
  - step: {x: 15.5, height: -0.05}
  - step: {x: 17.5, height: -0.05}
  - step: {x: 19.5, height: -0.05}
  - step: {x: 21.5, height: -0.05}
  - step: {x: 23.5, height: -0.05}
  - step: {x: 25.5, height: -0.05}
  - step: {x: 27.5, height: -0.05}
  - step: {x: 29.5, height: -0.05}
  - step: {x: 31.5, height: -0.05}
  - step: {x: 33.5, height: -0.05}
  - step: {x: 35.5, height: -0.05}
  - step: {x: 37.5, height: -0.05}
  - step: {x: 39.5, height: -0.05}
