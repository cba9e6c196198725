# The ALIP foot-placement baseline (docs/controller.md "ALIP baseline"): Gong & Grizzle's
# one-step-ahead prediction of the angular momentum about the contact point, written from the
# published equations, behind the same outputs, feedback linearization and torque-bounded QP as
# Pivot's default (controller.yaml): pivot sim --controller alip_footstep.yaml. It differs from the
# default only in its step planner: the step lasts a fixed time, z_c_dot- = 0 (the impact keeps the
# momentum: no momentum transfer [PA eq. 23]), and the foot goes where the predicted momentum
# reaches the symmetric orbit's after one more step. Momenta per unit mass.
gait:
  z0: 0.7            # nominal COM height [m]
  x_star: -0.18      # desired post-impact x_c [m]
  yc_d: 0.12         # y_c^d of [PA eq. 34] [m]
  Ly_star: 0.70      # desired post-impact L_y/m [m^2/s]
  Ly_minus: 0.75     # pre-impact L_y/m at foot strike [m^2/s]
  Lx_d: 0.26         # L_x^d/m of [PA eq. 34] [m^2/s] (lateral_law: paper)
  rho: 0.75          # [PA eq. 34] gain (lateral_law: paper)
  zs_max: 0.05       # swing foot apex [m]
  u_max: 250.0       # torque limit [N m]
  lateral_law: capture   # unused: alip_footstep places the foot laterally too
  alip_footstep:
    enabled: true
    step_time: 0.35        # [s]; 0: the nominal orbit's, (x*, L_y*) to L_y- on the LIP (0.463 s; 2 of 3 perturbed starts fell)
    xc_plus_min: -0.32     # [m]
    xc_plus_max: -0.06     # [m]
    step_width_max: 0.34   # y_s- at most [m]
    due_overshoot: 0.02    # a step past its time: its swing ends this far behind x_c [m]
mpc:
  dt: 0.02           # Delta T of [PA eq. 32] [s]
  epsilon: 100       # I_eps = diag(eps, 1): position errors weighted by eps
  r: 0.001           # R = r I
  max_horizon: 40    # cap on N = ceil(T / dT)
  slack_weight: 1.0e8  # softened equality [PA eq. 23]
  ipopt_max_iter: 50
  # Where the torque and contact inequalities hold: 'first_step' (k = 0, where the input is
  # applied; the QP reduces exactly to 6 variables, solved in microseconds) or 'all_steps'
  # (the paper: A_k = A_0 at every k; the coupled QP by Ipopt, ~30 ms). docs/results.md
  # compares them; 'first_step' is what makes the real-time stack possible.
  bounds: first_step
qp_period_ticks: 5   # QP at 200 Hz; the torque law [PA eq. 31] runs every 1 ms tick
# Lie derivatives of the outputs [PA eq. 19]: 'frozen' holds the planner's coefficients for the tick
# (what the distributed planner publishes); 'exact' differentiates through k(q, qd) as well.
lie_derivatives: frozen
contact:             # the point foot's unilateral contact and friction as QP constraints
  enabled: true
  fz_min: 50.0       # keep at least this normal force [N]
  friction: 0.6      # friction pyramid used by the QP (the plant's coefficient is 0.7; blind.yaml: 0.3)
  torsional_friction: 0.045  # |yaw moment about the blocked axis| <= this x f_z [m]: what a foot's patch holds (the plant's
                            #   0.7 x (2/3) x 0.1 m = 0.047); 0: off, the pin's yaw moment unbounded (a frictional foot then spins:
                            #   MuJoCo falls within 2 steps). Rows dropped when infeasible (counted: qp_yaw_limit_dropped)
