mission: setting2.yaml
sensing: camera
campaign: {runs: 3, seed: 7, wind_speed_mps: [1, 2], mass_scale: [1, 1], max_time_s: 60}
