# Tests of the command-line programs, run as built binaries.
cbfnav_add_test(cbfnav_qp_test
  SOURCES cbfnav_qp_test.cc
  LIBS cbfnav_qp_json
  LABELS apps)
target_compile_definitions(cbfnav_qp_test PRIVATE CBFNAV_QP_PATH="$<TARGET_FILE:cbfnav-qp>")
add_dependencies(cbfnav_qp_test cbfnav-qp)
