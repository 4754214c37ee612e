# Tests of cbfnav_sim: the plant's physics, contact, wind, sensors, config, and the closed loop
# with the controllers of cbfnav_core.
foreach(name plant_physics_test contact_test wind_test sensors_test sim_config_test
             attitude_loop_test closed_loop_test frame_recorder_test)
  cbfnav_add_test(${name} SOURCES ${name}.cc LIBS cbfnav::sim)
endforeach()
# End-to-end missions of the paper's settings (issue 5); whole flights are too slow under the
# sanitizers (scripts/sanitize.sh), so they are built in Release only.
if(NOT CBFNAV_SANITIZE)
  cbfnav_add_test(mission_flight_test SOURCES mission_flight_test.cc LIBS cbfnav::sim TIMEOUT 600)
  target_compile_definitions(mission_flight_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
cbfnav_add_test(mission_config_test SOURCES mission_config_test.cc LIBS cbfnav::sim)
target_compile_definitions(mission_config_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The navigator on simulated flights: NEES on the paper's settings, drift without fixes (issue 12).
cbfnav_add_test(navigation_flight_test SOURCES navigation_flight_test.cc LIBS cbfnav::sim)
target_compile_definitions(navigation_flight_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Barriers by name: a test's own barriers registered and flown by config (issue 11).
cbfnav_add_test(barrier_by_name_test SOURCES barrier_by_name_test.cc LIBS cbfnav::sim)
target_compile_definitions(barrier_by_name_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The rectangular field-of-view barrier flown in setting 1 (issue 13).
cbfnav_add_test(rect_fov_flight_test SOURCES rect_fov_flight_test.cc LIBS cbfnav::sim)
target_compile_definitions(rect_fov_flight_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Failed campaign runs flown again, with the default that mends each and without it.
cbfnav_add_test(campaign_cases_test SOURCES campaign_cases_test.cc LIBS cbfnav::sim)
target_compile_definitions(campaign_cases_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Far targets: reachable ones land, the others return to the base (issue 10).
cbfnav_add_test(far_target_test SOURCES far_target_test.cc LIBS cbfnav::sim TIMEOUT 600)
target_compile_definitions(far_target_test PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Monte Carlo campaigns (issues 6, 10): sampling, shards and runs.csv; the judge; the campaign on
# threads (also built under ThreadSanitizer, scripts/tsan.sh); the markers-in-view projection.
foreach(name campaign_test campaign_judge_test campaign_threads_test campaign_shards_test
             marker_visibility_test)
  cbfnav_add_test(${name} SOURCES ${name}.cc LIBS cbfnav::sim)
  target_compile_definitions(${name} PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# Injected faults and the behaviour they get (issue 6, docs/faults.md).
foreach(name fault_injection_test fault_mission_test)
  cbfnav_add_test(${name} SOURCES ${name}.cc LIBS cbfnav::sim)
  target_compile_definitions(${name} PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
