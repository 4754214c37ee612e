target_sources(cbfnav_core PRIVATE relative_navigator.cc)
