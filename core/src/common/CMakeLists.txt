target_sources(cbfnav_core PRIVATE text.cc parameter_map.cc param_check.cc)
