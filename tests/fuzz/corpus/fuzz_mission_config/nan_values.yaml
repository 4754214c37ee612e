name: nan
sensing: ideal
plant:
  mass_kg: .nan
  inertia_kgm2: [.nan, .inf, -.inf]
world:
  ground_depth_m: .NaN
  target: {p_W_T_m: [.nan, 0, 0], yaw_deg: .inf}
wind: {mean_speed_mps: .inf, direction_deg: .nan}
mission:
  takeoff_altitude_m: .nan
  theta_f_deg: .nan
  v_max_mps: [.inf, .inf, .inf]
controller:
  velocity: {m0_kg: .nan, K_v_Ns_per_m: [.nan, 1, 1]}
run: {max_time_s: .inf}
