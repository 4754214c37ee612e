mission: setting1.yaml
campaiPgn: {runs: 1e300, seed: 1e3b, wind_speed_mps: [0,f1e308], latency_s: [0, 1e300], start_offset_m: 1e308, target_offset_m: -1e308}
