# The paper's setting 1 (Experimental Validation): the target 1.1 m ahead of the base, turned by
# R_W^T1, the a-priori velocity u_D = [1, 0, 0] m/s, about 5 m/s of wind. Every key is
# documented in docs/config.md; a key left out keeps its default (the `paper` preset where the
# paper gives a value; configs/plant/x500.yaml lists the plant's). Frames are z-down; W is the
# base frame. Units are in the key names; degrees only where a key says _deg.
name: setting1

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

sensing: camera                      # or ideal: the pose_sensor below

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
