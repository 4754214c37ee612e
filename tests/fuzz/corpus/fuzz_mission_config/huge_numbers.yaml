name: huge
plant:
  mass_kg: 1e308
  rate_hz: 1e300
  rotor: {max_speed_radps: 1.7976931348623157e308, time_constant_up_s: 4.9e-324}
wind: {mean_speed_mps: 1e200, sample_rate_hz: 1e-300, seed: 18446744073709551615}
imu: {rate_hz: 9e18}
pose_sensor: {rate_hz: 2147483648, latency_s: 1e30}
autopilot: {position_rate_hz: 1e12, max_yaw_rate_deg_s: -1e300}
camera: {rate_hz: 1e19, latency_s: 1e300}
run: {max_time_s: 1e300, settle_after_landing_s: 1e308, seed: 99999999999999999999999}
sensing: ideal
