# The far-target family of issue 10: the target anywhere from 1.5 to 3.5 m from the base, in every
# direction, on the nominal envelope (wind 0-6 m/s, mass, inertia and drag +-20 %, the calibrated
# camera of campaign_nominal.yaml). The mission's own target position is ignored (its height and
# heading are kept, turned by up to 10 degrees); the a-priori direction u_D points at the sampled
# bearing within +-5 degrees (docs/montecarlo.md, "The far-target family"). Some of these targets
# cannot be reached under the visual lock, the altitude cap and the detection range: the mission
# must then end safely back on the base.
mission: setting1.yaml               # relative to this file's folder
sensing: ideal

campaign:
  runs: 200
  seed: 1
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
  target_distance_m: [1.5, 3.5]      # from the base's origin, m
  target_bearing_deg: [-180, 180]    # atan2(y_W, x_W): 0 ahead, +90 to the right
  apriori_direction_error_deg: 5     # u_D toward the bearing, off by up to this
  target_yaw_offset_deg: 10          # the target's heading: the mission's, turned by up to this
  start_offset_m: 0.05
  max_time_s: 180                    # far targets take longer
  landing_tolerance_m: 0.02
  barrier_margin: 0.05               # fail when a true h_v (ascending) or h_d (landing) < -0.05
  altitude_tolerance_m: 0.05         # fail above the mission's max_altitude_m + this
