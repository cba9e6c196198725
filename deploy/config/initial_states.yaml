# Named initial states of the plant. Either q and qd directly (stance frame, radians), or
# post-impact targets solved for (q, qd) with Ipopt at load time (docs/robot.md).
states:
  # Post-impact state on the paper's gait (Sec. V-A): x_c = -0.18 m, y_c = +0.10 m (right
  # stance, y to the left), z_c = 0.70 m, L_y/m = 0.70, L_x/m = 0.18 m^2/s, torso upright,
  # the previous stance foot on the ground one step behind and just lifting.
  walking:
    stance: right
    post_impact:
      com: [-0.18, 0.10, 0.70]
      momentum_per_mass: [0.18, 0.70]
      com_vertical_velocity: 0.0
      swing_foot: [-0.39, 0.21, 0.0]
      swing_foot_velocity: [0.0, 0.0, 0.1]
      guess: [0.0, -0.25, -0.3, 0.55, 0.0, 0.0, 0.3, 0.2]
  walking_left:
    stance: left
    post_impact:
      com: [-0.18, 0.10, 0.70]
      momentum_per_mass: [0.18, 0.70]
      com_vertical_velocity: 0.0
      swing_foot: [-0.39, 0.21, 0.0]
      swing_foot_velocity: [0.0, 0.0, 0.1]
      guess: [0.0, -0.25, -0.3, 0.55, 0.0, 0.0, 0.3, 0.2]
  # Upright on straight legs, at rest (an unstable equilibrium on the point foot).
  upright:
    stance: right
    q: [0, 0, 0, 0, 0, 0, 0, 0]
    qd: [0, 0, 0, 0, 0, 0, 0, 0]
  # Crouched, swing foot 5 cm above the ground, at rest: used by tests.
  crouched:
    stance: right
    q: [0.0, 0.15, -0.5, 0.35, 0.0, 0.0, 0.2, 0.4]
    qd: [0, 0, 0, 0, 0, 0, 0, 0]
