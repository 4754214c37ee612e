# The nominal envelope of issue 6: mean wind 0-6 m/s from any direction with turbulence, the true
# mass within +-20 % of the controller's a-priori one, the default camera, on the paper's
# setting 1. Every key is documented in docs/montecarlo.md. Ideal sensing by default (about 30 ms
# a run); `cbfnav montecarlo --sensing camera` flies the rendered camera instead (about 10 s a run).
mission: setting1.yaml               # relative to this file's folder
sensing: ideal

campaign:
  runs: 500
  seed: 1
  wind_speed_mps: [0.0, 6.0]
  wind_direction_deg: [-180, 180]
  turbulence: true
  mass_scale: [0.8, 1.2]
  inertia_scale: [0.8, 1.2]
  drag_scale: [0.8, 1.2]
  noise_sigma_dn: [2.0, 2.0]         # the default camera
  latency_s: [0.05, 0.05]
  # The default camera, calibrated (camera sensing only; the ideal pose sensor has no camera
  # model): a short exposure and the lens's own blur, and what a careful calibration leaves:
  # focal length within +-1 %, principal point within 2 px, the mount p_D^C within 5 mm and
  # 0.5 degrees. The estimator and the controller keep the calibrated values; the renderer
  # images with the true ones.
  exposure_s: [0.0, 0.004]           # motion blur
  optics_blur_px: [0.4, 0.7]         # Gaussian sigma of the lens + pixel point-spread
  focal_length_error: [-0.01, 0.01]  # true / calibrated focal length - 1
  principal_point_offset_px: [0.0, 2.0]
  camera_position_error_m: [0.0, 0.005]
  camera_rotation_error_deg: [0.0, 0.5]
  target_offset_m: 0.05              # the target within 5 cm of setting 1's p_W^T1 ...
  target_yaw_offset_deg: 10          # ... and turned by up to 10 degrees: still in view
  start_offset_m: 0.05               # the start anywhere within 5 cm of the base's centre
  max_time_s: 120
  landing_tolerance_m: 0.02
  barrier_margin: 0.05               # fail when a true h_v (ascending) or h_d (landing) < -0.05
