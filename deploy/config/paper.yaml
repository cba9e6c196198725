# The paper's controller (Powell & Ames, Sec. IV and V-A) with only the documented sign
# corrections (docs/controller.md "Signs"): pivot sim --controller paper.yaml. It differs from
# controller.yaml (Pivot's default) in four ways: the lateral law [PA eq. 34] instead of LIP
# capture, the torque bounds at every step of the horizon (A_k = A_0, as the paper's simulation),
# exact Lie derivatives (the coefficients k(q, qd) move with the state, Sec. IV-C), and no step
# adaptation (the impact when L_y reaches L_y- [PA eq. 24] [PA eq. 25], x_c+ = x* [PA eq. 20]). The QP
# has only the paper's constraints: torque bounds and the momentum transfer [PA eq. 23], no
# contact constraints. docs/results.md compares the two.
gait:
  z0: 0.7            # nominal COM height [m]
  x_star: -0.18      # desired post-impact x_c [m]
  yc_d: 0.12         # y_c^d of [PA eq. 34] [m]
  Ly_star: 0.70      # desired post-impact L_y/m [m^2/s]
  Ly_minus: 0.75     # pre-impact L_y/m at foot strike [m^2/s]
  Lx_d: 0.26         # L_x^d/m of [PA eq. 34] [m^2/s]
  rho: 0.75          # [PA eq. 34] gain
  zs_max: 0.05       # swing foot apex [m]
  u_max: 250.0       # torque limit [N m]
  # [PA eq. 34] with its sign corrected so the step widens with |L_x-| (the printed sign is
  # lateral_law: paper_as_printed, which diverges: tests/sim/walking_test.cpp).
  lateral_law: paper
mpc:
  dt: 0.02           # Delta T of [PA eq. 32] [s]
  epsilon: 100       # I_eps = diag(eps, 1)
  r: 0.001           # R = r I
  max_horizon: 40    # cap on N = ceil(T / dT)
  slack_weight: 1.0e8  # softened equality [PA eq. 23]
  ipopt_max_iter: 50
  bounds: all_steps  # A_k = A_0(q), b_k = b_0(q, qd) at every k of the horizon (Sec. IV-E)
qp_period_ticks: 5   # QP at 200 Hz (the paper does not say), the torque law [PA eq. 31] every 1 ms
lie_derivatives: exact
contact:
  enabled: false     # the paper's QP has no contact constraints
  fz_min: 50.0
  friction: 0.6
