# Tests of cbfnav_core, one executable per area.
cbfnav_add_test(barriers_test SOURCES barriers_test.cc LIBS cbfnav::core)
cbfnav_add_test(filters_test SOURCES filters_test.cc LIBS cbfnav::core)
cbfnav_add_test(filter_allocation_test SOURCES filter_allocation_test.cc LIBS cbfnav::core)
cbfnav_add_test(mission_test SOURCES mission_test.cc LIBS cbfnav::core)
cbfnav_add_test(control_velocity_test SOURCES control_velocity_test.cc LIBS cbfnav::core)
cbfnav_add_test(control_attitude_test SOURCES control_attitude_test.cc LIBS cbfnav::core)
cbfnav_add_test(control_mixer_test SOURCES control_mixer_test.cc LIBS cbfnav::core)
cbfnav_add_test(navigation_test SOURCES navigation_test.cc LIBS cbfnav::core)
