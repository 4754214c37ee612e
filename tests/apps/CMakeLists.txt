# Tests of the command-line programs, run as built binaries.
cbfnav_add_test(cbfnav_qp_test
  SOURCES cbfnav_qp_test.cc
  LIBS cbfnav_qp_json
  LABELS apps)
target_compile_definitions(cbfnav_qp_test PRIVATE CBFNAV_QP_PATH="$<TARGET_FILE:cbfnav-qp>")
add_dependencies(cbfnav_qp_test cbfnav-qp)
cbfnav_add_test(cbfnav_fly_test SOURCES cbfnav_fly_test.cc LABELS apps)
target_compile_definitions(cbfnav_fly_test PRIVATE CBFNAV_PATH="$<TARGET_FILE:cbfnav>"
                           CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cbfnav_fly_test cbfnav)

# The link line of cbfnav-estimate names no solver library (issue 11); cbfnav's does, which shows
# that the check can fail. The Makefile generators write each link line to link.txt.
if(CMAKE_GENERATOR MATCHES "Makefiles")
  foreach(app cbfnav_estimate cbfnav)
    add_test(NAME ${app}_link_line_names_no_solver
             COMMAND ${CMAKE_COMMAND}
                     -DLINK_TXT=${CMAKE_BINARY_DIR}/apps/${app}/CMakeFiles/${app}.dir/link.txt
                     -DFORBIDDEN=${CBFNAV_SOLVER_LIBS}
                     -P ${PROJECT_SOURCE_DIR}/cmake/CheckLinkLine.cmake)
    set_tests_properties(${app}_link_line_names_no_solver PROPERTIES LABELS apps)
  endforeach()
  set_tests_properties(cbfnav_link_line_names_no_solver PROPERTIES WILL_FAIL TRUE)
endif()

# The offboard app's truth merge (its true barrier values are the mission's named barriers).
cbfnav_add_test(offboard_truth_test
  SOURCES offboard_truth_test.cc ${PROJECT_SOURCE_DIR}/apps/cbfnav/offboard_truth.cc
  LIBS cbfnav::sim
  LABELS apps)
target_include_directories(offboard_truth_test PRIVATE ${PROJECT_SOURCE_DIR}/apps/cbfnav)

# The offboard app's adapter, protocol state machine and vehicle file, without processes.
cbfnav_add_test(offboard_unit_test
  SOURCES offboard_adapter_test.cc offboard_session_test.cc
  LIBS cbfnav_offboard
  LABELS apps mavlink)
target_compile_definitions(offboard_unit_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `cbfnav sitl` and `cbfnav offboard` flown against each other on loopback, in real time (about
# 80 s in all). Rendering, encoding, decoding and localizing 30 frames a second takes most of the
# two cores: run alone (measured: beside the rest of the suite the frame rate fell to 20 Hz and
# the latency doubled).
add_executable(offboard_sitl_test offboard_sitl_test.cc)
cbfnav_use_test_pch(offboard_sitl_test)
target_link_libraries(offboard_sitl_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(offboard_sitl_test PRIVATE CBFNAV_PATH="$<TARGET_FILE:cbfnav>")
add_dependencies(offboard_sitl_test cbfnav)
gtest_discover_tests(offboard_sitl_test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES TIMEOUT 240 LABELS "apps;mavlink;e2e" RUN_SERIAL TRUE
  DISCOVERY_TIMEOUT 60)

# cbfnav montecarlo: worker processes, merge's refusals, checked writes (issue 10).
cbfnav_add_test(cbfnav_montecarlo_test
  SOURCES cbfnav_montecarlo_test.cc
  LIBS cbfnav::solvers nlohmann_json::nlohmann_json
  LABELS apps
  TIMEOUT 900)
target_compile_definitions(cbfnav_montecarlo_test PRIVATE CBFNAV_PATH="$<TARGET_FILE:cbfnav>"
                           CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cbfnav_montecarlo_test cbfnav)
