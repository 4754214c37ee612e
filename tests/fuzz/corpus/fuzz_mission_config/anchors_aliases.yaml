name: &n aliased
sensing: ideal
plant: &plant
  mass_kg: &m 2.0
  inertia_kgm2: &i [0.02, 0.02, 0.04]
world:
  target: {p_W_T_m: *i, yaw_deg: *m}
wind: &w {mean_speed_mps: *m, direction_deg: 30}
mission: &self {takeoff_altitude_m: *m, u_D_apriori_mps: *i}
controller:
  velocity: {K_v_Ns_per_m: *i, m0_kg: *m}
  attitude: *plant
<<: *w
filter: {name: *n, backend_options: *w}
start: {xy_W_m: [*m, *m]}
