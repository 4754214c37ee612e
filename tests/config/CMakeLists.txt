# Tests of cbfnav_config: the one config reader every loader uses.
cbfnav_add_test(config_reader_test SOURCES config_reader_test.cc LIBS cbfnav::config)
