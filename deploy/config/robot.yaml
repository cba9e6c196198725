# The five-link biped of Powell & Ames (67.7 kg). docs/robot.md explains every value.
# No public source gives the paper's exact numbers; these are the project's chosen values.
torso:
  mass: 40.0              # [kg]
  box: [0.30, 0.20, 0.50] # depth (x), width (y), height (z) [m]; inertia of a uniform box
  com_height: 0.20        # torso COM above the hip midpoint [m]
hip_half_width: 0.10      # hips at +-0.10 m along the torso's y axis [m]
femur:
  mass: 8.0
  length: 0.40            # hip to knee [m]
  com: 0.15               # COM below the hip [m]
  radius: 0.06            # uniform cylinder for the inertia [m]
tibia:
  mass: 5.85
  length: 0.40            # knee to the point foot [m]
  com: 0.18               # COM below the knee [m]
  radius: 0.05
torque_limit: 250.0       # |u_i| <= 250 N m for every joint
gravity: 9.81
