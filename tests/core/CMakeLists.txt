# Tests of cbfnav_core, one executable per area.
