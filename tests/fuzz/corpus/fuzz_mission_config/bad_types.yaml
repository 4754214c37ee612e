name: [not, a, string]
plant:
  mass_kg: heavy
  inertia_kgm2: 0.02
world: 7
mission:
  u_D_apriori_mps: [1, 0]
  theta_f_deg: {a: 1}
controller:
  preset: fast
filter:
  backend_options: [1, 2]
sensing: yes
run:
  seed: -3
