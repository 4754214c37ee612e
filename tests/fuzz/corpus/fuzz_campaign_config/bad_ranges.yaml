mission: setting1.yaml
campaign:
  runs: 2.5
  wind_speed_mps: [6, 0]
  wind_direction_deg: [-720, 720]
  mass_scale: [0.8]
  inertia_scale: 1.2
  drag_scale: [a, b]
  noise_sigma_dn: [-1, .nan]
  latency_s: [.inf, .inf]
  target_yaw_offset_deg: 500
  barrier_margin: -.nan
