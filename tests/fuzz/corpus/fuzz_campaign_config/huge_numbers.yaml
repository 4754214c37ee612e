mission: setting1.yaml
campaign: {runs: 1e300, seed: 1e30, wind_speed_mps: [0, 1e308], latency_s: [0, 1e300], start_offset_m: 1e308, target_offset_m: -1e308}
