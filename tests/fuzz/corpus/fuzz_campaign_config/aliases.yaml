mission: &m setting1.yaml
sensing: &s ideal
campaign: &c
  runs: &r 5
  seed: *r
  wind_speed_mps: &range [0, 1]
  mass_scale: *range
  turbulence: *s
  max_time_s: *m
extra: *c
