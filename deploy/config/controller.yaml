# The walking controller (common/controller), Powell & Ames Sec. V-A. Momenta per unit mass.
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
  # Lateral foot placement: 'paper' is [PA eq. 34] (sign-corrected: the step widens with |L_x-|),
  # 'paper_as_printed' its printed sign (diverges); 'capture' places the foot on a symmetric
  # lateral LIP orbit with the width regulated to yc_d (docs/controller.md). With this robot and
  # the options below, [PA eq. 34] walks a stable orbit (max|lambda| 0.60) but 2 of the 5
  # perturbed starts of the walking test fall; 'capture' converges from all of them.
  # deploy/config/paper.yaml is the paper's controller as a whole.
  lateral_law: capture
  lateral_gain: 0.5  # width regulation of the capture law [m/s]
  # Step adaptation from the momentum LIP (docs/controller.md "Step adaptation"): off the nominal
  # orbit, the impact stays within impact_window of the nominal x_c-, the step ends early when the
  # lateral placement would be wider than step_width_max, and x_c+ goes where the next
  # step has the nominal orbit's energy, with z_c_dot- of [PA eq. 16] held to [zc_dot_min,
  # zc_dot_max]. Pushed back so far that the LIP turns the COM back before the window, the step
  # is due at once with the foot behind the COM (a step behind, catch_offset). Every bound holds on
  # the nominal orbit, which it leaves unchanged.
  step_adaptation:
    enabled: true
    impact_window: 0.03    # [m]
    zc_dot_min: -1.0       # [m/s]
    zc_dot_max: 0.1        # [m/s]
    xc_plus_min: -0.32     # [m]
    xc_plus_max: -0.06     # [m]
    step_width_max: 0.34   # [m]
    step_cross_max: 0.3    # a crossing step (y_s- < 0: in front of the stance leg) past -0.3 m ends early too [m]
    land_on_bound: true    # a step a bound ends lands on it: y_s- held at 0.34 (or -0.3), not chasing the COM outward
    min_step_advance: 0.2  # x_c- - x_c+ of a step the width bound ends, at least [m] ...
    min_step_time: 0.15    # ... or this long after its start, if sooner; older than this, at once [s]
    low_energy_margin: 0.5 # below the nominal energy: x_c+ = -0.5 l_y+ / sqrt(g z0), the COM passes the next foot
    catch_offset: 0.06     # the LIP turns the COM back short of the window: a step behind, due now, 6 cm behind the COM [m]
    due_overshoot: 0.02    # a step due now: its swing ends this far behind x_c [m]
    due_on_target: true    # a step ended early and due now: x_s^d = x_c - x_c+, y_s^d = y_s- (its targets as they move), not the lines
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
