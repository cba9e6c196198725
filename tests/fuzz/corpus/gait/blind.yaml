z0: 0.7
x_star: -0.18
yc_d: 0.12
Ly_star: 0.7
Ly_minus: 0.75
Lx_d: 0.26
rho: 0.75
zs_max: 0.05
u_max: 250.0
lateral_law: capture
swing_profile: smooth
lateral_gain: 0.5
step_adaptation:
  enabled: true
  impact_window: 0.03
  zc_dot_min: -1.0
  zc_dot_max: 0.1
  xc_plus_min: -0.32
  xc_plus_max: -0.06
  step_width_max: 0.34
  min_step_advance: 0.2
  due_overshoot: 0.02
late_touchdown:
  enabled: true
  swing_reach: 0.05
  descent_slope: 1.5
  lift_from_foot: true
