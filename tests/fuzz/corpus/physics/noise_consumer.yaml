# Sensor noise of a hardware-shaped robot (plant.yaml physics.noise's keys; pivot sim --noise,
# with --estimator: the exact-state controller reads no sensor). 17-bit joint encoders and a
# consumer MEMS IMU with its AHRS, at the 1 kHz sample rate (docs/results.md "Sensor noise"):
encoder_resolution: 4.7937e-5   # 2 pi / 2^17 [rad]
encoder_velocity_std: 0.02      # the quantisation of two such readings 1 ms apart, differenced [rad/s]
gyro_std: 0.0055                # 0.014 deg/s/sqrt(Hz) over 500 Hz [rad/s]
gyro_bias: 0.002                # 0.1 deg/s left after a power-on calibration [rad/s]
accel_std: 0.09                 # 400 ug/sqrt(Hz) over 500 Hz [m/s^2]
accel_bias: 0.1                 # 10 mg [m/s^2]
orientation_std: 0.002          # the AHRS's tilt and heading noise per sample [rad]
orientation_bias: 0.0087        # a 0.5 deg tilt about the torso's x and y axes (mount, AHRS drift) [rad]
torque_std: 1.0                 # measured joint torque (motor current) [N m]
seed: 1
