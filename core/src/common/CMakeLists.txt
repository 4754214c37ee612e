target_sources(cbfnav_core PRIVATE text.cc parameter_map.cc)
