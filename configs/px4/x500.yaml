# The PX4 vehicle behind cbfnav's MAVLink link (docs/hardware.md): how its normalized thrust maps
# to newtons, and the offboard timing both sides keep. `cbfnav offboard` and `cbfnav sitl` read
# it (--vehicle); a key left out keeps its default. Times are vehicle seconds (with --speed, both
# processes scale them alike).
thrust_model:                   # F(u) = max_thrust_N ((1 - curve_factor) u + curve_factor u^2)
  max_thrust_N: 34.194          # 4 x 8.5486 N: the X500's rotors at 1000 rad/s
  curve_factor: 0.0             # PX4's THR_MDL_FAC: 0 when the vehicle's thrust is linear in u
  # Instead of max_thrust_N: the hover thrust (PX4's MPC_THR_HOVER) of a vehicle of mass_kg.
  # hover_thrust: 0.574
  # mass_kg: 2.0
offboard:                       # the companion computer (cbfnav offboard)
  telemetry_timeout_s: 1.0      # no telemetry this long: stop commanding, exit
  heartbeat_timeout_s: 3.0      # no HEARTBEAT this long (PX4 sends one a second): the same
  connect_timeout_s: 30.0       # no vehicle HEARTBEAT this long after the start: exit
  stream_before_mode_s: 1.5     # setpoints streamed before asking for OFFBOARD (PX4: > 1 s)
  command_timeout_s: 1.0        # wait this long for COMMAND_ACK, then send again
  command_attempts: 3
  camera_timeout_s: 0.5         # no frame this long is logged as a camera loss
  video_latency_s: 0.06         # exposure to receipt, assumed for frames that carry no tag
  fuse_barometer: true          # HIGHRES_IMU.pressure_alt: the vertical when no marker is seen
  barometer_sigma_m: 0.1        # its noise (TE MS5611, configs/plant/x500.yaml)
  barometer_zero_samples: 25    # the boot altitude: the mean of this many readings, on the ground
vehicle:                        # the vehicle's parameters (PX4's names); cbfnav sitl flies them
  offboard_loss_timeout_s: 1.0  # COM_OF_LOSS_T
  hold_before_land_s: 2.0       # failsafe: hold position (AUTO.LOITER) this long, then AUTO.LAND
  land_speed_mps: 0.5           # MPC_LAND_SPEED
  attitude_rate_hz: 100         # ATTITUDE_QUATERNION stream
  imu_rate_hz: 100              # HIGHRES_IMU stream
  position_rate_hz: 50          # LOCAL_POSITION_NED stream
  heading_deg: 30               # sitl: where W's x axis (the base robot's forward) points, from north
  field_elevation_m: 488        # sitl: the barometer's altitude above sea level at the boot point
