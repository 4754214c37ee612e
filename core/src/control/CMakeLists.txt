target_sources(cbfnav_core PRIVATE
  vehicle_state.cc
  adaptive_velocity_controller.cc
  attitude_controller.cc
  quad_x_mixer.cc
  flight_controller.cc)
