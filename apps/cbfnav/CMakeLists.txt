# `cbfnav`: the drone app. `cbfnav fly` flies one mission in simulation and writes its
# trajectory, summary and figures; `cbfnav sitl` runs the simulator as a MAVLink vehicle and
# `cbfnav offboard` flies a (PX4) vehicle over MAVLink from a camera stream (docs/hardware.md).
# The offboard app's adapter and protocol pieces form a small library its tests link.
add_library(cbfnav_offboard STATIC
  link_timing.cc
  px4_link_config.cc
  offboard_adapter.cc
  offboard_session.cc
  video_stream.cc)
target_include_directories(cbfnav_offboard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cbfnav_offboard PUBLIC cbfnav::core cbfnav::mavlink yaml-cpp
                      nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_compile_definitions(cbfnav_offboard PRIVATE CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cbfnav_use_library_pch(cbfnav_offboard)

add_executable(cbfnav
  main.cc
  barrier_options.cc
  campaign_output.cc
  campaign_workers.cc
  data_dir.cc
  fly_command.cc
  mission_output.cc
  montecarlo_command.cc
  reach_command.cc
  shard_manifest.cc
  sitl_command.cc
  sitl_vehicle.cc
  sitl_camera.cc
  offboard_command.cc
  offboard_camera.cc
  offboard_flight_log.cc
  offboard_truth.cc)
target_link_libraries(cbfnav PRIVATE cbfnav_offboard cbfnav::sim CLI11::CLI11
                      nlohmann_json::nlohmann_json OpenSSL::Crypto Threads::Threads ${OpenCV_LIBS})
target_compile_definitions(cbfnav PRIVATE
  CBFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Seventeen sources: its own copy of the libraries' precompiled header pays (an executable's code
# is not compiled position-independent as a library's is, so it cannot reuse theirs).
target_precompile_headers(cbfnav PRIVATE ${PROJECT_SOURCE_DIR}/cmake/pch/library_pch.h)
cbfnav_install_app(cbfnav)
