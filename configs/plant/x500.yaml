# The simulated world of cbfnav: an X500-like quadrotor (the truth the controllers never see),
# the paper's two robots (setting 1), 5 m/s of wind with Dryden turbulence, and the sensors.
# Frames are z-down; W is the base frame (origin on the base robot's top surface). Every key is
# optional (the defaults are the values below); unknown keys are errors. Units are in the key
# names; degrees only where a key says _deg or _dps.

plant:
  mass_kg: 2.0
  inertia_kgm2: [0.0217, 0.0217, 0.040]   # principal, body axes FRD
  arm_m: 0.25                              # centre to rotor, X layout (PX4 rotor order)
  rate_hz: 1000                            # fixed RK4 step
  flush_denormals: true                    # state components below 1e-60 are set to 0
  rotor:                                   # PX4 Gazebo X500 motor model
    thrust_coefficient_N_per_radps2: 8.54858e-6     # f = k_f w^2 (8.55 N per rotor at 1000 rad/s)
    torque_coefficient_Nm_per_radps2: 1.3677728e-7  # k_m = 0.016 m * k_f
    min_speed_radps: 0
    max_speed_radps: 1000
    time_constant_up_s: 0.0125
    time_constant_down_s: 0.025
  drag:                                    # F_D = -(c_lin + c_quad |v_air|) v_air per body axis
    linear_Ns_per_m: [0.25, 0.25, 0.30]
    quadratic_Ns2_per_m2: [0.05, 0.05, 0.10]
    rotational_Nms_per_rad: [0.002, 0.002, 0.002]
  gear:                                    # feet vs ground and platforms
    feet_D_m: [[0.15, 0.15, 0.2], [-0.15, -0.15, 0.2], [0.15, -0.15, 0.2], [-0.15, 0.15, 0.2]]
    stiffness_N_per_m: 5000                # per foot: 1 mm static sag for 2 kg
    damping_Ns_per_m: 60
    tangential_stiffness_N_per_m: 5000
    tangential_damping_Ns_per_m: 60
    friction_coefficient: 0.6

world:
  ground_depth_m: 0.4                      # ground plane at z_W = +0.4 (below the base's top)
  base_platform:                           # the base Husky's top surface, in W
    center_xy_m: [0.0, 0.0]
    size_xy_m: [0.99, 0.67]
  target:                                  # the paper's setting 1
    p_W_T_m: [1.1, -0.1, -0.07]
    yaw_deg: -90                           # R_W^T = [[0,1,0],[-1,0,0],[0,0,1]]
  target_platform:                         # the landing platform on the target, in T
    center_xy_m: [0.0, 0.0]
    size_xy_m: [0.99, 0.67]

wind:
  mean_speed_mps: 5.0                      # the paper: about 5 m/s
  direction_deg: 0                         # the air moves toward this heading (from X_W to Y_W)
  turbulence: true                         # Dryden, MIL-F-8785C low altitude
  w20_mps: 5.0                             # wind at 20 ft: sigma_w = 0.1 W20
  altitude_m: 3.048                        # for the scale lengths; the model's 10 ft floor
  min_airspeed_mps: 1.0
  sample_rate_hz: 100                      # shaping filters' rate, interpolated in between
  seed: 1
  landing_gust:                            # a discrete 1-cosine gust during the landing
    peak_speed_mps: 0.0                    # 0: none (campaign_funnel.yaml samples 2-5 m/s)
    duration_s: 1.0                        # from onset back to calm
    delay_s: 0.0                           # onset after the landing phase starts
    direction_deg: 0                       # the air moves toward this heading

imu:                                       # the flight controller's IMU and attitude estimate
  # model: mems reports specific force and body rate with a MEMS part's errors, and the flight
  # controller's attitude; ideal_velocity adds the true velocity with white noise (the sensor
  # cbfnav had before issue 12, kept for comparison). docs/navigation.md documents the model.
  model: mems
  rate_hz: 1000                            # PX4 publishes the IMU at 1 kHz on Pixhawk 6C/6X
  # Bosch BMI088 (on Pixhawk 6C/6X), data sheet BST-BMI088-DS001 rev. 1.4 (2018):
  accel:
    noise_density_mps2_per_sqrt_hz: 1.7e-3 # 175 ug/sqrt(Hz), the data sheet's typical output noise
    # The data sheet's zero-g offset is +-20 mg before calibration; PX4's accelerometer
    # calibration removes the constant part, and 3 mg (0.03 m/s^2) of residual and turn-on
    # repeatability per run is our assumption.
    turn_on_bias_sigma_mps2: 0.03
    # Our assumption for the in-run drift (the data sheet gives only the offset's temperature
    # coefficient, 0.2 mg/K: a few kelvin over a flight).
    bias_random_walk_mps2_per_sqrt_s: 1.0e-3
    scale_error_sigma: 0.005               # sensitivity tolerance, after calibration (ours)
    misalignment_sigma_deg: 0.29           # cross-axis sensitivity 0.5 % (data sheet, typical)
  gyro:
    noise_density_dps_per_sqrt_hz: 0.014   # rate noise density 0.014 dps/sqrt(Hz) (data sheet)
    # Zero-rate offset +-1 dps before calibration; PX4 calibrates the gyroscope at every boot, at
    # rest: 0.1 dps of residual (ours).
    turn_on_bias_sigma_dps: 0.1
    bias_random_walk_dps_per_sqrt_s: 5.7e-4  # from the data sheet's bias stability, 2 dps/h
    scale_error_sigma: 0.01                # sensitivity tolerance +-1 % (data sheet)
    misalignment_sigma_deg: 0.57           # cross-axis sensitivity +-1 % (data sheet)
  attitude:                                # the flight controller's attitude estimate: a
                                           # complementary filter on these sensors (ours)
    tilt_time_constant_s: 5                # roll/pitch levelled toward the accelerometer
    gyro_bias_time_constant_s: 60          # its integral term learns the gyro bias
    heading_time_constant_s: 10            # heading steered toward the magnetometer's
    magnetometer_noise_deg: 0.57           # 0.01 rad, white
    heading_offset_deg: 20                 # N's heading from the base's x axis at the start
    heading_random_walk_deg_per_sqrt_s: 0.057  # the magnetometer heading's drift, 1e-3 rad/sqrt(s)
  # The flight controller's barometer (HIGHRES_IMU.pressure_alt, less the boot reading): the
  # vertical when no marker is seen (docs/navigation.md, "The barometer").
  # TE MS5611 (Pixhawk 6C), data sheet DA5611-01BA03_011: 0.012 mbar RMS at its 4096
  # oversampling, about 0.1 m; the drift over a flight (weather, temperature) is ours.
  barometer:
    enabled: true
    rate_hz: 50
    noise_m: 0.1
    bias_random_walk_m_per_sqrt_s: 0.01
  velocity_noise_mps: [0.01, 0.01, 0.01]   # ideal_velocity only
  velocity_bias_mps: [0.0, 0.0, 0.0]
  seed: 2

pose_sensor:                               # the ideal relative-pose sensor (W and T seen from D)
  rate_hz: 30                              # the paper's camera: 30 FPS
  latency_s: 0.03
  position_noise_m: 0.005
  rotation_noise_deg: 0.2865               # 0.005 rad
  visibility_half_angle_deg: 180           # 180: both frames always seen
  max_range_m: 100
  seed: 3
