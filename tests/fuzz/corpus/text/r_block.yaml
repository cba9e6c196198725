items:
  - id: 1
    tag: abc
    path: [{x: 1, y: 2, z: 3}]
    cmd: PAUSE
opts: {a: -7, note: hi, scale: 0.5}
big: -9000000000
small: 65535
