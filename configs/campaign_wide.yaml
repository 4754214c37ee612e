# The wide envelope of issue 6: mean wind 0-8 m/s from any direction with turbulence, the true
# mass and inertia within +-30 %, a rougher camera (noisier, blurrier, worse calibrated, dropping
# frames) and 30-100 ms of latency, on the paper's setting 1. It is meant to find where the
# architecture stops landing, not to pass. Every key is documented in docs/montecarlo.md.
mission: setting1.yaml               # relative to this file's folder
sensing: ideal

campaign:
  runs: 500
  seed: 2
  wind_speed_mps: [0.0, 8.0]
  wind_direction_deg: [-180, 180]
  turbulence: true
  mass_scale: [0.7, 1.3]
  inertia_scale: [0.7, 1.3]
  drag_scale: [0.7, 1.3]
  noise_sigma_dn: [1.0, 6.0]
  latency_s: [0.03, 0.1]             # of the sensing in use
  exposure_s: [0.0, 0.012]           # camera sensing only, as are the next five
  optics_blur_px: [0.3, 1.5]
  focal_length_error: [-0.03, 0.03]  # a rough calibration: +-3 %
  principal_point_offset_px: [0.0, 8.0]
  camera_position_error_m: [0.0, 0.02]
  camera_rotation_error_deg: [0.0, 2.0]
  frame_drop_probability: [0.0, 0.2] # pose frames lost, either sensing (the fault layer)
  target_offset_m: 0.1               # still within the proximity assumption
  target_yaw_offset_deg: 15
  start_offset_m: 0.1
  max_time_s: 120
  landing_tolerance_m: 0.02
  barrier_margin: 0.05
