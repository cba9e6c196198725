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
alip_footstep:
  enabled: true
  step_time: 0.35
  xc_plus_min: -0.32
  xc_plus_max: -0.06
  step_width_max: 0.34
  due_overshoot: 0.02
