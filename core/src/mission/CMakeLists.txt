target_sources(cbfnav_core PRIVATE
  mission_phase.cc
  mission_params.cc
  robust_margin.cc
  tilt_prediction.cc
  mission_barriers.cc
  mission.cc
  mission_guards.cc
  mission_guard_values.cc
  reachability.cc)
