target_sources(cbfnav_core PRIVATE inertial_filter.cc relative_navigator.cc)
