# Tests of the command-line programs, run as built binaries.
cbfnav_add_test(cbfnav_qp_test
  SOURCES cbfnav_qp_test.cc
  LIBS cbfnav::solvers nlohmann_json::nlohmann_json
  LABELS apps)
target_compile_definitions(cbfnav_qp_test PRIVATE CBFNAV_QP_PATH="$<TARGET_FILE:cbfnav-qp>")
add_dependencies(cbfnav_qp_test cbfnav-qp)
cbfnav_add_test(cbfnav_fly_test SOURCES cbfnav_fly_test.cc LABELS apps)
target_compile_definitions(cbfnav_fly_test PRIVATE CBFNAV_PATH="$<TARGET_FILE:cbfnav>"
                           CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cbfnav_fly_test cbfnav)
# cbfnav montecarlo: worker processes, merge's refusals, checked writes (issue 10).
cbfnav_add_test(cbfnav_montecarlo_test
  SOURCES cbfnav_montecarlo_test.cc
  LIBS cbfnav::solvers
  LABELS apps
  TIMEOUT 900)
target_compile_definitions(cbfnav_montecarlo_test PRIVATE CBFNAV_PATH="$<TARGET_FILE:cbfnav>"
                           CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cbfnav_montecarlo_test cbfnav)
