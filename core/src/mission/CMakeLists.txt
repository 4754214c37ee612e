target_sources(cbfnav_core PRIVATE
  mission_phase.cc
  mission_params.cc
  mission.cc)
