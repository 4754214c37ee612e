# Setting 1 (configs/setting1.yaml, the paper's first experiment) with one fault of each kind
# injected (docs/faults.md): marker dropouts, wrong detections, late frames, NaN from both
# sensors and a failing QP backend. `cbfnav fly --config configs/faults_demo.yaml --sensing ideal`
# lands with all of them; summary.json counts what was injected and how it was handled.
name: faults_demo

world:
  ground_depth_m: 0.4
  target_platform:                   # the landing platform on the target UGV, in T
    center_xy_m: [0.0, 0.0]
    size_xy_m: [0.6, 0.6]
  target:
    p_W_T_m: [1.1, -0.1, -0.07]      # p_W^T1
    yaw_deg: -90                     # R_W^T1 = [[0,1,0],[-1,0,0],[0,0,1]]

wind:
  mean_speed_mps: 5.0                # the paper: about 5 m/s (direction not given: ours)
  direction_deg: 30
  turbulence: true

mission:
  u_D_apriori_mps: [1.0, 0.0, 0.0]   # toward the target, in the body frame
  theta_f_deg: 50
  p_D_C_m: [-0.1, 0.0, 0.1]
  alpha_v_per_s: 5.0
  alpha_d_per_s: 3.5
  focus_altitude_m: 1.75
  landing_altitude_m: 0.35
  focus_radius_m: 0.1
  heading_tolerance_deg: 5
  K_nominal_per_s: [1.2, 1.2, 1.2]
  v_max_mps: [0.1, 0.1, 0.1]
  takeoff_altitude_m: 1.0

controller:
  preset: tuned                      # `paper` flies the paper's gains (docs/deviations.md)

filter:
  name: cbf_qp
  backend: analytic
  fallback_backend: analytic

sensing: ideal                       # or camera (rendered images, slower)

pose_sensor:                         # --sensing ideal: what the camera would see, with noise
  rate_hz: 30
  latency_s: 0.05
  position_noise_m: 0.003
  rotation_noise_deg: 0.3
  visibility_half_angle_deg: 32      # the camera's short half-field of view (65 deg / 2)
  max_range_m: 3.0

camera:
  intrinsics: camera/d455_640x400.yaml
  base_layout: layouts/base_array.yaml
  target_layout: layouts/target_marker.yaml
  rate_hz: 30
  latency_s: 0.05
  parallel_render: true              # the simulator's rendering on all cores

start:
  xy_W_m: [0.0, 0.0]
  yaw_deg: 0

run:
  max_time_s: 300
  seed: 1

faults:
  frame_drop_probability: 0.05       # single frames lost, iid
  dropout_bursts:                    # every frame taken inside is lost
    - {start_s: 6.0, duration_s: 1.0}    # take-off: keeps climbing
    - {start_s: 18.0, duration_s: 1.0}   # approaching: holds, then climbs
  outlier_probability: 0.01          # wrong detections ...
  outliers_at_s: [12.0, 25.0]
  outlier_offset_m: 0.5              # ... this far off ...
  outlier_rotation_deg: 20           # ... and turned this much
  late_frame_probability: 0.05       # delivered after newer frames
  late_frame_delay_s: 0.1
  nan_pose_probability: 0.01
  nan_imu_at_s: [5.0, 15.0, 30.0]
  nan_imu_probability: 0.001
  backend_failure_probability: 0.2   # the primary backend fails ...
  backend_timeout_probability: 0.05  # ... or times out; filter.fallback_backend answers
  backend_failures:
    - {start_s: 20.0, duration_s: 0.5}
