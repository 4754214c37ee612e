# Where the envelope ends: the nominal campaign (configs/campaign_nominal.yaml) with the wind
# and the mass error swept past the nominal ranges, so that success against wind speed and
# against mass error (figures/success_vs_*.png) shows where it falls below 90 %.
mission: setting1.yaml               # relative to this file's folder
sensing: ideal

campaign:
  runs: 1000
  seed: 2
  wind_speed_mps: [0.0, 10.0]
  wind_direction_deg: [-180, 180]
  turbulence: true
  mass_scale: [0.6, 1.4]
  inertia_scale: [0.8, 1.2]
  drag_scale: [0.8, 1.2]
  noise_sigma_dn: [2.0, 2.0]
  latency_s: [0.05, 0.05]
  target_offset_m: 0.05
  target_yaw_offset_deg: 10
  start_offset_m: 0.05
  max_time_s: 120
  landing_tolerance_m: 0.02
  barrier_margin: 0.05
