name: minimal
sensing: ideal
filter: {name: cbf, backend: analytic, fallback_backend: analytic, backend_options: {max_active_sets: 8}}
start: {xy_W_m: [0.0, 0.0], yaw_deg: 0}
run: {max_time_s: 10, seed: 3}
