# The default controller (controller.yaml) for ground it is not told of (docs/terrain.md,
# docs/controller.md "Blind walking"): late touchdown, and the QP's friction at the least the
# robot may meet (0.3). Not the default yet: with it in the default, Faults.StandbyLaneSurvivesEveryStageFault
# damped in events where both lanes were late at once (2026-12-23; issue 21) - but the next fresh-clone CI,
# with the default back as before, damped there too: the cause is not established.
# Momenta per unit mass.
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
  # zc_dot_max]. Every bound holds on the nominal orbit, which it leaves unchanged.
  step_adaptation:
    enabled: true
    impact_window: 0.03    # [m]
    zc_dot_min: -1.0       # [m/s]
    zc_dot_max: 0.1        # [m/s]
    xc_plus_min: -0.32     # [m]
    xc_plus_max: -0.06     # [m]
    step_width_max: 0.34   # [m]
    min_step_advance: 0.2  # x_c- - x_c+ of the step, at least [m]
    due_overshoot: 0.02    # a step due now: its swing ends this far behind x_c [m]
  # Late touchdown (docs/controller.md "Blind walking"): the foot not down where the plan ends its
  # trajectories (a step down, a downhill slope; the controller is never told the terrain): the
  # swing foot stops reaching forward within swing_reach of x_c and keeps going down at the rate
  # it was landing with. Off: the paper's polynomials go on.
  late_touchdown:
    enabled: true
    swing_reach: 0.05      # [m]
    descent_slope: 1.5     # the swing foot goes down at least this fast per unit of x_c [m/m]
    # z_s^d from the trailing foot's height when it starts above the stance foot (a step down, a
    # downhill slope), not pressed down to the stance level (docs/controller.md "Blind walking"):
    # on ODE the slip down the 5 cm steps 5.6 -> 3.2 m in 100 steps; on MuJoCo 8 -> 57 steps down them.
    lift_from_foot: true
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
  friction: 0.3      # friction pyramid used by the QP: the least the robot may meet, blind (terrain.yaml's patches go
                     #   to 0.3; the plant's default is 0.7). 0.6 walked 5 steps onto mu 0.3; push envelope 17.5 (min) and 25 of 32 cells
                     #   >= 30 N s at 0.3 against 17.8 and 25 at 0.6 (docs/results.md)
  torsional_friction: 0.045  # |yaw moment about the blocked axis| <= this x f_z [m]: what a foot's patch holds (the plant's
                            #   0.7 x (2/3) x 0.1 m = 0.047); 0: off, the pin's yaw moment unbounded (a frictional foot then spins:
                            #   MuJoCo falls within 2 steps). Rows dropped when infeasible (counted: qp_yaw_limit_dropped)
