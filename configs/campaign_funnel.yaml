# The funnel family of issue 12: the nominal envelope (campaign_nominal.yaml's wind, mass,
# inertia, drag and calibrated camera) with the two things that test the landing's DCBF funnel:
# the target up to 25 cm from where the mission expects it (the approach must find and centre
# it), and a discrete 1-cosine gust of 3-7 m/s over 1-3 s from any direction that hits 6-12 s
# into the landing phase (which lasts about 13 s), near the funnel's narrow bottom where the
# target's marker fills the image: pushed sideways, the drone must stay over the platform and
# keep the marker in view (docs/montecarlo.md, "The funnel family"). Gusts early in the landing
# (0-2 s, 2-5 m/s) were tried first and changed nothing measurable: high in the funnel there is
# room.
mission: setting1.yaml               # relative to this file's folder
sensing: ideal

campaign:
  runs: 1000
  seed: 3
  wind_speed_mps: [0.0, 6.0]
  wind_direction_deg: [-180, 180]
  turbulence: true
  mass_scale: [0.8, 1.2]
  inertia_scale: [0.8, 1.2]
  drag_scale: [0.8, 1.2]
  noise_sigma_dn: [2.0, 2.0]
  latency_s: [0.05, 0.05]
  exposure_s: [0.0, 0.004]
  optics_blur_px: [0.4, 0.7]
  focal_length_error: [-0.01, 0.01]
  principal_point_offset_px: [0.0, 2.0]
  camera_position_error_m: [0.0, 0.005]
  camera_rotation_error_deg: [0.0, 0.5]
  target_offset_m: 0.25              # the target anywhere within 25 cm of setting 1's p_W^T1
  target_yaw_offset_deg: 10
  start_offset_m: 0.05
  landing_gust_peak_mps: [3.0, 7.0]  # on top of the mean wind and the turbulence
  landing_gust_duration_s: [1.0, 3.0]
  landing_gust_delay_s: [6.0, 12.0]  # after the landing phase starts
  max_time_s: 120
  landing_tolerance_m: 0.02
  barrier_margin: 0.05
  altitude_tolerance_m: 0.05
