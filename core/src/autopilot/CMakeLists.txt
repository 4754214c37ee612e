target_sources(cbfnav_core PRIVATE autopilot.cc)
